#pragma once
//! \file Lip dimensions of a posed mesh (docs/model.md 0.3), in millimetres and normalised.

#include <vector>

#include <glm/glm.hpp>

#include "rig/rig.h"
#include "rig/vocab/lip_dimensions.h"

namespace oris::rig {

//! Lip dimensions of `posed` in the rig frame, relative to `rest` for the dimensions defined as
//! a change from neutral. All ten dimensions are filled.
//! \pre posed and rest have the rig's (cut) vertex count.
//! \throw oris::InvalidInput when a landmark index is outside the mesh.
LipDimensions measure_lips(const Rig& rig,
                           const std::vector<glm::dvec3>& posed,
                           const std::vector<glm::dvec3>& rest);

//! Both forms: mm, and normalised (X - X0) / s with s the rig's face scale.
struct LipMeasurement {
    LipDimensions mm;
    LipDimensions normalised;
};
LipMeasurement measure_lips_full(const Rig& rig,
                                 const std::vector<glm::dvec3>& posed,
                                 const std::vector<glm::dvec3>& rest);

}  // namespace oris::rig
