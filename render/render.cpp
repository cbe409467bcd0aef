// Headless renderer: EGL (surfaceless / device platform) + OpenGL 3.3 core into an offscreen FBO.

#include "render/render.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/detail/gl_api.h"
#include "rig/vocab/errors.h"

namespace oris::render {

namespace detail {

GlApi load_gl() {
    GlApi gl;
#define ORIS_GL_LOAD(type, name)                                                             \
    gl.name = reinterpret_cast<type>(eglGetProcAddress("gl" #name));                         \
    if (gl.name == nullptr)                                                                  \
        throw std::runtime_error("OpenGL: eglGetProcAddress(\"gl" #name "\") returned null");
    ORIS_GL_FUNCTIONS(ORIS_GL_LOAD)
#undef ORIS_GL_LOAD
    return gl;
}

}  // namespace detail

namespace {

using detail::GlApi;

// ---- look ------------------------------------------------------------------------------------

constexpr double kFramingMargin = 1.06;    // the framed sphere keeps a thin border around it
constexpr double kThreeQuarterYaw = 45.0;  // degrees from the front toward the subject's right
constexpr double kThreeQuarterPitch = 12.0;  // degrees above the horizontal
// Animation renderers (kSamplesFromEnvironment) multisample only when ORIS_RENDER_MSAA asks: on
// llvmpipe (2 cores, 640x480, 10k triangles) 4x MSAA costs ~10 ms a frame, 165 -> 62 frames/s,
// which leaves an animation no headroom. Stills ask for kStillSamples themselves.
constexpr const char* kSamplesVariable = "ORIS_RENDER_MSAA";

// Albedos in sRGB, indexed by Region. The shader lights in linear space.
constexpr std::array<glm::vec3, kRegionCount> kRegionAlbedo{
    glm::vec3{0.87f, 0.67f, 0.56f},  // Skin
    glm::vec3{0.74f, 0.23f, 0.26f},  // Lip
    glm::vec3{0.13f, 0.045f, 0.04f}, // Interior: almost black red-brown
    glm::vec3{0.93f, 0.92f, 0.88f},  // Eye: off-white
    glm::vec3{0.92f, 0.89f, 0.80f},  // Teeth: ivory
    glm::vec3{0.80f, 0.40f, 0.42f},  // Gum: pink
    glm::vec3{0.78f, 0.36f, 0.38f},  // Tongue: red-pink
    glm::vec3{0.28f, 0.20f, 0.13f},  // Iris: brown
};

// ---- error reporting -------------------------------------------------------------------------

std::string hex(unsigned value) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04X", value);
    return buf;
}

const char* egl_error_name(EGLint code) {
    switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "unknown EGL error";
    }
}

std::string egl_error_text(EGLint code = eglGetError()) {
    return std::string(egl_error_name(code)) + " (" + hex(static_cast<unsigned>(code)) + ")";
}

const char* gl_error_name(GLenum code) {
    switch (code) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
    }
}

void check_gl(const GlApi& gl, const std::string& step) {
    const GLenum code = gl.GetError();
    if (code == GL_NO_ERROR) return;
    // Drain the queue so one failure is not reported again by the next check.
    while (gl.GetError() != GL_NO_ERROR) {
    }
    throw std::runtime_error("OpenGL: " + step + " failed: " + gl_error_name(code) + " (" +
                             hex(code) + ")");
}

//! Whether the space-separated extension string `list` contains `name` as a whole word.
bool has_extension(const char* list, std::string_view name) {
    if (list == nullptr) return false;
    std::string_view rest(list);
    while (!rest.empty()) {
        const auto end = rest.find(' ');
        if (rest.substr(0, end) == name) return true;
        if (end == std::string_view::npos) break;
        rest.remove_prefix(end + 1);
    }
    return false;
}

// ---- EGL display lifetime --------------------------------------------------------------------

// eglInitialize is not reference counted (one eglTerminate ends every context on the display),
// and the platforms hand back the same EGLDisplay to every caller, so renderers sharing a
// display count their uses here and only the last one terminates it.
// Function-local statics: a Renderer kept in a static elsewhere still finds them constructed,
// and is destroyed before them at exit.
std::mutex& display_mutex() {
    static std::mutex mutex;
    return mutex;
}

std::map<EGLDisplay, int>& display_users() {
    static std::map<EGLDisplay, int> users;
    return users;
}

bool initialize_display(EGLDisplay display, std::string& why) {
    std::lock_guard lock(display_mutex());
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
        why = "eglInitialize: " + egl_error_text();
        return false;
    }
    ++display_users()[display];
    return true;
}

void release_display(EGLDisplay display) {
    std::lock_guard lock(display_mutex());
    auto& users = display_users();
    auto it = users.find(display);
    if (it == users.end()) return;
    if (--it->second == 0) {
        users.erase(it);
        eglTerminate(display);
    }
}

//! An initialised display with one current-able OpenGL 3.3 core context; releases both.
class EglSession {
public:
    EglSession() = default;
    EglSession(const EglSession&) = delete;
    EglSession& operator=(const EglSession&) = delete;
    ~EglSession() { reset(); }

