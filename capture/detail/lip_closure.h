#pragma once
//! \file Private: are the inner lips closed? dlib's inner-lip points do not meet on closed lips
//! (on GRID's bilabial closures they stay 1-3 mm apart), so a closure is read from the picture
//! between them: across the inner midline, closed lips show only lip (red, at most the shallow
//! dark-red line where they meet), open ones a dark mouth cavity or teeth (neither red). See
//! capture/README.md, "Lip closure".

#include <array>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace oris::capture::detail {

using ClosurePoints = std::array<glm::dvec2, 68>;  //!< image pixels, x right, y down

//! The inner lips are closed only when dlib's inner gap (the largest of |P61-P67|, |P62-P66|,
//! |P63-P65|, in the picture) is at most this many face scales (|P36-P45|): 0.08 = 7 mm at the
//! assumed 90 mm eye distance. dlib's gap on talker s1's closed lips is 0.045-0.075 (3-5 px of
//! 65); a wider one is an opening whatever the picture shows.
inline constexpr double kClosureMaxGap = 0.08;
//! Across the midline, from this many face scales above the upper inner point to as far below
//! the lower one (0.02 = 1.3 px on GRID), every sample must be lip: ...
inline constexpr double kClosureMargin = 0.02;
//! ... its R - G (redness) at least this share of the lips' own (the median R - G of the pixels
//! between the outer and inner contours): teeth (grey or yellowish) and the dark cavity have
//! little R - G, the lips' dark meeting line keeps most of theirs. On talker s1's 813 frames
//! closed lips read 0.7-1.0, frames with a dark slit or teeth showing 0.25-0.65 (by eye,
//! capture/README.md), so between 0.55 and 0.7 a frame is left as dlib has it ...
inline constexpr double kClosureMinRednessShare = 0.7;
//! ... and its luminance at least this share of the skin's around the mouth (the median outside
//! the outer contour): below it a pixel is the dark cavity. Lower than the identification
//! observer's cavity share (0.45, author/mouth_appearance.h) because the blurred meeting line of
//! closed lips reads 0.33-0.45 on s1; open mouths' cavities read below 0.3.
inline constexpr double kClosureMinLuminanceShare = 0.3;

//! What was measured on one frame.
struct ClosureEvidence {
    bool measured = false;    //!< false: no colour, or the mouth is outside the picture
    double gap = 0;           //!< dlib's largest inner gap, face scales
    double redness_share = 0; //!< least R - G across the midline / the lips' median
    double luminance_share = 0;  //!< least luminance across the midline / the skin's median
    bool closed = false;      //!< gap, redness and luminance all within their limits
};

//! Measures one BGR (8-bit, 3-channel) frame whose 68 landmarks are `points`; `face_scale_px`
//! = |P36-P45|. Samples bilinearly along the three inner pairs' segments (every 0.25 px),
//! widened by kClosureMargin at both ends.
ClosureEvidence lip_closure(const cv::Mat& bgr, const ClosurePoints& points, double face_scale_px);

//! Closes the inner lips in place: each pair 61-67, 62-66, 63-65 moved to its midpoint (the
//! corners 60, 64 stay), so openness is 0.
void close_inner_lips(ClosurePoints& points);

//! A closure needs this many closed frames in a clip before dlib's gap on them is taken as the
//! clip's closed-lip offset (closed_lip_offsets); with fewer, the closed frames are only closed.
inline constexpr int kClosureMinFramesForOffset = 3;

//! dlib's inner gap on closed lips, per pair (61-67, 62-66, 63-65), in face scales: the median
//! over `closed` frames of |upper - lower| / |P36-P45|. Empty (zeros) with fewer than
//! kClosureMinFramesForOffset frames.
std::array<double, 3> closed_lip_offsets(const std::vector<const ClosurePoints*>& closed);

//! Removes a closed-lip offset from one frame: each pair moved toward its midpoint by half its
//! offset (face scales, times this frame's |P36-P45|) each, meeting at the midpoint when its gap
//! is smaller. Openness of an open frame falls by the offset, that of a frame as nearly closed as
//! the closed ones goes to 0, so a closure next to an unmarked frame does not jump.
void remove_closed_lip_offset(ClosurePoints& points, const std::array<double, 3>& offsets);

}  // namespace oris::capture::detail
