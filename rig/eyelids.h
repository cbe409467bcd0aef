#pragma once
//! \file Eyelids and cheeks of a rigged face, made from its eye landmarks 36-47 (docs/model.md
//! 6.7): per eye a blink channel that brings the upper lid down onto the lower lid (negative: the
//! upper lid raised, FACS AU 5) and a cheek raiser (AU 6, and the lower-lid tightening of AU 7)
//! that lifts the infraorbital cheek and the lower lid.
//!
//! Like the muscles (docs/model.md 5) each channel is a sparse displacement field at unit
//! contraction, computed once on the rest mesh and added linearly on top of the muscles' pose, so
//! zero contractions leave the face exactly as the muscles posed it.

#include <array>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "rig/deform.h"
#include "rig/mouth_parts.h"
#include "rig/rig.h"

namespace oris::rig {

inline constexpr int kEyeActuatorCount = 4;
//! Names as in curves files and the animator: subject's left / right like the muscles.
inline constexpr std::array<std::string_view, kEyeActuatorCount> kEyeActuatorNames = {
    "blink_l", "blink_r", "cheek_raise_l", "cheek_raise_r"};
enum EyeActuator { kBlinkL = 0, kBlinkR = 1, kCheekRaiseL = 2, kCheekRaiseR = 3 };
using EyeActivations = std::array<double, kEyeActuatorCount>;
//! Contraction ranges: blink [-0.3, 1] (1 closed, below 0 the lid raised by that fraction of the
//! rest eye opening), cheek raise [0, 1].
inline constexpr std::array<double, 2> kBlinkRange{-0.3, 1.0};
inline constexpr std::array<double, 2> kCheekRaiseRange{0.0, 1.0};

//! The upper lid moves from its margin (weight 1) up to this fraction of the face scale above it
//! (weight 0): the skin between the lid margin and the lid crease (~9 mm at s ~ 89 mm).
inline constexpr double kUpperLidHeightFraction = 0.1;
//! The cheek raiser: a bump of this radius (face scales) centred this far below the lower-lid
//! centre (and a little outward), peaking at kCheekRaiseFraction of the face scale at c = 1.
inline constexpr double kCheekRadiusFraction = 0.3;
inline constexpr double kCheekCentreBelowLidFraction = 0.2;
inline constexpr double kCheekRaiseFraction = 0.045;

struct Eyelids {
    std::array<SparseBasis, kEyeActuatorCount> basis;  //!< mm at c = 1
};

//! A closed lid keeps this far (face scales) in front of the eyeballs, when they are given.
inline constexpr double kLidEyeClearanceFraction = 0.006;

//! Builds the eyelid and cheek fields of `rig` on its rest (cut) mesh `rest`. With `parts`, the
//! closed lid is brought forward wherever it would lie behind the eyeballs' surface (sclera and
//! iris) plus kLidEyeClearanceFraction.
//! \throw oris::InvalidInput naming the landmark when an eye landmark 36-47 is absent.
Eyelids make_eyelids(const Rig& rig, const std::vector<glm::dvec3>& rest, const MouthParts* parts = nullptr);

//! Adds the channels' displacements (contractions clamped to their ranges) to `posed`.
//! \pre posed has the rig's (cut) vertex count.
void pose_eyelids(const Eyelids& lids, const EyeActivations& c, std::vector<glm::dvec3>& posed);

//! The contraction clamped to its channel's range.
double clamp_eye(int channel, double c);

}  // namespace oris::rig