    //! Tries one display; on failure leaves the session empty and says why.
    bool open(EGLDisplay display, std::string& why);

    void make_current() const {
        // The bound API is per thread and eglGetCurrentContext answers for it, so bind first.
        eglBindAPI(EGL_OPENGL_API);
        if (eglGetCurrentContext() == context_) return;
        if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
            const EGLint code = eglGetError();
            throw std::runtime_error(
                "EGL: eglMakeCurrent failed: " + egl_error_text(code) +
                (code == EGL_BAD_ACCESS ? " (is this renderer in use on another thread?)" : ""));
        }
    }

    //! Detaches the context from this thread so another thread may take it.
    void release_current() const {
        eglBindAPI(EGL_OPENGL_API);
        if (eglGetCurrentContext() == context_)
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }

    EGLDisplay display() const { return display_; }

private:
    void reset() {
        if (context_ != EGL_NO_CONTEXT) {
            eglBindAPI(EGL_OPENGL_API);
            if (eglGetCurrentContext() == context_)
                eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display_, context_);
            context_ = EGL_NO_CONTEXT;
        }
        if (display_ != EGL_NO_DISPLAY) {
            release_display(display_);
            display_ = EGL_NO_DISPLAY;
        }
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

bool EglSession::open(EGLDisplay display, std::string& why) {
    reset();
    if (display == EGL_NO_DISPLAY) {
        why = "no display: " + egl_error_text();
        return false;
    }
    if (!initialize_display(display, why)) return false;
    display_ = display;

    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
        why = "display lacks EGL_KHR_surfaceless_context";
        reset();
        return false;
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
        why = "eglBindAPI(EGL_OPENGL_API): " + egl_error_text();
        reset();
        return false;
    }

    // We never draw to an EGL surface, so any config that can make desktop-GL contexts will do.
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                        EGL_SURFACE_TYPE,    EGL_DONT_CARE,
                                        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint config_count = 0;
    if (eglChooseConfig(display_, config_attributes, &config, 1, &config_count) != EGL_TRUE ||
        config_count < 1) {
        if (has_extension(extensions, "EGL_KHR_no_config_context")) {
            config = EGL_NO_CONFIG_KHR;
        } else {
            why = "eglChooseConfig found no OpenGL config: " + egl_error_text();
            reset();
            return false;
        }
    }

    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) {
        why = "eglCreateContext(OpenGL 3.3 core): " + egl_error_text();
        reset();
        return false;
    }
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
        why = "eglMakeCurrent(surfaceless): " + egl_error_text();
        reset();
        return false;
    }
    return true;
}

//! Opens the first display that yields a surfaceless 3.3 core context, trying Mesa's surfaceless
//! platform, then every EGL device, then the default display.
void open_egl(EglSession& session) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    std::string failures;
    std::string why;
    auto attempt = [&](const std::string& what, EGLDisplay display) {
        if (session.open(display, why)) return true;
        failures += "\n  " + what + ": " + why;
        return false;
    };

    if (get_platform_display != nullptr &&
        has_extension(client, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay display =
            get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (attempt("surfaceless platform", display)) return;
    } else {
        failures += "\n  surfaceless platform: EGL_MESA_platform_surfaceless not offered";
    }

    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (get_platform_display != nullptr && query_devices != nullptr &&
        has_extension(client, "EGL_EXT_platform_device")) {
        EGLDeviceEXT devices[16];
        EGLint count = 0;
        if (query_devices(16, devices, &count) != EGL_TRUE) {
            failures += "\n  device platform: eglQueryDevicesEXT: " + egl_error_text();
        } else if (count == 0) {
            failures += "\n  device platform: no EGL devices";
        }
        for (EGLint i = 0; i < count; ++i) {
            EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
            if (attempt("device " + std::to_string(i), display)) return;
        }
    } else {
        failures += "\n  device platform: EGL_EXT_platform_device not offered";
    }

    if (attempt("default display", eglGetDisplay(EGL_DEFAULT_DISPLAY))) return;
    throw std::runtime_error("EGL: cannot create a surfaceless OpenGL 3.3 core context; tried:" +
                             failures);
}

// ---- shaders ---------------------------------------------------------------------------------

constexpr const char* kMeshVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uint a_region;
layout(location = 3) in vec2 a_lip;  // signed distance to the lip border (mm, > 0 inside), weight
uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec3 u_albedo[8];  // linear
out vec3 v_position;       // view space
out vec3 v_normal;         // view space
out vec3 v_albedo;
out vec2 v_lip;
void main() {
    v_lip = a_lip;
    vec4 p = u_view * vec4(a_position, 1.0);
    v_position = p.xyz;
    v_normal = mat3(u_view) * a_normal;  // the view is rigid, so no inverse transpose
    v_albedo = u_albedo[min(a_region, 7u)];
    gl_Position = u_projection * p;
}
)";

