#pragma once
//! \file A mouth's appearance in a picture, for the identification observer (author/eval_corpus.h):
//! what a lip tracker's dimensions miss on real video (dlib's inner-lip points stay 3-6 mm apart
//! on GRID's closed lips): how much dark mouth cavity and how much teeth show inside the outer lip
//! contour. Measured the same way on a video mouth crop (capture/mouth_crops.h) and on a render
//! of the rig (media::render_mouth), and normalised the same way (areas in face scales squared),
//! so the two can be compared.

#include <array>
#include <cstdint>
#include <vector>

#include "rig/vocab/lip_track.h"

namespace oris::author {

//! A pixel is cavity when its luminance is below this share of the skin around the mouth (the
//! median luminance of the picture's pixels outside the outer lip contour) ...
inline constexpr double kCavityLuminanceShare = 0.45;
//! ... and teeth when it is at least this bright relative to that skin and nearly grey (chroma,
//! (max - min) / max of its RGB, below kTeethChroma): lips and skin are strongly red.
inline constexpr double kTeethLuminanceShare = 0.8;
inline constexpr double kTeethChroma = 0.2;

struct MouthAppearance {
    double cavity = 0;  //!< dark area inside the outer lip contour / s^2
    double teeth = 0;   //!< teeth area inside the outer lip contour / s^2
};

//! The appearance of an RGB picture (rows top to bottom) whose 20 mouth points (iBUG 48-67) and
//! face scale s are given in its pixels. \throw oris::InvalidInput when the sizes disagree or
//! s <= 0.
MouthAppearance mouth_appearance(int width,
                                 int height,
                                 const std::vector<std::uint8_t>& rgb,
                                 const std::array<glm::dvec2, kMouthPointCount>& mouth_px,
                                 double face_scale_px);

}  // namespace oris::author
