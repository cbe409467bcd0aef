// Single-pose fits on both bundled faces: synthetic round trips, identifiability, unobserved and
// unreachable dimensions, broken targets.

#include "fit/fit_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "fit_support.h"
#include "rig/vocab/errors.h"

namespace oris::fit {
namespace {

constexpr double kLipDimTolMm = 0.05;     // the round-trip budget per dimension
constexpr double kContractionTol = 0.01;  // identifiable contractions: exact data, tiny regulariser
constexpr double kIdentifiableRel = 0.05;  // a column with < 5 % of its norm outside the others'
                                           // span is treated as not identifiable
constexpr double kPenetrationTolMm = 0.1;  // weight 10 vs 1: equilibrium ~ -target/101

class FitPoseTest : public ::testing::TestWithParam<std::string> {
protected:
    const LipModel& m() const { return test::model(GetParam()); }
    //! Seeded speech pose whose lips do not interpenetrate (openness >= 0).
    std::array<double, kParamCount> valid_pose(std::mt19937& rng, bool symmetric) const {
        for (;;) {
            const auto c = test::random_speech(m(), rng, symmetric);
            if (*lip_dimensions(m(), c)[LipDim::Openness] >= 0) return c;
        }
    }
    FitTarget target_of(const std::array<double, kParamCount>& c) const {
        FitTarget t;
        t.mm = lip_dimensions(m(), c);
        return t;
    }
};

void expect_within_bounds(const LipModel& m, const Activations& a) {
    for (int i = 0; i < kParamCount; ++i) {
        ASSERT_TRUE(std::isfinite(a[i]));
        ASSERT_GE(a[i], m.lower[static_cast<std::size_t>(i)])
            << kActuatorNames[static_cast<std::size_t>(i)];
        ASSERT_LE(a[i], m.upper[static_cast<std::size_t>(i)])
            << kActuatorNames[static_cast<std::size_t>(i)];
    }
}

TEST_P(FitPoseTest, RoundTripReproducesEveryDimension) {
    std::mt19937 rng(42);
    for (int trial = 0; trial < 30; ++trial) {
        const bool symmetric = trial % 3 != 0;
        const auto truth = valid_pose(rng, symmetric);
        const auto target = target_of(truth);
        Activations a;
        const auto report = fit_pose(m(), target, FitOptions{}, a);
        ASSERT_TRUE(report.usable) << report.message;
        expect_within_bounds(m(), a);
        const auto got = lip_dimensions(m(), speech_params(a));
        for (int i = 0; i < kLipDimCount; ++i)
            ASSERT_NEAR(*got.mm[static_cast<std::size_t>(i)],
                        *target.mm.mm[static_cast<std::size_t>(i)],
                        kLipDimTolMm)
                << kLipDimNames[static_cast<std::size_t>(i)] << " trial " << trial
                << (symmetric ? " symmetric" : " asymmetric");
        EXPECT_LE(report.max_residual_mm(), kLipDimTolMm);
        EXPECT_GE(report.iterations, 0);
        EXPECT_GE(report.time_ms, 0.0);
    }
}

// Symmetric poses: the reduced parameters are jaw, orbicularis and the five pairs. A parameter
// whose Jacobian column is (numerically) outside the span of the others is identifiable from the
// ten dimensions, and must be recovered.
TEST_P(FitPoseTest, RecoversContractionsWhereIdentifiable) {
    constexpr int kReduced = 2 + 5;
    auto expand = [](const Eigen::Matrix<double, kReduced, 1>& r) {
        std::array<double, kParamCount> c{};
        c[0] = r[0];
        c[1] = r[1];
        for (int k = 0; k < 5; ++k)
            c[static_cast<std::size_t>(2 + 2 * k)] = c[static_cast<std::size_t>(3 + 2 * k)] =
                r[2 + k];
        return c;
    };
    std::mt19937 rng(5);
    int identifiable_total = 0;
    for (int trial = 0; trial < 10; ++trial) {
        const auto truth = valid_pose(rng, true);
        Eigen::Matrix<double, kReduced, 1> r0;
        r0[0] = truth[0];
        r0[1] = truth[1];
        for (int k = 0; k < 5; ++k) r0[2 + k] = truth[static_cast<std::size_t>(2 + 2 * k)];
        // Central-difference Jacobian of the 20-point model (cheap; not used by the fit itself).
        Eigen::Matrix<double, kLipDimCount, kReduced> J;
        for (int j = 0; j < kReduced; ++j) {
            auto rp = r0, rm = r0;
            rp[j] += 1e-5;
            rm[j] -= 1e-5;
            const auto dp = lip_dimensions(m(), expand(rp)), dm = lip_dimensions(m(), expand(rm));
            for (int i = 0; i < kLipDimCount; ++i)
                J(i, j) =
                    (*dp.mm[static_cast<std::size_t>(i)] - *dm.mm[static_cast<std::size_t>(i)]) /
                    2e-5;
        }
        Activations a;
        const auto report = fit_pose(m(), target_of(truth), FitOptions{}, a);
        ASSERT_TRUE(report.usable);
        for (int j = 0; j < kReduced; ++j) {
            Eigen::Matrix<double, kLipDimCount, kReduced - 1> others;
            for (int k = 0, col = 0; k < kReduced; ++k)
                if (k != j) others.col(col++) = J.col(k);
            const Eigen::VectorXd proj = others * others.colPivHouseholderQr().solve(J.col(j));
            const double outside = (J.col(j) - proj).norm() / J.col(j).norm();
            if (!(outside > kIdentifiableRel)) continue;
            ++identifiable_total;
            const int id = j < 2 ? j : 2 + 2 * (j - 2);
            EXPECT_NEAR(a[id], truth[static_cast<std::size_t>(id)], kContractionTol)
                << kActuatorNames[static_cast<std::size_t>(id)] << " trial " << trial
                << " (outside span " << outside << ")";
        }
    }
    EXPECT_GT(identifiable_total, 0) << "no contraction identifiable on this face";
}

TEST_P(FitPoseTest, UnobservedDimensionsAreLeftOutNotGuessed) {
    std::mt19937 rng(9);
    const auto truth = valid_pose(rng, true);
    auto target = target_of(truth);
    target.mm[LipDim::Protrusion].reset();  // a frontal video: no protrusion
    target.mm[LipDim::ProtrusionUpper].reset();
    target.mm[LipDim::ProtrusionLower].reset();
    Activations a;
    const auto report = fit_pose(m(), target, FitOptions{}, a);
    ASSERT_TRUE(report.usable);
    EXPECT_FALSE(report.residual_mm[LipDim::Protrusion].has_value());
    EXPECT_FALSE(report.target_mm[LipDim::Protrusion].has_value());
    EXPECT_TRUE(report.achieved_mm[LipDim::Protrusion].has_value());
    for (int i = 0; i < kLipDimCount; ++i)
        if (target.mm.mm[static_cast<std::size_t>(i)]) {
            EXPECT_NEAR(*report.residual_mm.mm[static_cast<std::size_t>(i)], 0.0, kLipDimTolMm)
                << kLipDimNames[static_cast<std::size_t>(i)];
        }
}

TEST_P(FitPoseTest, UnreachableTargetIsReportedNotThrown) {
    FitTarget t;
    t.mm[LipDim::Width] =
        *m().neutral[LipDim::Width] + 0.5 * m().face_scale_mm;  // half a face wider
    t.mm[LipDim::Openness] = *m().neutral[LipDim::Openness];
    Activations a;
    const auto report = fit_pose(m(), t, FitOptions{}, a);
    EXPECT_TRUE(report.usable);
    EXPECT_FALSE(report.reached);
    ASSERT_FALSE(report.out_of_reach.empty());
    EXPECT_EQ(report.out_of_reach.front().dim, LipDim::Width);
    EXPECT_LT(report.out_of_reach.front().residual_mm, -1.0) << "fell short by more than 1 mm";
    EXPECT_NEAR(report.out_of_reach.front().residual_mm,
                *report.achieved_mm[LipDim::Width] - *t.mm[LipDim::Width],
                1e-9);
    expect_within_bounds(m(), a);
}

TEST_P(FitPoseTest, InterpenetrationIsPenalised) {
    FitTarget t;
    t.mm[LipDim::Openness] = -5.0;  // lips 5 mm through each other
    Activations a;
    const auto report = fit_pose(m(), t, FitOptions{}, a);
    ASSERT_TRUE(report.usable);
    EXPECT_GE(*report.achieved_mm[LipDim::Openness], -kPenetrationTolMm);
    EXPECT_FALSE(report.reached);
}

TEST_P(FitPoseTest, AsymmetricCornersDropTheSymmetryPrior) {
    auto c = std::array<double, kParamCount>{};
    c[8] = 0.8;  // zygomatic major L only
    const auto target = target_of(c);
    ASSERT_GT(std::abs(*target.mm[LipDim::CornerRaiseL] - *target.mm[LipDim::CornerRaiseR]), 0.5);
    Activations a;
    const auto report = fit_pose(m(), target, FitOptions{}, a);
    EXPECT_FALSE(report.symmetric);
    EXPECT_LE(report.max_residual_mm(), kLipDimTolMm);
    // A symmetric target keeps each pair alike.
    c[9] = 0.8;
    Activations b;
    const auto sym = fit_pose(m(), target_of(c), FitOptions{}, b);
    EXPECT_TRUE(sym.symmetric);
    for (int i = kFirstLinearId; i < kParamCount; i += 2)
        EXPECT_NEAR(b[i], b[i + 1], kContractionTol);
}

TEST_P(FitPoseTest, TransferOfItsOwnNormalisedTargetsIsTheSamePose) {
    std::mt19937 rng(21);
    const auto truth = valid_pose(rng, true);
    const auto mm = lip_dimensions(m(), truth);
    Activations a;
    const auto report = transfer_pose(m(), normalise(mm, m()), FitOptions{}, a);
    ASSERT_TRUE(report.usable);
    EXPECT_LE(report.max_residual_mm(), kLipDimTolMm);
}

TEST(FitPoseErrors, BrokenTargetsThrowNamingTheDimension) {
    const auto& m = test::model("mediapipe");
    Activations a;
    FitTarget t;
    t.mm[LipDim::Width] = -3.0;
    try {
        fit_pose(m, t, FitOptions{}, a);
        FAIL() << "negative width accepted";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
    }
    t.mm[LipDim::Width] = std::nan("");
    EXPECT_THROW(fit_pose(m, t, FitOptions{}, a), InvalidInput);
    t.mm[LipDim::Width] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(fit_pose(m, t, FitOptions{}, a), InvalidInput);
    EXPECT_THROW(fit_pose(m, FitTarget{}, FitOptions{}, a), InvalidInput);  // nothing observed
    for (double v : a.c) EXPECT_EQ(v, 0.0) << "output touched by a rejected fit";
    FitOptions bad;
    bad.regulariser = -1;
    t.mm[LipDim::Width] = 50;
    EXPECT_THROW(fit_pose(m, t, bad, a), InvalidInput);
    bad = FitOptions{};
    bad.max_iterations = 0;
    EXPECT_THROW(fit_pose(m, t, bad, a), InvalidInput);
}

TEST(FitPoseErrors, NanWarmStartIsReplacedNotPropagated) {
    const auto& m = test::model("mediapipe");
    Activations a;
    a[0] = std::nan("");
    FitTarget t;
    t.mm[LipDim::Openness] = *m.neutral[LipDim::Openness] + 3.0;
    const auto report = fit_pose(m, t, FitOptions{}, a);
    ASSERT_TRUE(report.usable);
    for (double v : a.c) EXPECT_TRUE(std::isfinite(v));
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         FitPoseTest,
                         ::testing::ValuesIn(oris::test::face_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::fit