constexpr const char* kMeshFragmentShader = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec3 v_albedo;
in vec2 v_lip;
uniform vec3 u_albedo[8];  // linear
out vec4 o_colour;
// view space. Classic: one key light at the upper left of the camera. Portrait: the key light
// stands high (about 40 degrees above the camera) and to the left, so that brow raises, frowns
// and cheek raises cast graded shading instead of facing the light flat; a weak fill from the
// lower right keeps the shadow side readable.
uniform int u_portrait;
const vec3 kClassicLight = normalize(vec3(-0.4, 0.55, 1.0));
const vec3 kPortraitLight = normalize(vec3(-0.45, 0.85, 1.0));
const vec3 kFill = normalize(vec3(0.7, -0.1, 1.0));
void main() {
    vec3 v = normalize(-v_position);
    float len = length(v_normal);
    vec3 n = len > 1e-12 ? v_normal / len : v;
    // Two-sided: the mouth interior and lip backs are seen from behind their outward normals.
    if (dot(n, v) < 0.0) n = -n;
    bool portrait = u_portrait != 0;
    vec3 kLight = portrait ? kPortraitLight : kClassicLight;
    float diffuse = max(dot(n, kLight), 0.0);
    float fill = portrait ? 0.22 * max(dot(n, kFill), 0.0) : 0.0;
    float ambient = (portrait ? 0.12 : 0.16) + 0.06 * n.y;  // a faint sky/ground split
    vec3 h = normalize(kLight + v);
    float specular = portrait ? 0.12 * pow(max(dot(n, h), 0.0), 28.0) : 0.10 * pow(max(dot(n, h), 0.0), 24.0);
    // Skin and lip: the colour changes where the interpolated distance to the lip border crosses
    // zero (antialiased over 0.3 mm), not along the triangle edges between lip and skin vertices.
    vec3 albedo = mix(v_albedo, mix(u_albedo[0], u_albedo[1], smoothstep(-0.15, 0.15, v_lip.x)), v_lip.y);
    vec3 linear = albedo * (ambient + (portrait ? 0.80 : 0.84) * diffuse + fill) + vec3(specular);
    o_colour = vec4(pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
)";

// Overlay quads come in pixels; `a_local` spans [-1, 1] across a dot so the fragment shader can
// cut it round, and stays on the unit circle across a line so lines are never cut.
constexpr const char* kOverlayVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec2 a_local;
layout(location = 2) in vec3 a_colour;
uniform vec2 u_viewport;
out vec2 v_local;
out vec3 v_colour;
void main() {
    v_local = a_local;
    v_colour = a_colour;
    gl_Position = vec4(a_pixel / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kOverlayFragmentShader = R"(#version 330 core
in vec2 v_local;
in vec3 v_colour;
out vec4 o_colour;
void main() {
    if (dot(v_local, v_local) > 1.0) discard;
    o_colour = vec4(v_colour, 1.0);
}
)";

GLuint compile_shader(const GlApi& gl, GLenum kind, const char* source, const char* name) {
    const GLuint shader = gl.CreateShader(kind);
    if (shader == 0) check_gl(gl, std::string("glCreateShader(") + name + ")");
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
        gl.GetShaderInfoLog(shader, length, nullptr, log.data());
        gl.DeleteShader(shader);
        throw std::runtime_error(std::string("OpenGL: compiling shader ") + name +
                                 " failed (GL_COMPILE_STATUS = GL_FALSE): " + log.c_str());
    }
    return shader;
}

GLuint link_program(const GlApi& gl, const char* vertex, const char* fragment, const char* name) {
    const GLuint vs = compile_shader(gl, GL_VERTEX_SHADER, vertex, name);
    GLuint fs = 0;
    try {
        fs = compile_shader(gl, GL_FRAGMENT_SHADER, fragment, name);
    } catch (...) {
        gl.DeleteShader(vs);
        throw;
    }
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    // The program keeps the compiled stages alive; the shader objects are no longer needed.
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
        gl.GetProgramInfoLog(program, length, nullptr, log.data());
        gl.DeleteProgram(program);
        throw std::runtime_error(std::string("OpenGL: linking program ") + name +
                                 " failed (GL_LINK_STATUS = GL_FALSE): " + log.c_str());
    }
    return program;
}

GLint uniform(const GlApi& gl, GLuint program, const char* name) {
    const GLint location = gl.GetUniformLocation(program, name);
    if (location < 0)
        throw std::runtime_error(std::string("OpenGL: uniform ") + name + " not found");
    return location;
}

// ---- camera ----------------------------------------------------------------------------------

struct Sphere {
    glm::dvec3 centre{0.0};
    double radius = 0.0;
};

