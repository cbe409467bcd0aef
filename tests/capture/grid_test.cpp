// The bundled GRID clips: validity, plausible mouth width, and speech landmarks in swwp2s.

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#include "capture/key_postures.h"
#include "speech/labels.h"
#include "clips.h"

namespace oris::capture {
namespace {

using namespace oris::speech;  // transcripts, labels, the dictionary

using test::data;

constexpr double kMinValidFraction = 0.98;  // the budget
// Plausible adult mouth width (cheilion to cheilion) while speaking: Farkas' adult ch-ch is
// about 50 mm (+-4); speech spreads and rounds it by up to ~25 %.
constexpr double kMinWidthMm = 35.0, kMaxWidthMm = 70.0;

const LipTrack& grid_track(const std::string& clip) {
    static std::map<std::string, LipTrack> cache;
    static std::unique_ptr<Capturer> capturer;
    if (!capturer) capturer = std::make_unique<Capturer>(CaptureOptions{});
    auto it = cache.find(clip);
    if (it == cache.end()) it = cache.emplace(clip, capturer->capture(data() / (clip + ".mpg"))).first;
    return it->second;
}

class GridClip : public ::testing::TestWithParam<std::string> {
protected:
    void SetUp() override {
        if (!test::have_model()) GTEST_SKIP() << "dlib model not installed (libdlib-data)";
    }
};

TEST_P(GridClip, MostFramesValidAndWidthPlausible) {
    const auto& t = grid_track(GetParam());
    ASSERT_EQ(t.frames.size(), 75u);
    const auto valid = std::count_if(t.frames.begin(), t.frames.end(), [](const LipFrame& f) { return f.valid; });
    EXPECT_GE(static_cast<double>(valid) / static_cast<double>(t.frames.size()), kMinValidFraction);
    double lo = 1e9, hi = -1e9;
    for (const auto& f : t.frames) {
        if (!f.valid) continue;
        ASSERT_TRUE(f.mm[LipDim::Width]);
        ASSERT_TRUE(std::isfinite(*f.mm[LipDim::Width]));
        EXPECT_FALSE(f.mm[LipDim::Protrusion]) << "frontal video: protrusion must be unobserved";
        ASSERT_TRUE(f.head_pose);
        lo = std::min(lo, *f.mm[LipDim::Width]);
        hi = std::max(hi, *f.mm[LipDim::Width]);
    }
    std::cout << "[ width    ] " << GetParam() << ": " << lo << " - " << hi << " mm, " << valid << "/75 valid, "
              << t.mm_per_px << " mm/px\n";
    RecordProperty("width_min_mm", std::to_string(lo));
    RecordProperty("width_max_mm", std::to_string(hi));
    EXPECT_GE(lo, kMinWidthMm);
    EXPECT_LE(hi, kMaxWidthMm);
    EXPECT_GT(hi - lo, 2.0) << "the mouth moves while speaking";
}

INSTANTIATE_TEST_SUITE_P(Bundled, GridClip, ::testing::ValuesIn(test::grid_clips()));

// Openness of swwp2s ("set white with p two soon") against its word timings.
class Swwp2s : public GridClip {};

double openness(const LipTrack& t, int i) { return *t.frames[static_cast<std::size_t>(i)].mm[LipDim::Openness]; }

bool local_minimum_inside(const LipTrack& t, double start_s, double end_s) {
    for (int i = 1; i + 1 < static_cast<int>(t.frames.size()); ++i) {
        const double ts = t.frames[static_cast<std::size_t>(i)].time_s;
        if (ts < start_s || ts >= end_s) continue;
        if (openness(t, i) <= openness(t, i - 1) && openness(t, i) <= openness(t, i + 1)) return true;
    }
    return false;
}

TEST_F(Swwp2s, OpennessMinimaInBilabialAndRounding) {
    const auto& t = grid_track("swwp2s");
    const auto phones = expand_to_phones(read_timed_labels(data() / "swwp2s.align"),
                                         PronouncingDictionary::read(kDefaultDictionaryPath));
    auto phone = [&](const std::string& label, int nth) {
        for (const auto& p : phones)
            if (p.label == label && nth-- == 0) return p;
        throw std::logic_error("no phone " + label);
    };
    // "p" is the word p = /p iy/: the closure is inside the word.
    EXPECT_TRUE(local_minimum_inside(t, 1.22, 1.44)) << "closure of the word 'p'";
    // The /w/ of "white" (the first w) and of "with" (the second).
    const auto w1 = phone("w", 0), w2 = phone("w", 1);
    EXPECT_TRUE(local_minimum_inside(t, w1.start_s, w1.end_s)) << "rounding of white's /w/";
    EXPECT_TRUE(local_minimum_inside(t, w2.start_s, w2.end_s)) << "rounding of with's /w/";
    // The deepest closure of the speech is the bilabial.
    int deepest = -1;
    for (int i = 0; i < 75; ++i) {
        const double ts = t.frames[static_cast<std::size_t>(i)].time_s;
        if (ts >= 0.49 && ts < 2.21 && (deepest < 0 || openness(t, i) < openness(t, deepest))) deepest = i;
    }
    const double td = t.frames[static_cast<std::size_t>(deepest)].time_s;
    EXPECT_TRUE(td >= 1.22 && td < 1.44) << "deepest closure at " << td << " s";
}

TEST_F(Swwp2s, OpennessLargestInOpenVowels) {
    const auto& t = grid_track("swwp2s");
    const auto phones = expand_to_phones(read_timed_labels(data() / "swwp2s.align"),
                                         PronouncingDictionary::read(kDefaultDictionaryPath));
    int widest = -1;
    for (int i = 0; i < 75; ++i) {
        const double ts = t.frames[static_cast<std::size_t>(i)].time_s;
        if (ts >= 0.49 && ts < 2.21 && (widest < 0 || openness(t, i) > openness(t, widest))) widest = i;
    }
    const double tw = t.frames[static_cast<std::size_t>(widest)].time_s;
    std::string at;
    for (const auto& p : phones)
        if (tw >= p.start_s && tw < p.end_s) at = p.label;
    EXPECT_EQ(key_rule(at), KeyRule::MaxOpenness) << "most open frame at " << tw << " s is in /" << at << "/";
    // Key postures: every open vowel is more open than every bilabial and /w/.
    const auto keys = key_postures(t, phones);
    double open_min = 1e9, closed_max = -1e9;
    for (const auto& k : keys) {
        ASSERT_TRUE(k.frame);
        const double o = openness(t, *k.frame);
        if (key_rule(k.segment.label) == KeyRule::MaxOpenness) open_min = std::min(open_min, o);
        if (k.segment.label == "p" || k.segment.label == "w") closed_max = std::max(closed_max, o);
    }
    EXPECT_GT(open_min, closed_max);
}

}  // namespace
}  // namespace oris::capture

