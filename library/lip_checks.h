#pragma once
//! \file Checks that a viseme's lip dimensions move the way its phoneme needs (docs/model.md 8.3):
//! bilabials closed, /f v/ lower lip at the upper teeth line, rounded vowels narrow and
//! protruded, open vowels open. Pure functions on lip dimensions (mm), so they apply equally to
//! the starter library, a fitted library, and animated frames.

#include <string>
#include <vector>

#include "rig/vocab/lip_dimensions.h"

namespace oris::library {

//! Bilabial closure: inner-lip openness below this counts as closed (issue 4).
inline constexpr double kClosedOpennessMm = 1.0;
//! The rig has no teeth; the upper incisor edge is taken to sit this fraction of the face scale
//! (about 2 mm on an adult face, s ~ 90 mm) below the resting inner upper lip.
inline constexpr double kUpperTeethShowFraction = 0.025;
//! Rounded vowels: width at least this fraction of the face scale narrower than rest (~1.4 mm).
inline constexpr double kRoundedNarrowingFraction = 0.015;
//! Open vowels: openness at least this fraction of the face scale above rest (~9 mm).
inline constexpr double kOpenVowelFraction = 0.1;

//! What a phoneme needs of the lips.
enum class LipRequirement { None, Closed, TeethTuck, Rounded, RoundedProtruded, Open };

//! The requirement of a DECtalk code: Closed for p b m; TeethTuck for f v; RoundedProtruded for
//! w uw uh; Rounded for ow oy ao (the jaw takes the lower lip back, so only the upper lip is
//! required forward); Open for aa ah ae ay aw; None otherwise.
LipRequirement lip_requirement(int code);

//! Outcome of one check.
struct LipCheck {
    bool pass = false;
    std::string what;  //!< e.g. "openness 0.42 mm < 1 mm"
};

//! Checks `mm` (posed) against the requirement, relative to the rest dimensions `rest_mm` and the
//! face scale. Where the rest mouth is itself open beyond a threshold and the rig has no actuator
//! that closes it (jaw and muscles only open), "closed" means "no more open than at rest" and the
//! message says so. Dimensions missing from `mm` fail the check.
LipCheck check_lips(LipRequirement req,
                    const LipDimensions& mm,
                    const LipDimensions& rest_mm,
                    double face_scale_mm);

}  // namespace oris::library
