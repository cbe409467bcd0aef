#pragma once
//! \file Lip, brow and nose dimensions of a posed mesh (docs/model.md 0.3), in millimetres (lips
//! also normalised).

#include <vector>

#include <glm/glm.hpp>

#include "rig/rig.h"
#include "rig/vocab/brow_dimensions.h"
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

//! Brow and nose dimensions of `posed` relative to `rest` in the rig frame; a dimension whose
//! landmarks the rig lacks (brows 17, 21, 22, 26, nose wings 31, 35) is empty.
//! \pre posed and rest have the rig's (cut) vertex count.
//! \throw oris::InvalidInput when a landmark index is outside the mesh.
BrowDimensions measure_brows(const Rig& rig,
                             const std::vector<glm::dvec3>& posed,
                             const std::vector<glm::dvec3>& rest);

}  // namespace oris::rig
