#pragma once
// A synthetic capture track made from posed rig measurements: smooth seeded speech-like
// contractions, measured on the lip model, mouth points "filmed" by an orthographic frontal
// camera. Used by the track tests and the track benchmark (no capture track exists yet).

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fit/lip_model.h"
#include "rig/vocab/lip_track.h"

namespace oris::fit::test {

struct SyntheticTrack {
    LipTrack track;
    std::vector<std::array<double, kParamCount>> truth;  //!< per frame
};

inline constexpr int kRestFrames = 3;

//! `frames` frames at 25 fps, the first kRestFrames at rest; every `invalid_every`-th frame (if >
//! 0) is marked invalid.
inline SyntheticTrack synthetic_track(const LipModel& m,
                                      int frames,
                                      unsigned seed,
                                      int invalid_every = 0) {
    SyntheticTrack s;
    LipTrack& t = s.track;
    t.source = "synthetic.mp4";
    t.fps = 25;
    t.width = 640;
    t.height = 480;
    t.mm_per_px = 0.25;
    t.scale_source = "synthetic";
    t.face_scale_px = m.face_scale_mm / t.mm_per_px;
    t.neutral_mm = m.neutral;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> amp(0.1, 0.35), phase(0, 2 * std::numbers::pi),
        freq(0.5, 3.0);
    std::array<double, kParamCount> a{}, p{}, f{};
    for (int i = 0; i < kParamCount; ++i) {
        a[static_cast<std::size_t>(i)] = amp(rng);
        p[static_cast<std::size_t>(i)] = phase(rng);
        f[static_cast<std::size_t>(i)] = freq(rng);
    }
    glm::dvec3 centre(0.0);  // the rest mouth goes to pixel (320, 300)
    for (const auto& pt : m.points) centre += pt.rest / double(kMouthPointCount);
    for (int n = 0; n < frames; ++n) {
        const double time = n / t.fps;
        std::array<double, kParamCount> c{};
        for (int i = 0; i < kParamCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            // Pairs move together (speech is near-symmetric); each in [0, 2 * amp].
            const auto src =
                static_cast<std::size_t>(i >= kFirstLinearId ? i - (i - kFirstLinearId) % 2 : i);
            c[k] = a[src] * (1 + std::sin(2 * std::numbers::pi * f[src] * time + p[src]));
            c[k] = std::clamp(c[k], m.lower[k], m.upper[k]);
            if (n < kRestFrames) c[k] = 0;  // the clip starts at rest, as captures do
        }
        s.truth.push_back(c);
        LipFrame fr;
        fr.index = n;
        fr.time_s = time;
        fr.valid = !(invalid_every > 0 && n % invalid_every == invalid_every - 1);
        fr.confidence = fr.valid ? 0.9 : 0.0;
        fr.mm = lip_dimensions(m, c);
        fr.normalised = normalise(fr.mm, m.neutral, m.face_scale_mm);
        for (int i = 0; i < kLipDimCount; ++i)
            if (fr.mm.mm[static_cast<std::size_t>(i)])
                fr.px.mm[static_cast<std::size_t>(i)] =
                    *fr.mm.mm[static_cast<std::size_t>(i)] / t.mm_per_px;
        const auto pts = mouth_points(m, c);
        for (int k = 0; k < kMouthPointCount; ++k) {
            const glm::dvec3 q = pts[static_cast<std::size_t>(k)] - centre;
            // Image x to the subject's right, y down; face centred in the frame.
            fr.mouth_px[static_cast<std::size_t>(k)] = {320 - glm::dot(q, m.x) / t.mm_per_px,
                                                        300 - glm::dot(q, m.y) / t.mm_per_px};
        }
        if (!fr.valid) {
            fr.mm = fr.normalised = fr.px = LipDimensions{};
            fr.mouth_px = {};
        }
        t.frames.push_back(fr);
    }
    return s;
}

}  // namespace oris::fit::test
