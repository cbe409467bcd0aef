// The lip model (20 landmarks, templated evaluation) against the rig's full-mesh path.

#include "fit/lip_model.h"

#include <gtest/gtest.h>

#include <random>

#include "fit_support.h"
#include "rig/measure.h"

namespace oris::fit {
namespace {

// Same arithmetic in another order, and libm sin/cos against the rig's Taylor series (1e-13
// relative over the jaw's range): far below any lip-dimension tolerance.
constexpr double kTwinTolMm = 1e-9;

class LipModelTest : public ::testing::TestWithParam<std::string> {};

TEST_P(LipModelTest, MatchesMeasureLipsOnThePosedMesh) {
    const auto& f = test::face(GetParam());
    const auto& m = test::model(GetParam());
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const auto c = test::random_speech(m, rng, trial % 2 == 0, 0.0, 1.0);
        const auto posed = f.deformer->pose(to_activations(c));
        const auto expected = rig::measure_lips(f.rig(), posed, f.mesh().positions);
        const auto got = lip_dimensions(m, c);
        for (int i = 0; i < kLipDimCount; ++i) {
            ASSERT_TRUE(got.mm[static_cast<std::size_t>(i)].has_value());
            ASSERT_NEAR(*got.mm[static_cast<std::size_t>(i)],
                        *expected.mm[static_cast<std::size_t>(i)],
                        kTwinTolMm)
                << kLipDimNames[static_cast<std::size_t>(i)] << " trial " << trial;
        }
        const auto pts = mouth_points(m, c);
        for (int k = 0; k < kMouthPointCount; ++k) {
            const auto v = static_cast<std::size_t>(f.rig().landmarks[lm68::kMouthFirst + k]);
            ASSERT_NEAR(glm::length(pts[static_cast<std::size_t>(k)] - posed[v]), 0.0, kTwinTolMm)
                << "point " << 48 + k;
        }
    }
}

TEST_P(LipModelTest, RestGivesTheNeutralDimensionsWithZeroRelativeOnes) {
    const auto& m = test::model(GetParam());
    const auto d = lip_dimensions(m, {});
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto dim = static_cast<LipDim>(i);
        EXPECT_EQ(*d[dim], *m.neutral[dim]);
        if (lip_dim_is_relative(dim)) {
            EXPECT_EQ(*d[dim], 0.0) << kLipDimNames[static_cast<std::size_t>(i)];
        }
    }
    EXPECT_GT(*d[LipDim::Width], 0.0);
    EXPECT_GT(m.face_scale_mm, 0.0);
}

TEST_P(LipModelTest, BoundsAreTheClampRanges) {
    const auto& f = test::face(GetParam());
    const auto& m = test::model(GetParam());
    for (int i = 0; i < kParamCount; ++i) {
        EXPECT_EQ(m.lower[static_cast<std::size_t>(i)], f.rig().clamp(i)[0]);
        EXPECT_EQ(m.upper[static_cast<std::size_t>(i)], f.rig().clamp(i)[1]);
    }
}

TEST_P(LipModelTest, FixedExpressionActuatorsAddTheirDisplacement) {
    const auto& f = test::face(GetParam());
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Activations full;
    for (int i = 0; i < kActuatorCount; ++i) full[i] = u(rng) * f.rig().clamp(i)[1];
    const auto m = with_fixed_actuators(test::model(GetParam()), *f.deformer, full);
    const auto expected = rig::measure_lips(f.rig(), f.deformer->pose(full), f.mesh().positions);
    const auto got = lip_dimensions(m, speech_params(full));
    for (int i = 0; i < kLipDimCount; ++i)
        EXPECT_NEAR(*got.mm[static_cast<std::size_t>(i)],
                    *expected.mm[static_cast<std::size_t>(i)],
                    kTwinTolMm)
            << kLipDimNames[static_cast<std::size_t>(i)];
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         LipModelTest,
                         ::testing::ValuesIn(oris::test::face_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::fit