namespace oris::capture {
namespace {

// swwp2s starts with the lips apart (a breath before "set") and ends closed. --neutral closed
// (the default) takes the least open run of frames as neutral, so relative dimensions are measured from a
// closed rest mouth: the neutral openness is the smallest of the clip's and the closing frames
// normalise to about zero.
TEST(NeutralClosed, TakesTheLeastOpenFramesAsNeutral) {
    if (!test::have_model()) GTEST_SKIP() << "dlib model not installed (libdlib-data)";
    CaptureOptions first, closed;
    first.neutral = NeutralChoice::FirstFrames;
    closed.neutral = NeutralChoice::Closed;
    const auto a = Capturer(first).capture(test::data() / "swwp2s.mpg");
    const auto b = Capturer(closed).capture(test::data() / "swwp2s.mpg");
    const double n_first = *a.neutral_mm[LipDim::Openness], n_closed = *b.neutral_mm[LipDim::Openness];
    EXPECT_LT(n_closed, n_first);
    double min_open = 1e9;
    for (const auto& f : b.frames)
        if (f.valid) min_open = std::min(min_open, *f.mm[LipDim::Openness]);
    // The neutral is an average of 5 frames, so it is near, not at, the clip's minimum.
    EXPECT_LT(n_closed, min_open + 1.0);
    // Absolute dimensions do not depend on the choice of neutral.
    ASSERT_EQ(a.frames.size(), b.frames.size());
    for (std::size_t i = 0; i < a.frames.size(); ++i)
        if (a.frames[i].valid && b.frames[i].valid) {
            ASSERT_NEAR(*a.frames[i].mm[LipDim::Width], *b.frames[i].mm[LipDim::Width], 0.5) << i;
        }
}

}  // namespace
}  // namespace oris::capture

