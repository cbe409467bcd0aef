#pragma once
//! \file The 68-point iBUG-300W / Multi-PIE landmark scheme (dlib's shape_predictor_68 order).
//! Indices are 0-based; sides are as seen in a frontal image, so 36 and 48 are on the subject's
//! right (x < 0 in the rig frame, where +x points to the subject's left).

#include <array>

namespace oris::lm68 {

inline constexpr int kCount = 68;

inline constexpr int kChin = 8;
inline constexpr int kNoseTop = 27, kNoseTip = 30, kSubnasale = 33;
inline constexpr int kEyeOuterR = 36, kEyeInnerR = 39, kEyeInnerL = 42, kEyeOuterL = 45;
inline constexpr int kMouthFirst = 48, kMouthLast = 67;
inline constexpr int kOuterCornerR = 48, kOuterTop = 51, kOuterCornerL = 54, kOuterBottom = 57;
inline constexpr int kInnerCornerR = 60, kInnerTop = 62, kInnerCornerL = 64, kInnerBottom = 66;
inline constexpr int kJawR = 3, kJawL = 13;  // jaw line at about mouth height
inline constexpr int kBrowOuterR = 17, kBrowInnerR = 21, kBrowInnerL = 22, kBrowOuterL = 26;
inline constexpr int kNoseWingR = 31, kNoseWingL = 35;  // the nostril wings' outer points

//! Points every rig needs: mouth 48-67, eye corners, nose 27-35 and chin 8.
inline constexpr std::array<int, 34> kRequired = {
    8,  27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 39, 42, 45, 48, 49, 50,
    51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67};

//! Inner-lip contour in order 60..67 (upper arc 60-64, lower arc 64-67-60).
inline constexpr std::array<int, 8> kInnerLoop = {60, 61, 62, 63, 64, 65, 66, 67};

//! The mirror partner of each point (left <-> right as seen in the image).
inline constexpr std::array<int, kCount> kMirror = {
    16, 15, 14, 13, 12, 11, 10, 9,  8,  7,  6,  5,  4,  3,  2,  1,  0,  26, 25, 24, 23, 22, 21,
    20, 19, 18, 17, 27, 28, 29, 30, 35, 34, 33, 32, 31, 45, 44, 43, 42, 47, 46, 39, 38, 37, 36,
    41, 40, 54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55, 64, 63, 62, 61, 60, 67, 66, 65};

}  // namespace oris::lm68
