#pragma once
//! \file The face's channels that are not muscles, made from its landmarks (docs/model.md 6.7,
//! 6.8): eyelids and cheeks from the eye landmarks 36-47, per eye a blink channel that brings the
//! upper lid down onto the lower lid (negative: the upper lid raised, FACS AU 5) and a cheek raiser
//! (AU 6, and the lower-lid tightening of AU 7) that lifts the infraorbital cheek and the lower lid;
//! and the lower-lip tuck of /f v/ from the mouth landmarks, which draws the middle of the lower
//! lip back and up against the upper incisors. (The type and function names say "eye": the
//! eyelids came first.)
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

inline constexpr int kEyeActuatorCount = 5;
//! Names as in curves files and the animator: subject's left / right like the muscles.
inline constexpr std::array<std::string_view, kEyeActuatorCount> kEyeActuatorNames = {
    "blink_l", "blink_r", "cheek_raise_l", "cheek_raise_r", "lip_tuck"};
enum EyeActuator { kBlinkL = 0, kBlinkR = 1, kCheekRaiseL = 2, kCheekRaiseR = 3, kLipTuck = 4 };
using EyeActivations = std::array<double, kEyeActuatorCount>;
//! Contraction ranges: blink [-0.3, 1] (1 closed, below 0 the lid raised by that fraction of the
//! rest eye opening), cheek raise and lip tuck [0, 1].
inline constexpr std::array<double, 2> kBlinkRange{-0.3, 1.0};
inline constexpr std::array<double, 2> kCheekRaiseRange{0.0, 1.0};
inline constexpr std::array<double, 2> kLipTuckRange{0.0, 1.0};

//! The upper lid moves from its margin (weight 1) up to this fraction of the face scale above it
//! (weight 0): the skin between the lid margin and the lid crease (~9 mm at s ~ 89 mm).
inline constexpr double kUpperLidHeightFraction = 0.1;
//! The cheek raiser: a bump of this radius (face scales) centred this far below the lower-lid
//! centre (and a little outward), peaking at kCheekRaiseFraction of the face scale at c = 1.
inline constexpr double kCheekRadiusFraction = 0.3;
inline constexpr double kCheekCentreBelowLidFraction = 0.2;
inline constexpr double kCheekRaiseFraction = 0.045;

//! The lower-lip tuck (docs/model.md 6.8): at c = 1 a lower-lip vertex in front of the stop plane
//! moves back onto it (at most kLipTuckBackFraction of the face scale) and up by kLipTuckRise
//! times that, weighted by its lower-lip weight, full across the middle of the mouth (within
//! kLipTuckFullWidth of the half mouth width) and fading to 0 at the corners and from the outer
//! lower lip P57 down to kLipTuckDepthFraction below it. The stop plane is the front of the upper
//! incisors plus kLipTuckClearanceMm when the mouth parts are given, else an estimate from the
//! inner upper lip P62, kLipTuckBehindUpperLipFraction behind it (placement sets the teeth behind
//! the lips).
inline constexpr double kLipTuckBackFraction = 0.06;
inline constexpr double kLipTuckRise = 0.2;
inline constexpr double kLipTuckFullWidth = 0.3;
inline constexpr double kLipTuckDepthFraction = 0.1;
inline constexpr double kLipTuckClearanceMm = 0.5;
inline constexpr double kLipTuckBehindUpperLipFraction = 0.01;

struct Eyelids {
    std::array<SparseBasis, kEyeActuatorCount> basis;  //!< mm at c = 1
};

//! A closed lid keeps this far (face scales) in front of the eyeballs, when they are given.
inline constexpr double kLidEyeClearanceFraction = 0.006;

//! Builds the eyelid, cheek and lip-tuck fields of `rig` on its rest (cut) mesh `rest`. With
//! `parts`, the closed lid is brought forward wherever it would lie behind the eyeballs' surface
//! (sclera and iris) plus kLidEyeClearanceFraction, and the lip tuck stops at the upper incisors.
//! \throw oris::InvalidInput naming the landmark when an eye landmark 36-47 or a mouth landmark
//! 48, 54, 57, 62, 66 is absent.
Eyelids make_eyelids(const Rig& rig, const std::vector<glm::dvec3>& rest, const MouthParts* parts = nullptr);

//! The share of a linear muscle's displacement each rest vertex keeps (docs/model.md 6.7): 1
//! everywhere but on the upper lid, where it falls from 1 at the lid crease
//! (kUpperLidHeightFraction above the lid line) to 0 at the lid margin, less toward the eye
//! corners. The margin belongs to the lid's own channel (the blink channel raises and lowers it):
//! the brow muscles pull the skin above the crease and leave the margin where it is, so the margin
//! and the lid's inner rim, which no muscle moves, stay together. 0 on the margin wherever the eye
//! is open at least half its widest (the landmarks 37, 38, 43, 44), fading to 1 at the corners.
//! All 1 when a landmark 36-47 is absent.
std::vector<double> upper_lid_hold(const Rig& rig, const std::vector<glm::dvec3>& rest);

//! Adds the channels' displacements (contractions clamped to their ranges) to `posed`.
//! \pre posed has the rig's (cut) vertex count.
void pose_eyelids(const Eyelids& lids, const EyeActivations& c, std::vector<glm::dvec3>& posed);

//! The contraction clamped to its channel's range.
double clamp_eye(int channel, double c);

}  // namespace oris::rig
