#pragma once
//! \file The rig restricted to its 20 mouth landmarks (iBUG 48-67), for fitting.
//!
//! The rig is linear in every actuator but the jaw (docs/model.md 5): a landmark on vertex v moves to
//! p0 + sum_i c_i B_i[v] + jaw(p0; c_jaw). LipModel keeps just B_i[v] for the twelve speech
//! functions (ids 0-11, docs/model.md 6.2) at the mouth landmarks, so evaluating the lip dimensions of
//! a pose touches 20 points, not the mesh. All lengths are millimetres in the rig frame.

#include <array>
#include <glm/glm.hpp>

#include "rig/deform.h"
#include "rig/vocab/lip_dimensions.h"
#include "rig/vocab/lip_track.h"
#include "rig/vocab/muscles.h"

namespace oris::fit {

inline constexpr int kParamCount = kSpeechActuatorCount;  //!< ids 0-11 (jaw first)

//! One mouth landmark: rest position, unit-contraction displacement of each linear speech
//! function (index 0, the jaw, unused) and its jaw weight.
struct LandmarkBasis {
    glm::dvec3 rest{0.0};    //!< rest position: the reference of the relative dimensions
    glm::dvec3 offset{0.0};  //!< fixed displacement of the non-speech actuators (with_fixed)
    std::array<glm::dvec3, kParamCount> basis{};  //!< mm at c = 1; [0]: the jaw's linear narrowing
    double jaw_weight = 0;
};

//! Plain data; build with make_lip_model. Copyable, independent of the Deformer afterwards.
struct LipModel {
    std::array<LandmarkBasis, kMouthPointCount> points{};  //!< iBUG 48..67 in order
    glm::dvec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};         //!< rig frame axes
    glm::dvec3 jaw_pivot{0.0};
    glm::dvec3 jaw_axis{1, 0, 0};             //!< unit
    double jaw_max_rad = 0;                   //!< rotation at c_jaw = 1 and weight 1
    std::array<double, kParamCount> lower{};  //!< clamp range per speech function
    std::array<double, kParamCount> upper{};
    double face_scale_mm = 0;  //!< s = |P36 - P45| at rest
    LipDimensions neutral;     //!< all ten dimensions at rest (relative ones are 0)
};

//! Restricts a deformer's bases to the mouth landmarks.
//! \throw oris::InvalidInput when a mouth landmark is missing or outside the mesh.
LipModel make_lip_model(const rig::Deformer& deformer);

//! The same model with the non-speech actuators (ids 12-25) of `a` held fixed: their (linear)
//! displacement of each landmark is added, so speech contractions are fitted on top of an
//! expression. Relative dimensions stay relative to the true rest. Ids 0-11 of `a` are ignored.
//! \pre `model` was made from `deformer`.
LipModel with_fixed_actuators(const LipModel& model,
                              const rig::Deformer& deformer,
                              const Activations& a);

//! Positions of the 20 mouth landmarks for speech contractions `c` (ids 0-11, not clamped), mm.
std::array<glm::dvec3, kMouthPointCount> mouth_points(const LipModel& model,
                                                      const std::array<double, kParamCount>& c);

//! All ten lip dimensions (docs/model.md 0.3) for speech contractions `c`, mm; equal to
//! rig::measure_lips on the posed mesh.
LipDimensions lip_dimensions(const LipModel& model, const std::array<double, kParamCount>& c);

//! Speech contractions (ids 0-11) of full activations, and back (other actuators zero).
std::array<double, kParamCount> speech_params(const Activations& a);
Activations to_activations(const std::array<double, kParamCount>& c);

}  // namespace oris::fit