//! Centre of the bounding box and the farthest point from it: not minimal, but stable from frame
//! to frame, which matters more for animation than a tight fit.
template <typename Points>
Sphere bounding_sphere(const Points& points) {
    Sphere s;
    if (points.empty()) return s;
    glm::dvec3 lo = points.front(), hi = points.front();
    for (const glm::dvec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    s.centre = 0.5 * (lo + hi);
    double r2 = 0.0;
    for (const glm::dvec3& p : points) r2 = std::max(r2, glm::dot(p - s.centre, p - s.centre));
    s.radius = std::sqrt(r2);
    return s;
}

//! Unit vector from the framed point toward the camera; +y is always up in the image.
//!  - Front: camera on +z looking down -z; the subject's left (+x) is on the image's right.
//!  - Profile: camera on the subject's right side (-x) looking toward +x, so the face (+z)
//!    points to the image's right, as in a clinical right-profile photograph.
//!  - ThreeQuarter: halfway (45 degrees) from Front toward Profile, raised 12 degrees.
glm::dvec3 view_direction(View view) {
    switch (view) {
    case View::Front: return {0.0, 0.0, 1.0};
    case View::Profile: return {-1.0, 0.0, 0.0};  // subject's right side
    case View::ThreeQuarter: {
        const double yaw = glm::radians(kThreeQuarterYaw);
        const double pitch = glm::radians(kThreeQuarterPitch);
        return {-std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
    }
    }
    throw InvalidInput("RenderOptions.view: not a View value");
}

struct Camera {
    glm::dmat4 view{1.0};
    glm::dmat4 projection{1.0};
    double overlay_near = 1e-3;  //!< segments are clipped this far in front of the eye (mm)
};

Camera make_camera(const RenderMesh& mesh, const RenderOptions& options, int width, int height) {
    Sphere frame;
    if (options.radius > 0.0) {
        frame = {options.target, options.radius};
    } else if (!mesh.positions.empty()) {
        frame = bounding_sphere(mesh.positions);
    } else {
        std::vector<glm::dvec3> ends;
        for (const Segment& s : options.segments) {
            ends.push_back(s.a);
            ends.push_back(s.b);
        }
        frame = ends.empty() ? Sphere{options.target, 0.0} : bounding_sphere(ends);
    }
    if (!(frame.radius > 1e-9)) frame.radius = 1.0;  // a single point: any scale will do

    const double aspect = static_cast<double>(width) / static_cast<double>(height);
    const double half_y = glm::radians(options.fov_y_degrees) / 2.0;
    const double half_x = std::atan(aspect * std::tan(half_y));
    const double distance = kFramingMargin * frame.radius / std::sin(std::min(half_x, half_y));

    const glm::dvec3 direction = view_direction(options.view);
    const glm::dvec3 eye = frame.centre + distance * direction;
    Camera camera;
    camera.view = glm::lookAt(eye, frame.centre, glm::dvec3(0.0, 1.0, 0.0));
    camera.overlay_near = 1e-3 * distance;

    // Depth range from what is drawn, not from the framing sphere: a tight `radius` around the
    // lips must not clip the nose or the back of the head.
    const Sphere drawn = mesh.positions.empty() ? frame : bounding_sphere(mesh.positions);
    const double centre_depth = glm::dot(eye - drawn.centre, direction);
    double far = (centre_depth + drawn.radius) * 1.01;
    if (!(far > 0.0)) far = 1.0;  // everything behind the camera: nothing to see anyway
    const double near = std::max((centre_depth - drawn.radius) * 0.99, far * 1e-4);
    camera.projection = glm::perspective(2.0 * half_y, aspect, near, far);
    return camera;
}

// ---- overlay geometry ------------------------------------------------------------------------

//! Appends one overlay vertex: pixel position, local shape coordinate, colour.
void push_overlay(std::vector<float>& out, glm::dvec2 pixel, glm::vec2 local, glm::vec3 colour) {
    out.insert(out.end(), {static_cast<float>(pixel.x), static_cast<float>(pixel.y), local.x,
                           local.y, colour.r, colour.g, colour.b});
}

void push_quad(std::vector<float>& out, const std::array<glm::dvec2, 4>& corners,
               const std::array<glm::vec2, 4>& locals, glm::vec3 colour) {
    for (int i : {0, 1, 2, 0, 2, 3}) push_overlay(out, corners[i], locals[i], colour);
}

void push_dot(std::vector<float>& out, glm::dvec2 centre, double radius, glm::vec3 colour) {
    push_quad(out,
              {centre + glm::dvec2(-radius, -radius), centre + glm::dvec2(radius, -radius),
               centre + glm::dvec2(radius, radius), centre + glm::dvec2(-radius, radius)},
              {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}, colour);
}

//! Builds screen-space quads for the segments: every line first, then the end dots over them
//! (attachment small, insertion large, each with a dark rim so it reads against its own line).
void build_overlay(const std::vector<Segment>& segments, const Camera& camera, int width,
                   int height, std::vector<float>& out) {
    out.clear();
    if (segments.empty()) return;
    const glm::dvec2 size(width, height);
    const double scale = std::max(1.0, height / 480.0);
    const double half_width = 1.5 * scale;
    const double attachment_radius = 2.5 * scale, insertion_radius = 4.0 * scale;
    const double rim = 1.0 * scale;

    struct Projected {
        glm::dvec2 a, b;
        bool a_visible, b_visible;
        glm::vec3 rgb;
    };
    std::vector<Projected> projected;
    projected.reserve(segments.size());
    for (const Segment& s : segments) {
        glm::dvec4 va = camera.view * glm::dvec4(s.a, 1.0);
        glm::dvec4 vb = camera.view * glm::dvec4(s.b, 1.0);
        // Clip in view space just in front of the eye, so points behind the camera cannot flip
        // through, while points between the eye and the mesh's near plane still show.
        const double da = -va.z - camera.overlay_near, db = -vb.z - camera.overlay_near;
        if (da < 0.0 && db < 0.0) continue;
        const bool a_visible = da >= 0.0, b_visible = db >= 0.0;
        if (!a_visible) va = va + (da / (da - db)) * (vb - va);
        if (!b_visible) vb = vb + (db / (db - da)) * (va - vb);
        const auto to_pixel = [&](const glm::dvec4& v) {
            const glm::dvec4 c = camera.projection * v;  // c.w = -v.z >= overlay_near > 0
            return (glm::dvec2(c.x, c.y) / c.w * 0.5 + 0.5) * size;
        };
        projected.push_back({to_pixel(va), to_pixel(vb), a_visible, b_visible, s.rgb});
    }

    for (const Projected& p : projected) {
        const glm::dvec2 d = p.b - p.a;
        const double length = glm::length(d);
        if (!(length > 1e-6)) continue;  // seen end-on: the dots show it
        const glm::dvec2 n = glm::dvec2(-d.y, d.x) / length * half_width;
        push_quad(out, {p.a - n, p.b - n, p.b + n, p.a + n},
                  {glm::vec2(0, -1), glm::vec2(0, -1), glm::vec2(0, 1), glm::vec2(0, 1)}, p.rgb);
    }
    for (const Projected& p : projected) {
        const glm::vec3 dark = p.rgb * 0.3f;
        if (p.a_visible) {
            push_dot(out, p.a, attachment_radius + rim, dark);
            push_dot(out, p.a, attachment_radius, p.rgb);
        }
        if (p.b_visible) {
            push_dot(out, p.b, insertion_radius + rim, dark);
            push_dot(out, p.b, insertion_radius, p.rgb);
        }
    }
}

//! Sample count from ORIS_RENDER_MSAA: unset or empty means 0. \throw std::runtime_error if the
//! value is not a small non-negative integer, so a typo is not silently ignored.
int requested_samples() {
    const char* value = std::getenv(kSamplesVariable);
    if (value == nullptr || *value == '\0') return 0;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (*end != '\0' || n < 0 || n > 64)
        throw std::runtime_error(std::string(kSamplesVariable) + "='" + value +
                                 "': expected a sample count such as 0 or 4");
    return static_cast<int>(n);
}

// ---- validation ------------------------------------------------------------------------------

bool finite(const glm::dvec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void validate(const RenderMesh& mesh, const RenderOptions& options) {
    const std::size_t n = mesh.positions.size();
    if (!mesh.regions.empty() && mesh.regions.size() != n)
        throw InvalidInput("RenderMesh.regions: has " + std::to_string(mesh.regions.size()) +
                           " entries, expected 0 or one per position (" + std::to_string(n) + ")");
    for (std::size_t i = 0; i < mesh.regions.size(); ++i)
        if (static_cast<unsigned>(mesh.regions[i]) >= static_cast<unsigned>(kRegionCount))
            throw InvalidInput("RenderMesh.regions[" + std::to_string(i) + "] = " +
                               std::to_string(static_cast<unsigned>(mesh.regions[i])) +
                               " is not a Region");
    for (std::size_t i = 0; i < n; ++i)
        if (!finite(mesh.positions[i]))
            throw InvalidInput("RenderMesh.positions[" + std::to_string(i) + "] is not finite");
    if (!mesh.lip_border_mm.empty() && mesh.lip_border_mm.size() != mesh.positions.size())
        throw InvalidInput("RenderMesh.lip_border_mm: has " + std::to_string(mesh.lip_border_mm.size()) +
                           " values for " + std::to_string(mesh.positions.size()) + " vertices");
    for (std::size_t i = 0; i < mesh.lip_border_mm.size(); ++i)
        if (!std::isfinite(mesh.lip_border_mm[i]))
            throw InvalidInput("RenderMesh.lip_border_mm[" + std::to_string(i) + "] is not finite");
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const int v = mesh.triangles[t][static_cast<std::size_t>(k)];
            if (v < 0 || static_cast<std::size_t>(v) >= n)
                throw InvalidInput("RenderMesh.triangles[" + std::to_string(t) + "][" +
                                   std::to_string(k) + "] = " + std::to_string(v) +
                                   " is outside positions (size " + std::to_string(n) + ")");
        }
    for (std::size_t i = 0; i < options.segments.size(); ++i)
        if (!finite(options.segments[i].a) || !finite(options.segments[i].b))
            throw InvalidInput("RenderOptions.segments[" + std::to_string(i) +
                               "]: endpoint is not finite");
    if (!finite(options.target) || !std::isfinite(options.radius))
        throw InvalidInput("RenderOptions.target/radius: not finite");
    if (!(options.fov_y_degrees > 0.1 && options.fov_y_degrees < 120.0))
        throw InvalidInput("RenderOptions.fov_y_degrees = " + std::to_string(options.fov_y_degrees) +
                           ": expected 0.1 < value < 120");
}

}  // namespace

// ---- public ----------------------------------------------------------------------------------

View parse_view(const std::string& name) {
    if (name == "front") return View::Front;
    if (name == "profile") return View::Profile;
    if (name == "three-quarter" || name == "three_quarter") return View::ThreeQuarter;
    throw InvalidInput("view: unknown value '" + name +
                       "'; expected one of: front, profile, three-quarter");
}

struct Renderer::Impl {
    Impl(int w, int h, int requested);
    void create_framebuffers();
    void create_pipelines();
    void upload_mesh(const RenderMesh& mesh);
    Image draw(const RenderMesh& mesh, const RenderOptions& options);

    int width, height;
    EglSession egl;  // destroying the context frees every GL object below with it
    GlApi gl;
    int samples = 0;
    GLuint draw_fbo = 0, draw_colour = 0, draw_depth = 0;  // multisampled when samples > 0
    GLuint resolve_fbo = 0, resolve_colour = 0;             // only when samples > 0
    GLuint mesh_program = 0, overlay_program = 0;
    GLint u_view = -1, u_projection = -1;
    GLuint mesh_vao = 0, vertex_vbo = 0, region_vbo = 0, index_ebo = 0;
    GLuint overlay_vao = 0, overlay_vbo = 0;

    // What the GPU buffers hold now: topology and regions rarely change during an animation.
    std::vector<std::array<int, 3>> gpu_triangles;
    std::vector<std::uint8_t> gpu_regions;

    // Scratch reused between frames to avoid per-frame allocation.
    std::vector<glm::dvec3> normals;
    std::vector<float> vertices;  // position xyz, normal xyz
    std::vector<std::uint8_t> regions;
    std::vector<float> overlay;
    std::vector<std::uint8_t> rgba;
};

Renderer::Impl::Impl(int w, int h, int requested) : width(w), height(h) {
    if (w <= 0 || h <= 0)
        throw InvalidInput("Renderer: size " + std::to_string(w) + "x" + std::to_string(h) +
                           " must be positive");
    open_egl(egl);
    gl = detail::load_gl();
    const char* version = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
    int major = 0, minor = 0;
    if (version == nullptr || std::sscanf(version, "%d.%d", &major, &minor) != 2 ||
        major * 10 + minor < 33)
        throw std::runtime_error(std::string("OpenGL: need 3.3 core, context reports ") +
                                 (version ? version : "no GL_VERSION"));
    if (requested < 0 && requested != kSamplesFromEnvironment)
        throw InvalidInput("Renderer: samples = " + std::to_string(requested) +
                           ": expected 0 or more, or kSamplesFromEnvironment");
    samples = requested == kSamplesFromEnvironment ? requested_samples() : requested;
    create_framebuffers();
    create_pipelines();
    check_gl(gl, "renderer setup");
    egl.release_current();  // see draw(): current only while a call is running
}

void Renderer::Impl::create_framebuffers() {
    GLint max_size = 0, max_samples = 0;
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (width > max_size || height > max_size)
        throw std::runtime_error("OpenGL: " + std::to_string(width) + "x" +
                                 std::to_string(height) + " exceeds GL_MAX_RENDERBUFFER_SIZE " +
                                 std::to_string(max_size));
    samples = std::min(samples, static_cast<int>(max_samples));
    if (samples == 1) samples = 0;  // one sample is plain rendering; skip the resolve blit

    auto storage = [&](GLenum format) {
        if (samples > 0)
            gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
        else
            gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    };
    gl.GenRenderbuffers(1, &draw_colour);
    gl.BindRenderbuffer(GL_RENDERBUFFER, draw_colour);
    storage(GL_RGBA8);
    gl.GenRenderbuffers(1, &draw_depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, draw_depth);
    storage(GL_DEPTH_COMPONENT24);
    gl.GenFramebuffers(1, &draw_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_colour);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth);
    GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("OpenGL: draw framebuffer incomplete: status " + hex(status));

    if (samples > 0) {
        gl.GenRenderbuffers(1, &resolve_colour);
        gl.BindRenderbuffer(GL_RENDERBUFFER, resolve_colour);
        gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
        gl.GenFramebuffers(1, &resolve_fbo);
        gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
        gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                   resolve_colour);
        status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error("OpenGL: resolve framebuffer incomplete: status " +
                                     hex(status));
    }
    check_gl(gl, "framebuffer creation");
}

