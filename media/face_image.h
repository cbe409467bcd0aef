#pragma once
//! \file Pictures of a rigged face: a posed face rendered with its regions (and muscles, if asked),
//! labels on such pictures, and contact sheets of them.

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "render/render.h"
#include "rig/rig_io.h"

namespace oris::media {

//! Renders `positions` (the rig's cut mesh) with the rig's regions; muscles as segments if asked.
render::Image render_face(render::Renderer& renderer,
                          const rig::RiggedFace& face,
                          const std::vector<glm::dvec3>& positions,
                          render::View view,
                          bool show_muscles);

//! Writes `text` (e.g. a viseme code or an emotion name) in the top-left corner of `image`, white
//! on a translucent dark plate, sized to the image.
void label_image(render::Image& image, const std::string& text);

//! Pastes images into a grid (all the same size), with a gap.
render::Image contact_sheet(const std::vector<render::Image>& images, int columns);

}  // namespace oris::media
