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

//! What a vertex is, for colouring.
enum class Region : std::uint8_t { Skin = 0, Lip = 1, Interior = 2, Eye = 3 };

//! A triangle mesh in millimetres, right-handed, +y up, +z out of the face, +x to the subject's left.
struct RenderMesh {
    std::vector<glm::dvec3> positions;          //!< #V
    std::vector<std::array<int, 3>> triangles;  //!< #F, counter-clockwise seen from outside
    std::vector<Region> regions;                //!< #V, or empty for all skin
};

//! A coloured 3-D segment drawn over the shaded mesh (not depth-tested against it, so muscles
//! below the skin stay visible), with round dots at both ends.
struct Segment {
    glm::dvec3 a, b;
    glm::vec3 rgb{1.0f, 0.2f, 0.2f};
};

enum class View { Front, Profile, ThreeQuarter };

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
    //! \throw std::runtime_error when no EGL device/context can be made (message says why).
    Renderer(int width, int height);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    //! Renders one frame. Normals are recomputed from the positions every call.
    //! \throw oris::InvalidInput when triangles index outside positions or regions has the wrong size.
    Image render(const RenderMesh& mesh, const RenderOptions& options);

    int width() const;
    int height() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

//! The PNG file of an image, in memory.
//! \throw oris::InvalidInput when the image's size and bytes disagree; oris::IoError when
//! encoding fails.
std::vector<std::uint8_t> encode_png(const Image& image);

//! Writes a PNG atomically. \throw oris::IoError naming the path.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace oris::render