void Renderer::Impl::create_pipelines() {
    mesh_program = link_program(gl, kMeshVertexShader, kMeshFragmentShader, "mesh");
    overlay_program = link_program(gl, kOverlayVertexShader, kOverlayFragmentShader, "overlay");

    gl.UseProgram(mesh_program);
    u_view = uniform(gl, mesh_program, "u_view");
    u_projection = uniform(gl, mesh_program, "u_projection");
    std::array<glm::vec3, kRegionCount> linear{};
    for (std::size_t i = 0; i < linear.size(); ++i)
        linear[i] = glm::pow(kRegionAlbedo[i], glm::vec3(2.2f));
    gl.Uniform3fv(uniform(gl, mesh_program, "u_albedo"), kRegionCount, glm::value_ptr(linear[0]));
    gl.UseProgram(overlay_program);
    gl.Uniform2f(uniform(gl, overlay_program, "u_viewport"), static_cast<float>(width),
                 static_cast<float>(height));
    gl.UseProgram(0);

    gl.GenVertexArrays(1, &mesh_vao);
    gl.BindVertexArray(mesh_vao);
    gl.GenBuffers(1, &vertex_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vertex_vbo);
    constexpr GLsizei stride = 8 * sizeof(float);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<const void*>(3 * sizeof(float)));
    gl.EnableVertexAttribArray(3);
    gl.VertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<const void*>(6 * sizeof(float)));
    gl.GenBuffers(1, &region_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, region_vbo);
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribIPointer(2, 1, GL_UNSIGNED_BYTE, 1, nullptr);
    gl.GenBuffers(1, &index_ebo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_ebo);  // recorded in the VAO

    gl.GenVertexArrays(1, &overlay_vao);
    gl.BindVertexArray(overlay_vao);
    gl.GenBuffers(1, &overlay_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    constexpr GLsizei overlay_stride = 7 * sizeof(float);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, overlay_stride, nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, overlay_stride,
                           reinterpret_cast<const void*>(2 * sizeof(float)));
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, overlay_stride,
                           reinterpret_cast<const void*>(4 * sizeof(float)));
    gl.BindVertexArray(0);
    check_gl(gl, "pipeline creation");
}

