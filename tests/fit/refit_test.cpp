// Refitting between the two bundled faces: poses made from seeded random speech contractions on
// one face (an in-process library), their normalised dimensions transferred to the other.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "fit/fit_pose.h"
#include "fit_support.h"

namespace oris::fit {
namespace {

constexpr int kEntries = 56;  // one per viseme
// The refit budget: 1 mm, or 5 % of the mouth width when that is larger.
double refit_tol_mm(const LipModel& to) { return std::max(1.0, 0.05 * *to.neutral[LipDim::Width]); }
// At least this share of random speech poses must transfer within budget (the rest must be
// listed out of reach): the faces differ in proportions, so a few extremes may not transfer.
constexpr double kMinReachedShare = 0.8;

struct Pair {
    std::string from, to;
};

class RefitTest : public ::testing::TestWithParam<Pair> {};

TEST_P(RefitTest, EveryVisemeWithinBudgetOrListedOutOfReach) {
    const auto& from = test::model(GetParam().from);
    const auto& to = test::model(GetParam().to);
    FitOptions o;
    o.reach_tolerance_mm = refit_tol_mm(to);
    std::mt19937 rng(1234);
    int reached = 0;
    for (int e = 0; e < kEntries; ++e) {
        auto c = test::random_speech(from, rng, e % 4 != 0, 0.0, 0.6);
        const auto mm = lip_dimensions(from, c);
        if (*mm[LipDim::Openness] < 0) c[kJawId] = std::min(from.upper[kJawId], c[kJawId] + 0.3);
        const auto normalised = normalise(lip_dimensions(from, c), from);
        Activations a;
        const auto report = transfer_pose(to, normalised, o, a);
        ASSERT_TRUE(report.usable) << "entry " << e << ": " << report.message;
        const auto target = denormalise(normalised, to);
        bool within = true;
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto d = static_cast<LipDim>(i);
            const double r = *report.achieved_mm[d] - *target[d];
            ASSERT_NEAR(r, *report.residual_mm[d], 1e-9);
            if (std::abs(r) <= o.reach_tolerance_mm) continue;
            within = false;
            const auto listed = std::find_if(report.out_of_reach.begin(),
                                             report.out_of_reach.end(),
                                             [&](const DimensionMiss& m) { return m.dim == d; });
            ASSERT_NE(listed, report.out_of_reach.end())
                << "entry " << e << ": " << kLipDimNames[static_cast<std::size_t>(i)] << " off by "
                << r << " mm, not listed";
            EXPECT_DOUBLE_EQ(listed->residual_mm, r);
        }
        EXPECT_EQ(within, report.reached);
        if (within) ++reached;
    }
    EXPECT_GE(reached, kMinReachedShare * kEntries)
        << reached << " of " << kEntries << " within budget";
}

TEST_P(RefitTest, RefittingOntoTheSameFaceIsANoOp) {
    const auto& m = test::model(GetParam().from);
    std::mt19937 rng(99);
    constexpr double kNoOpTolMm = 0.05;
    for (int e = 0; e < 10; ++e) {
        auto c = test::random_speech(m, rng, true);
        if (*lip_dimensions(m, c)[LipDim::Openness] < 0) continue;
        Activations a = to_activations(c);  // warm start at the entry's own contractions
        const auto report = transfer_pose(m, normalise(lip_dimensions(m, c), m), FitOptions{}, a);
        ASSERT_TRUE(report.usable);
        EXPECT_LE(report.max_residual_mm(), kNoOpTolMm);
    }
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         RefitTest,
                         ::testing::Values(Pair{"mediapipe", "makehuman"},
                                           Pair{"makehuman", "mediapipe"}),
                         [](const auto& p) { return p.param.from + "_to_" + p.param.to; });

}  // namespace
}  // namespace oris::fit
