#pragma once
//! \file The eyes of an expression and over time: the eyelid and cheek channels of
//! rig/eyelids.h set per emotion (FACS AU 5, 6, 7 of the prototypes, docs/model.md 7.3) and a
//! blink track with natural timing (docs/model.md 11.4), deterministic by seed.

#include <array>
#include <cstdint>
#include <vector>

#include "library/viseme_library.h"
#include "rig/eyelids.h"

namespace oris::library {

//! The eye channels of emotion `emotion` (kEmotionNames index) at full weight: happiness raises
//! the cheeks (AU 6), surprise and fear raise the upper lids (AU 5), anger tightens the lower lids
//! (AU 7) over raised upper lids (AU 5), sadness lowers the upper lids a little; contempt none.
//! \pre 0 <= emotion < kEmotionCount
rig::EyeActivations emotion_eyes(int emotion);

//! The eye channels of a mix of emotions: sum of weight * emotion_eyes, clamped per channel.
rig::EyeActivations mixed_eyes(const std::array<double, kEmotionCount>& weights);

//! Spontaneous blinks (docs/model.md 11.4): intervals from a gamma distribution of shape
//! `interval_shape` and mean `mean_interval_s` (adults at rest or talking blink every 2-6 s; the
//! intervals are right-skewed), never shorter than `min_interval_s`; each blink closes in
//! `closing_s`, stays shut `closed_s` and opens in `opening_s` (opening is the slower phase).
struct BlinkOptions {
    double mean_interval_s = 3.5;
    double interval_shape = 3.0;
    double min_interval_s = 0.8;
    double closing_s = 0.07;
    double closed_s = 0.03;
    double opening_s = 0.13;
    double first_after_s = 0.6;  //!< the first blink comes no sooner than this
    std::uint64_t seed = 1;
    //! \throw oris::InvalidInput naming the field when a time is not positive or the shape < 1.
    void validate() const;
};

//! Start times of the blinks of a `duration_s` clip (each closes at its start).
std::vector<double> blink_starts(double duration_s, const BlinkOptions& options);

//! Lid closure 0..1 at time t for blinks starting at `starts` (smoothstep close, hold, open).
double blink_closure(const std::vector<double>& starts, double t, const BlinkOptions& options);

}  // namespace oris::library