void Renderer::Impl::upload_mesh(const RenderMesh& mesh) {
    const std::size_t n = mesh.positions.size();

    // Area-weighted vertex normals: the unnormalised face cross product is twice the area.
    normals.assign(n, glm::dvec3(0.0));
    for (const auto& t : mesh.triangles) {
        const glm::dvec3& p0 = mesh.positions[static_cast<std::size_t>(t[0])];
        const glm::dvec3& p1 = mesh.positions[static_cast<std::size_t>(t[1])];
        const glm::dvec3& p2 = mesh.positions[static_cast<std::size_t>(t[2])];
        const glm::dvec3 face = glm::cross(p1 - p0, p2 - p0);
        for (int v : t) normals[static_cast<std::size_t>(v)] += face;
    }
    vertices.resize(8 * n);
    for (std::size_t i = 0; i < n; ++i) {
        const double len = glm::length(normals[i]);
        const glm::dvec3 normal = len > 0.0 ? normals[i] / len : glm::dvec3(0.0);
        float* v = &vertices[8 * i];
        v[0] = static_cast<float>(mesh.positions[i].x);
        v[1] = static_cast<float>(mesh.positions[i].y);
        v[2] = static_cast<float>(mesh.positions[i].z);
        v[3] = static_cast<float>(normal.x);
        v[4] = static_cast<float>(normal.y);
        v[5] = static_cast<float>(normal.z);
        v[6] = mesh.lip_border_mm.empty() ? 0.0f : mesh.lip_border_mm[i];
        // the border colours skin and lip vertices; the others keep their region's colour
        const Region r = mesh.regions.empty() ? Region::Skin : mesh.regions[i];
        v[7] = !mesh.lip_border_mm.empty() && (r == Region::Skin || r == Region::Lip) ? 1.0f : 0.0f;
    }
    gl.BindBuffer(GL_ARRAY_BUFFER, vertex_vbo);
    // Full re-specification lets the driver hand us fresh storage instead of waiting on the GPU.
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                  vertices.data(), GL_STREAM_DRAW);

    if (mesh.regions.empty()) {
        regions.assign(n, static_cast<std::uint8_t>(Region::Skin));
    } else {
        regions.resize(n);
        for (std::size_t i = 0; i < n; ++i) regions[i] = static_cast<std::uint8_t>(mesh.regions[i]);
    }
    if (regions != gpu_regions) {
        gl.BindBuffer(GL_ARRAY_BUFFER, region_vbo);
        gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(regions.size()), regions.data(),
                      GL_STATIC_DRAW);
        gpu_regions = regions;
    }

    if (mesh.triangles != gpu_triangles) {
        static_assert(sizeof(std::array<int, 3>) == 3 * sizeof(GLuint));
        gl.BindVertexArray(mesh_vao);  // the element buffer binding lives in the VAO
        gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                      static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(std::array<int, 3>)),
                      mesh.triangles.data(), GL_STATIC_DRAW);
        gpu_triangles = mesh.triangles;
    }
}

