#pragma once
//! \file Private: head pose from the 68 landmarks with solvePnP against a generic 3-D face.

#include <optional>

#include <opencv2/core.hpp>

#include "capture/lip_geometry.h"
#include "rig/vocab/lip_track.h"

namespace oris::capture::detail {

//! Estimates camera-from-head from the brow, nose and eye points (17..47, which do not move in
//! speech) against the generic face below. The camera is assumed pinhole with a focal length of
//! the image width (about 53 degrees across) and its centre at the image centre; translation is
//! in the generic face's millimetres under that assumption. `guess`: the previous frame's pose,
//! used as the start of the iterative solve. Yaw is positive when the subject turns to their
//! left, pitch positive when they look down, roll positive clockwise in the image.
std::optional<HeadPose> estimate_head_pose(const Points68& image_px,
                                           cv::Size image_size,
                                           const std::optional<HeadPose>& guess);

}  // namespace oris::capture::detail
