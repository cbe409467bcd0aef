#pragma once
//! \file Headless rendering of a face mesh: EGL surfaceless on Mesa (software llvmpipe is fine),
//! OpenGL 3.3 core, into an offscreen framebuffer. Needs no display and no GPU.
//!
//! The renderer knows nothing about muscles: it draws triangles with a region per vertex and an
//! optional list of 3-D line segments (muscles drawn from attachment to insertion).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace oris::render {

//! What a vertex is, for colouring. Teeth, gums, tongue and the iris belong to the mouth and eye
//! parts placed on a face (rig/mouth_parts.h); Eye is the sclera (or a mesh's filled eye).
enum class Region : std::uint8_t {
    Skin = 0,
    Lip = 1,
    Interior = 2,
    Eye = 3,
    Teeth = 4,
    Gum = 5,
    Tongue = 6,
    Iris = 7,
};
inline constexpr int kRegionCount = 8;

//! Multisample count of stills (`oris pose`, pictures, contact sheets): smooth silhouettes.
inline constexpr int kStillSamples = 4;
//! Renderer's sample count taken from the ORIS_RENDER_MSAA environment variable (default 0):
//! animation frames, where 4x multisampling costs a third of the frame rate on llvmpipe.
inline constexpr int kSamplesFromEnvironment = -1;

//! A triangle mesh in millimetres, right-handed, +y up, +z out of the face, +x to the subject's left.
struct RenderMesh {
    std::vector<glm::dvec3> positions;          //!< #V
    std::vector<std::array<int, 3>> triangles;  //!< #F, counter-clockwise seen from outside
    std::vector<Region> regions;                //!< #V, or empty for all skin
    //! #V, or empty: where given, Skin and Lip vertices are coloured by this signed distance to
    //! the lip border (mm, > 0 on the lip), interpolated over each triangle, so the border follows
    //! the curve rather than the triangle edges. Other regions keep their colour; give them a
    //! value on the side they meet (> 0 for the mouth interior, < 0 for the eyes and parts).
    std::vector<float> lip_border_mm;
};

//! A coloured 3-D segment drawn over the shaded mesh (not depth-tested against it, so muscles
//! below the skin stay visible), with round dots at both ends.
struct Segment {
    glm::dvec3 a, b;
    glm::vec3 rgb{1.0f, 0.2f, 0.2f};
};

enum class View { Front, Profile, ThreeQuarter };

//! Classic: one key light at the upper left of the camera (what capture's render tests were
//! calibrated on). Portrait: a high raking key light and a weak fill, so that brow and cheek
//! actions shade visibly (face pictures, contact sheets and animation frames use it).
enum class Lighting { Classic, Portrait };

//! Parses "front", "profile", "three-quarter". \throw oris::InvalidInput naming the value.
View parse_view(const std::string& name);

struct RenderOptions {
    View view = View::Front;
    std::vector<Segment> segments;
    //! Framing: the camera looks at `target` (mm) and fits a sphere of `radius` (mm) in view.
    //! radius <= 0 frames the whole mesh's bounding sphere.
    glm::dvec3 target{0.0};
    double radius = 0.0;
    glm::vec3 background{0.18f, 0.20f, 0.24f};
    //! Albedo of Region::Lip, sRGB 0..1 (a saturated paint colour makes painted-lip test clips).
    glm::vec3 lip_rgb{0.74f, 0.23f, 0.26f};
    //! Vertical field of view, degrees, in (0.1, 120). The camera keeps the framing, so a narrow
    //! field puts it far away: at 0.5 degrees and a 38 mm radius it stands ~9 m off, so scale varies
    //! by ~0.2 % over 20 mm of depth (nearly orthographic).
    double fov_y_degrees = 25.0;
    Lighting lighting = Lighting::Classic;
};

//! An 8-bit RGB image, rows top to bottom.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  //!< width*height*3
};

//! Owns one EGL context and framebuffer; reuse it for many frames (animation).
//! Not thread-safe; one renderer per thread.
class Renderer {
public:
    //! `samples`: multisample count (0 or 1 = none, kStillSamples for stills), or
    //! kSamplesFromEnvironment. It is capped at what the driver offers.
    //! \throw std::runtime_error when no EGL device/context can be made (message says why).
    Renderer(int width, int height, int samples = kSamplesFromEnvironment);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    //! Renders one frame. Normals are recomputed from the positions every call.
    //! \throw oris::InvalidInput when triangles index outside positions or regions has the wrong size.
    Image render(const RenderMesh& mesh, const RenderOptions& options);

    int width() const;
    int height() const;
    //! The multisample count in use (0: none).
    int samples() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

//! Where `points` (mm) land in a `width` x `height` picture of `mesh` rendered with `options`
//! (the same camera as Renderer::render): pixels, x right, y down (rows top to bottom, pixel
//! centres at +0.5). Needs no renderer.
std::vector<glm::dvec2> project_to_pixels(const RenderMesh& mesh,
                                          const RenderOptions& options,
                                          int width,
                                          int height,
                                          const std::vector<glm::dvec3>& points);

//! The PNG file of an image, in memory.
//! \throw oris::InvalidInput when the image's size and bytes disagree; oris::IoError when
//! encoding fails.
std::vector<std::uint8_t> encode_png(const Image& image);

//! Writes a PNG atomically. \throw oris::IoError naming the path.
void write_png(const std::filesystem::path& path, const Image& image);

//! Reads a PNG file as 8-bit RGB (any PNG colour type is converted; alpha is dropped onto black).
//! \throw oris::IoError naming the path when it cannot be read or decoded.
Image read_png(const std::filesystem::path& path);

}  // namespace oris::render