Image Renderer::Impl::draw(const RenderMesh& mesh, const RenderOptions& options) {
    // The context is current only inside render(): a context left current on a worker thread
    // that exits is never freed (Mesa leaks ~1 MB) and cannot be taken by another thread. The
    // bind/unbind pair costs ~0.2 ms a frame on llvmpipe.
    egl.make_current();
    struct ReleaseOnExit {
        const EglSession& session;
        ~ReleaseOnExit() { session.release_current(); }
    } release{egl};
    const Camera camera = make_camera(mesh, options, width, height);

    gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    gl.Viewport(0, 0, width, height);
    const glm::vec3 bg = glm::clamp(options.background, glm::vec3(0.0f), glm::vec3(1.0f));
    gl.ClearColor(bg.r, bg.g, bg.b, 1.0f);
    gl.DepthMask(GL_TRUE);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    if (!mesh.triangles.empty()) {
        upload_mesh(mesh);
        gl.Enable(GL_DEPTH_TEST);
        gl.DepthFunc(GL_LESS);
        gl.UseProgram(mesh_program);
        std::array<glm::vec3, kRegionCount> linear{};  // albedos in linear space; the lip's is an option
        for (std::size_t i = 0; i < linear.size(); ++i)
            linear[i] = glm::pow(i == static_cast<std::size_t>(Region::Lip)
                                     ? glm::clamp(options.lip_rgb, glm::vec3(0.0f), glm::vec3(1.0f))
                                     : kRegionAlbedo[i],
                                 glm::vec3(2.2f));
        gl.Uniform3fv(uniform(gl, mesh_program, "u_albedo"), kRegionCount, glm::value_ptr(linear[0]));
        const glm::mat4 view(camera.view), projection(camera.projection);
        gl.UniformMatrix4fv(u_view, 1, GL_FALSE, glm::value_ptr(view));
        gl.Uniform1i(uniform(gl, mesh_program, "u_portrait"), options.lighting == Lighting::Portrait ? 1 : 0);
        gl.UniformMatrix4fv(u_projection, 1, GL_FALSE, glm::value_ptr(projection));
        gl.BindVertexArray(mesh_vao);
        gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * mesh.triangles.size()),
                        GL_UNSIGNED_INT, nullptr);
    }

    build_overlay(options.segments, camera, width, height, overlay);
    if (!overlay.empty()) {
        gl.Disable(GL_DEPTH_TEST);  // muscles below the skin stay visible
        gl.UseProgram(overlay_program);
        gl.BindVertexArray(overlay_vao);
        gl.BindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
        gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(overlay.size() * sizeof(float)),
                      overlay.data(), GL_STREAM_DRAW);
        gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(overlay.size() / 7));
    }
    gl.BindVertexArray(0);

    if (samples > 0) {
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
        gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
        gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                           GL_NEAREST);
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    } else {
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
    }
    // RGBA matches the renderbuffer, which keeps the driver on its fast copy path; dropping
    // alpha on the CPU while flipping rows is cheap.
    const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
    rgba.resize(w * h * 4);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    check_gl(gl, "rendering a frame");

    Image image;
    image.width = width;
    image.height = height;
    image.rgb.resize(w * h * 3);
    for (std::size_t y = 0; y < h; ++y) {
        const std::uint8_t* src = &rgba[(h - 1 - y) * w * 4];  // GL rows run bottom to top
        std::uint8_t* dst = &image.rgb[y * w * 3];
        for (std::size_t x = 0; x < w; ++x) {
            dst[3 * x + 0] = src[4 * x + 0];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
        }
    }
    return image;
}

Renderer::Renderer(int width, int height, int samples)
    : impl_(std::make_unique<Impl>(width, height, samples)) {}

Renderer::~Renderer() = default;

std::vector<glm::dvec2> project_to_pixels(const RenderMesh& mesh,
                                          const RenderOptions& options,
                                          int width,
                                          int height,
                                          const std::vector<glm::dvec3>& points) {
    if (width <= 0 || height <= 0) throw InvalidInput("project_to_pixels: the picture has no pixels");
    const Camera camera = make_camera(mesh, options, width, height);
    std::vector<glm::dvec2> out;
    out.reserve(points.size());
    for (const auto& p : points) {
        const glm::dvec4 c = camera.projection * camera.view * glm::dvec4(p, 1.0);
        const double w = std::abs(c.w) > 1e-12 ? c.w : 1e-12;
        out.push_back({(c.x / w + 1.0) * 0.5 * width, (1.0 - c.y / w) * 0.5 * height});
    }
    return out;
}

Image Renderer::render(const RenderMesh& mesh, const RenderOptions& options) {
    validate(mesh, options);
    return impl_->draw(mesh, options);
}

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
int Renderer::samples() const { return impl_->samples; }

}  // namespace oris::render
