#pragma once
//! \file Lip dimensions (docs/model.md 0.3) from 68 image landmarks, in a head-fixed frame.
//!
//! The head frame of a video frame is built from points that do not move in speech: origin at
//! the mean of the eye corners 36, 39, 42, 45, x along the outer eye line (36 -> 45, i.e. toward
//! the subject's left), y up. Roll is removed by the rotation; yaw and pitch (from the head
//! pose) are undone by dividing the x and y components by cos(yaw) and cos(pitch); the result is
//! scaled to a reference face scale so a talker moving toward the camera keeps their size.

#include <array>

#include <glm/glm.hpp>

#include "rig/vocab/lip_dimensions.h"

namespace oris::capture {

using Points68 = std::array<glm::dvec2, 68>;

//! Largest head rotation undone by the foreshortening correction, radians (60 degrees): beyond,
//! 1 / cos grows too fast for the landmarks' accuracy.
inline constexpr double kMaxCorrectedAngleRad = 1.0471975511965976;

//! Outer-eye-corner distance |P36 - P45| in pixels, corrected for yaw.
double face_scale_px(const Points68& image_px, double yaw_rad);

//! The 68 points in the head frame (pixels at `reference_scale_px`, x toward the subject's left,
//! y up). `yaw_rad`, `pitch_rad`: the head's turn relative to a frontal view; clamped to
//! +-kMaxCorrectedAngleRad. \pre reference_scale_px > 0 and the eye corners are distinct.
Points68 to_head_frame(const Points68& image_px,
                       double yaw_rad,
                       double pitch_rad,
                       double reference_scale_px);

//! Width, openness and outer height (absolute), upper raise, lower drop and corner raises
//! (relative to `neutral`, both in the head frame), in the head frame's units. Protrusion is
//! left empty: a frontal view does not see it.
LipDimensions lip_dimensions(const Points68& head, const Points68& neutral);

}  // namespace oris::capture
