// ceres::GradientChecker on every cost functor of the fit, on both bundled faces.

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "fit/detail/costs.h"
#include "fit_support.h"

namespace oris::fit {
namespace {

// Relative agreement of automatic and central-difference Jacobians; every cost is smooth (the
// interpenetration penalty is a soft minimum), so finite differences agree to ~1e-8.
constexpr double kGradientRelTol = 1e-6;
// Entries that are zero analytically come out as round-off (~1e-16) on both sides, where a purely
// relative test is meaningless; 1e-9 mm per unit contraction is far below any effect.
constexpr double kGradientAbsTol = 1e-9;

bool probe(const ceres::CostFunction& cost,
           const std::vector<const double*>& params,
           std::string& log) {
    ceres::NumericDiffOptions nd;
    const ceres::GradientChecker checker(
        &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
    ceres::GradientChecker::ProbeResults results;
    if (checker.Probe(params.data(), kGradientRelTol, &results)) return true;
    // GradientChecker flagged something: re-judge each entry with the absolute floor too.
    log.clear();
    bool ok = results.jacobians.size() == params.size();
    for (std::size_t b = 0; ok && b < results.jacobians.size(); ++b) {
        const auto& J = results.jacobians[b];
        const auto& N = results.numeric_jacobians[b];
        for (int i = 0; i < J.rows(); ++i)
            for (int j = 0; j < J.cols(); ++j) {
                const double err = std::abs(J(i, j) - N(i, j));
                if (err > kGradientRelTol * std::max(std::abs(J(i, j)), std::abs(N(i, j))) +
                              kGradientAbsTol) {
                    ok = false;
                    log += "block " + std::to_string(b) + " (" + std::to_string(i) + ", " +
                           std::to_string(j) + "): auto " + std::to_string(J(i, j)) + " numeric " +
                           std::to_string(N(i, j)) + "\n";
                }
            }
    }
    return ok;
}

class GradientTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GradientTest, EveryCostFunctorMatchesNumericDerivatives) {
    const auto& m = test::model(GetParam());
    std::mt19937 rng(11);
    std::array<double, kLipDimCount> target{}, weight{};
    for (int i = 0; i < kLipDimCount; ++i) {
        target[static_cast<std::size_t>(i)] =
            m.neutral.mm[static_cast<std::size_t>(i)].value_or(0) + 1.0;
        weight[static_cast<std::size_t>(i)] =
            i == static_cast<int>(LipDim::Protrusion) ? 0.0 : 1.0;  // one left out
    }
    std::array<glm::dvec2, kMouthPointCount> contour{};
    for (int k = 0; k < kMouthPointCount; ++k)
        contour[static_cast<std::size_t>(k)] = {0.1 * k, -0.05 * k};
    std::string log;
    for (int trial = 0; trial < 5; ++trial) {
        const auto c = test::random_speech(m, rng, false, 0.05, 0.95);
        const auto prev = test::random_speech(m, rng, false, 0.05, 0.95);
        std::unique_ptr<ceres::CostFunction> dim(detail::DimensionCost::create(m, target, weight));
        EXPECT_TRUE(probe(*dim, {c.data()}, log)) << "DimensionCost: " << log;
        std::unique_ptr<ceres::CostFunction> contour_cost(
            detail::ContourCost::create(m, contour, 0.7));
        EXPECT_TRUE(probe(*contour_cost, {c.data()}, log)) << "ContourCost: " << log;
        std::unique_ptr<ceres::CostFunction> sym(detail::SymmetryCost::create(0.5));
        EXPECT_TRUE(probe(*sym, {c.data()}, log)) << "SymmetryCost: " << log;
        std::unique_ptr<ceres::CostFunction> reg(detail::AnchorCost::create(0.01));
        EXPECT_TRUE(probe(*reg, {c.data()}, log)) << "AnchorCost (regulariser): " << log;
        std::unique_ptr<ceres::CostFunction> smooth(detail::AnchorCost::create(2.0, prev));
        EXPECT_TRUE(probe(*smooth, {c.data()}, log)) << "AnchorCost (smoothness): " << log;
    }
}

TEST_P(GradientTest, InterpenetrationPenaltyMatchesOpenAndPenetrating) {
    const auto& m = test::model(GetParam());
    std::unique_ptr<ceres::CostFunction> pen(detail::InterpenetrationCost::create(m, 10.0));
    std::string log;
    // Open (no penalty) and, where the rig can reach it, interpenetrating (active penalty).
    std::array<double, kParamCount> open{};
    open[kJawId] = 0.5;
    EXPECT_TRUE(probe(*pen, {open.data()}, log)) << log;
    std::mt19937 rng(3);
    int active = 0;
    for (int trial = 0; trial < 200 && active < 3; ++trial) {
        const auto c = test::random_speech(m, rng, false, 0.0, 1.0);
        double r = 0;
        const double* p = c.data();
        pen->Evaluate(&p, &r, nullptr);
        if (r >= -1e-3) continue;  // penetrating poses only (the open one is above)
        ++active;
        EXPECT_TRUE(probe(*pen, {c.data()}, log)) << log;
    }
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         GradientTest,
                         ::testing::ValuesIn(oris::test::face_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::fit