namespace oris::capture {
namespace {

// Tracking instead of detecting (capture.h, kDefaultRedetectEvery): on each bundled GRID clip
// the default capture runs the face detector once and follows the face from the previous
// frame's landmarks; the reference runs the detector on every frame (near the face) and the
// landmark predictor on the detector's box. The tracked lips must stay within these distances of
// the detected ones (means over the clip's frames; the predictor's points move by about a pixel
// with the box it is given, so a detection every frame is itself that noisy):
constexpr double kTrackedVsDetectedMouthFs = 0.008;  // mean mouth-point distance, face scales (~0.7 mm)
constexpr double kTrackedVsDetectedDimMm = 1.0;      // mean |difference| of width and of openness
// ... and no farther from them than the former policy (a confirmation every 25 frames) was, by
// more than this share: the confirmations bought no accuracy.
constexpr double kTrackedVsConfirmedSlack = 0.25;

struct Agreement {
    double mouth_fs = 0, width_mm = 0, openness_mm = 0;
};

Agreement agreement(const LipTrack& a, const LipTrack& b) {
    Agreement g;
    int n = 0;
    for (std::size_t i = 0; i < a.frames.size() && i < b.frames.size(); ++i) {
        const auto &fa = a.frames[i], &fb = b.frames[i];
        if (!fa.valid || !fb.valid) continue;
        double d = 0;
        for (std::size_t k = 0; k < fa.mouth_px.size(); ++k) d += glm::length(fa.mouth_px[k] - fb.mouth_px[k]);
        g.mouth_fs += d / static_cast<double>(fa.mouth_px.size()) / b.face_scale_px;
        g.width_mm += std::abs(*fa.mm[LipDim::Width] - *fb.mm[LipDim::Width]);
        g.openness_mm += std::abs(*fa.mm[LipDim::Openness] - *fb.mm[LipDim::Openness]);
        ++n;
    }
    if (n > 0) {
        g.mouth_fs /= n;
        g.width_mm /= n;
        g.openness_mm /= n;
    }
    return g;
}

TEST(TrackedLips, MatchDetectionOnEveryFrame) {
    if (!test::have_model()) GTEST_SKIP() << "dlib model not installed (libdlib-data)";
    CaptureOptions every, confirmed;
    every.redetect_every = 1;
    confirmed.redetect_every = 25;
    Capturer tracked_c(CaptureOptions{}), every_c(every), confirmed_c(confirmed);
    for (const auto& clip : test::grid_clips()) {
        CaptureStats st, se;
        const auto path = test::data() / (clip + ".mpg");
        const auto tracked = tracked_c.capture(path, &st);
        const auto detected = every_c.capture(path, &se);
        const auto old = confirmed_c.capture(path);
        EXPECT_EQ(st.detector_runs, 1) << clip << ": a 3-s clip tracked from one detection";
        EXPECT_EQ(se.detector_runs, st.frames) << clip;
        EXPECT_EQ(st.valid, se.valid) << clip;
        const auto g = agreement(tracked, detected), o = agreement(old, detected);
        std::cout << "[ tracked  ] " << clip << ": against a detection every frame, mouth points "
                  << g.mouth_fs << " face scales (every 25 frames: " << o.mouth_fs << "), width " << g.width_mm
                  << " mm (" << o.width_mm << "), openness " << g.openness_mm << " mm (" << o.openness_mm << ")\n";
        EXPECT_LE(g.mouth_fs, kTrackedVsDetectedMouthFs) << clip;
        EXPECT_LE(g.width_mm, kTrackedVsDetectedDimMm) << clip;
        EXPECT_LE(g.openness_mm, kTrackedVsDetectedDimMm) << clip;
        EXPECT_LE(g.mouth_fs, o.mouth_fs * (1 + kTrackedVsConfirmedSlack)) << clip;
    }
}

}  // namespace
}  // namespace oris::capture
