#pragma once
//! \file Pictures of a rigged face: a posed face rendered with its regions (and muscles, if asked),
//! labels on such pictures, and contact sheets of them.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/render.h"
#include "rig/mouth_parts.h"
#include "rig/rig_io.h"
#include "rig/vocab/lip_track.h"

namespace oris::media {

//! Mouth and eye parts drawn with a face (rig/mouth_parts.h poses them): extra triangles with
//! their own regions, in the face's millimetres.
struct ExtraParts {
    std::vector<glm::dvec3> positions;
    std::vector<std::array<int, 3>> triangles;
    std::vector<render::Region> regions;
};

//! The mouth and eye parts posed at `posed` (rig::pose_mouth_parts), as extra render geometry.
ExtraParts extra_parts(const rig::MouthParts& parts, const std::vector<glm::dvec3>& posed);

//! Framing of a face picture: the whole face, forehead to chin, from the rest landmarks.
//! The forehead is taken this many face scales above the eye line (the hairline of an adult
//! stands about 75 mm above the eye corners, s ~ 90 mm); the chin gets a margin below P8.
inline constexpr double kForeheadAboveEyes = 0.85;
inline constexpr double kMarginBelowChin = 0.08;
//! The sphere (centre, radius in mm) that frames `face` from forehead to chin.
std::pair<glm::dvec3, double> face_framing(const rig::RiggedFace& face);

//! Per rest vertex of `face`, its signed distance (mm) to the vermilion border
//! (rig::vermilion_border) in the face plane for the renderer's lip colouring
//! (render::RenderMesh::lip_border_mm): > 0 on the lips, < 0 on the skin (and on skin behind the
//! lips), 1 on the mouth interior, -1 on the eyes.
std::vector<float> lip_border_distances(const rig::RiggedFace& face);

//! Renders `positions` (the rig's cut mesh) with the rig's regions, framed forehead to chin;
//! muscles as segments if asked; `parts` (teeth, tongue, eyes) drawn with it when given.
render::Image render_face(render::Renderer& renderer,
                          const rig::RiggedFace& face,
                          const std::vector<glm::dvec3>& positions,
                          render::View view,
                          bool show_muscles,
                          const ExtraParts* parts = nullptr);

//! The mouth front on, framed like a video mouth crop (capture/mouth_crops.h: about twice the
//! mouth's rest width square, in a square renderer), and where the rig's 20 mouth landmarks
//! (iBUG 48-67, posed) and its face scale (rest outer eye corners) land in it, in pixels.
struct MouthPicture {
    render::Image image;
    std::array<glm::dvec2, kMouthPointCount> mouth_px{};  //!< x right, y down
    double face_scale_px = 0;
};
MouthPicture render_mouth(render::Renderer& renderer,
                          const rig::RiggedFace& face,
                          const std::vector<glm::dvec3>& positions,
                          const ExtraParts* parts = nullptr);

//! Writes `text` (e.g. a viseme code or an emotion name) in the top-left corner of `image`, white
//! on a translucent dark plate, sized to the image.
void label_image(render::Image& image, const std::string& text);

//! Pastes images into a grid (all the same size), with a gap.
render::Image contact_sheet(const std::vector<render::Image>& images, int columns);

//! One cell of a labelled contact sheet: a picture and the two-line caption under it.
struct SheetCell {
    render::Image image;
    std::string title;   //!< bold first line: a viseme code, an emotion, a muscle
    std::string detail;  //!< second line: the example word, the weight, the contraction
};

//! The caption strip under each cell: its colour (sRGB) and its height for a cell `width` wide.
inline constexpr std::array<std::uint8_t, 3> kCaptionStripRgb{26, 29, 36};
int caption_strip_height(int width);
//! Where cell `index` of a labelled sheet starts (top-left pixel of its picture), for a sheet
//! of cells `width` x `height` pixels in `columns` columns.
std::array<int, 2> labelled_cell_origin(int index, int columns, int width, int height);
//! Cells in a grid (all pictures the same size), each with its caption strip under it: the
//! title in bold white, the detail in light grey, both centred and shrunk to fit the cell.
//! \throw oris::InvalidInput when the pictures differ in size or columns < 1.
render::Image labelled_sheet(const std::vector<SheetCell>& cells, int columns);

}  // namespace oris::media
