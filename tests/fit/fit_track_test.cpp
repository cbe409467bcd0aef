// Whole-track fitting: synthetic tracks from posed rig measurements on both faces.

#include "fit/fit_track.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fit_support.h"
#include "rig/track_io.h"
#include "rig/vocab/errors.h"
#include "synthetic_track.h"

namespace oris::fit {
namespace {

// Smoothness and the contour pull the fit slightly away from each frame's exact dimensions; the
// synthetic contractions move up to ~0.25 per frame, at the default weight 0.3 under 0.1 mm.
constexpr double kTrackDimTolMm = 0.1;
constexpr double kLipDimTolMm = 0.05;  // without smoothness: as a single-pose fit

class FitTrackTest : public ::testing::TestWithParam<std::string> {
protected:
    const LipModel& m() const { return test::model(GetParam()); }
};

TEST_P(FitTrackTest, FitsEveryValidFrameAndMarksInvalidOnes) {
    const auto s = test::synthetic_track(m(), 40, 1, 7);
    const auto fit = fit_track(m(), s.track, TrackFitOptions{});
    ASSERT_EQ(fit.frames.size(), s.track.frames.size());
    EXPECT_TRUE(fit.usable);
    int skipped = 0;
    for (std::size_t i = 0; i < fit.frames.size(); ++i) {
        const auto& f = fit.frames[i];
        EXPECT_EQ(f.index, s.track.frames[i].index);
        if (!s.track.frames[i].valid) {
            ++skipped;
            EXPECT_FALSE(f.fitted);
            EXPECT_NE(f.skipped.find("invalid"), std::string::npos) << f.skipped;
            for (double v : f.contractions.c) EXPECT_EQ(v, 0.0);
            continue;
        }
        ASSERT_TRUE(f.fitted) << "frame " << i << ": " << f.skipped;
        EXPECT_TRUE(f.used_contour);
        const auto got = lip_dimensions(m(), speech_params(f.contractions));
        const auto& want = s.track.frames[i].mm;
        for (int d = 0; d < kLipDimCount; ++d)
            ASSERT_NEAR(*got.mm[static_cast<std::size_t>(d)],
                        *want.mm[static_cast<std::size_t>(d)],
                        kTrackDimTolMm)
                << kLipDimNames[static_cast<std::size_t>(d)] << " frame " << i;
        for (int c = 0; c < kParamCount; ++c) {
            ASSERT_GE(f.contractions[c], m().lower[static_cast<std::size_t>(c)]);
            ASSERT_LE(f.contractions[c], m().upper[static_cast<std::size_t>(c)]);
        }
    }
    EXPECT_EQ(fit.skipped, skipped);
    EXPECT_EQ(fit.fitted + fit.skipped, static_cast<int>(fit.frames.size()));
    EXPECT_LE(fit.max_residual_mm, kTrackDimTolMm);
}

TEST_P(FitTrackTest, WithoutSmoothnessEachFrameIsAnExactFit) {
    const auto s = test::synthetic_track(m(), 15, 2);
    TrackFitOptions o;
    o.smoothness_weight = 0;
    o.use_contour = false;
    const auto fit = fit_track(m(), s.track, o);
    EXPECT_LE(fit.max_residual_mm, kLipDimTolMm);
}

TEST_P(FitTrackTest, SmoothnessReducesFrameToFrameJitterOnNoisyTargets) {
    auto s = test::synthetic_track(m(), 30, 3);
    std::mt19937 rng(4);
    std::normal_distribution<double> noise(0,
                                           0.004);  // normalised units (~0.4 mm on a 100 mm face)
    for (auto& f : s.track.frames)
        for (auto& v : f.normalised.mm)
            if (v) *v += noise(rng);
    auto jitter = [&](const TrackFit& fit) {
        double sum = 0;
        for (std::size_t i = 1; i < fit.frames.size(); ++i)
            for (int c = 0; c < kParamCount; ++c) {
                const double d2 = fit.frames[i].contractions[c] -
                                  2 * fit.frames[i - 1].contractions[c] +
                                  (i >= 2 ? fit.frames[i - 2].contractions[c]
                                          : fit.frames[i - 1].contractions[c]);
                sum += d2 * d2;
            }
        return sum;
    };
    TrackFitOptions rough;
    rough.smoothness_weight = 0;
    rough.use_contour = false;
    TrackFitOptions smooth = rough;
    smooth.smoothness_weight = 3;
    EXPECT_LT(jitter(fit_track(m(), s.track, smooth)), jitter(fit_track(m(), s.track, rough)));
}

TEST_P(FitTrackTest, BrokenFrameMeasurementsAreSkippedAndFlagged) {
    auto s = test::synthetic_track(m(), 10, 5);
    s.track.frames[4].normalised[LipDim::Width] = -2.0;  // width far below zero on this face
    s.track.frames[6].normalised = LipDimensions{};      // valid but nothing measured
    const auto fit = fit_track(m(), s.track, TrackFitOptions{});
    EXPECT_FALSE(fit.frames[4].fitted);
    EXPECT_NE(fit.frames[4].skipped.find("width"), std::string::npos) << fit.frames[4].skipped;
    EXPECT_FALSE(fit.frames[6].fitted);
    EXPECT_EQ(fit.skipped, 2);
    for (const auto& f : fit.frames)
        for (double v : f.contractions.c) EXPECT_TRUE(std::isfinite(v));
}

TEST(FitTrackErrors, TrackFromAnotherVideoSizeIsRejected) {
    const auto& m = test::model("mediapipe");
    auto s = test::synthetic_track(m, 5, 6);
    s.track.width = 160;  // the points were made for 640x480
    s.track.height = 120;
    try {
        fit_track(m, s.track, TrackFitOptions{});
        FAIL() << "accepted";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("160x120"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("frames[0].mouth_px"), std::string::npos) << e.what();
    }
    s.track.width = 0;
    EXPECT_THROW(fit_track(m, s.track, TrackFitOptions{}), InvalidInput);
    s.track.width = 640;
    s.track.height = 480;
    s.track.fps = 0;
    EXPECT_THROW(fit_track(m, s.track, TrackFitOptions{}), InvalidInput);
    s.track.fps = 25;
    TrackFitOptions o;
    o.smoothness_weight = -1;
    EXPECT_THROW(fit_track(m, s.track, o), InvalidInput);
}

TEST(FitTrack, MillimetreTargetsOnTheSameFaceAlsoRoundTrip) {
    const auto& m = test::model("makehuman");
    const auto s = test::synthetic_track(m, 12, 8);
    TrackFitOptions o;
    o.unit = TargetUnit::Millimetres;
    const auto fit = fit_track(m, s.track, o);
    EXPECT_EQ(fit.fitted, 12);
    EXPECT_LE(fit.max_residual_mm, kTrackDimTolMm);
}

// A real capture: the GRID clip swwp2s measured by oris capture (tests/data/fit/README.md).
TEST_P(FitTrackTest, RealGridTrackIsFittedWithoutNanAndReportsWhatIsOutOfReach) {
    const auto track = read_lip_track(oris::test::test_data() / "fit" / "grid_swwp2s_track.json");
    const auto fit = fit_track(m(), track, TrackFitOptions{});
    ASSERT_EQ(fit.frames.size(), track.frames.size());
    int valid = 0;
    for (const auto& f : track.frames) valid += f.valid ? 1 : 0;
    EXPECT_EQ(fit.fitted, valid);
    EXPECT_TRUE(fit.usable);
    for (const auto& f : fit.frames) {
        if (!f.fitted) continue;
        for (int c = 0; c < kParamCount; ++c) {
            ASSERT_TRUE(std::isfinite(f.contractions[c]));
            ASSERT_GE(f.contractions[c], m().lower[static_cast<std::size_t>(c)]);
            ASSERT_LE(f.contractions[c], m().upper[static_cast<std::size_t>(c)]);
        }
        // Every observed dimension is either within tolerance or listed, with its residual.
        for (int d = 0; d < kLipDimCount; ++d) {
            const auto& r = f.report.residual_mm.mm[static_cast<std::size_t>(d)];
            if (!r) continue;
            ASSERT_TRUE(std::isfinite(*r));
            const bool listed =
                std::any_of(f.report.out_of_reach.begin(),
                            f.report.out_of_reach.end(),
                            [&](const DimensionMiss& x) { return static_cast<int>(x.dim) == d; });
            EXPECT_EQ(listed, std::abs(*r) > TrackFitOptions{}.pose.reach_tolerance_mm)
                << "frame " << f.index;
        }
        // A frontal clip: protrusion was not observed and is left out, not guessed.
        EXPECT_FALSE(f.report.residual_mm[LipDim::Protrusion].has_value());
    }
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         FitTrackTest,
                         ::testing::ValuesIn(oris::test::face_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::fit
