// Lip dimensions on the bundled faces (docs/model.md 0.3).

#include <gtest/gtest.h>

#include "rig/measure.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

constexpr double kExactTol = 1e-12;

class MeasureTest : public ::testing::TestWithParam<std::string> {
protected:
    const test::Face& f() const { return test::face(GetParam()); }
};

TEST_P(MeasureTest, RestPoseHasZeroRelativeDimensionsAndNormalisedChanges) {
    const auto& rest = f().mesh().positions;
    const auto m = measure_lips_full(f().rig(), rest, rest);
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        ASSERT_TRUE(m.mm[d].has_value());
        if (lip_dim_is_relative(d)) { EXPECT_NEAR(*m.mm[d], 0.0, kExactTol) << kLipDimNames[static_cast<std::size_t>(i)]; }
        EXPECT_NEAR(*m.normalised[d], 0.0, kExactTol) << kLipDimNames[static_cast<std::size_t>(i)];
    }
    // Plausible adult mouth at rest.
    EXPECT_GT(*m.mm[LipDim::Width], 40.0);
    EXPECT_LT(*m.mm[LipDim::Width], 60.0);
    EXPECT_GT(*m.mm[LipDim::OuterHeight], 8.0);
    EXPECT_GE(*m.mm[LipDim::Openness], 0.0);
}

TEST_P(MeasureTest, DimensionsFollowTheirDefinitions) {
    const auto& r = f().rig();
    auto posed = f().mesh().positions;
    const auto& rest = f().mesh().positions;
    // Move the upper lip top up by 2 mm and forward by 1 mm, the right corner down by 3 mm.
    posed[static_cast<std::size_t>(r.landmarks[51])] += 2.0 * r.frame.y + 1.0 * r.frame.z;
    posed[static_cast<std::size_t>(r.landmarks[48])] -= 3.0 * r.frame.y;
    const auto d = measure_lips(r, posed, rest);
    EXPECT_NEAR(*d[LipDim::UpperRaise], 2.0, 1e-9);
    EXPECT_NEAR(*d[LipDim::ProtrusionUpper], 1.0, 1e-9);
    EXPECT_NEAR(*d[LipDim::Protrusion], 0.5, 1e-9);
    EXPECT_NEAR(*d[LipDim::CornerRaiseR], -3.0, 1e-9);
    EXPECT_NEAR(*d[LipDim::CornerRaiseL], 0.0, 1e-12);
    const auto d0 = measure_lips(r, rest, rest);
    EXPECT_NEAR(*d[LipDim::OuterHeight] - *d0[LipDim::OuterHeight], 2.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, MeasureTest, ::testing::ValuesIn(test::rig_face_names()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace oris::rig
