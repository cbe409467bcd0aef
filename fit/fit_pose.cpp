#include "fit/fit_pose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "fit/detail/costs.h"
#include "fit/detail/problem.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"

namespace oris::fit {
namespace {

void check_weight(double v, const char* field) {
    if (!std::isfinite(v) || v < 0)
        throw InvalidInput(std::string("fit options: ") + field + " = " + general(v) +
                           ": expected a finite value >= 0");
}

}  // namespace

LipDimensions denormalise(const LipDimensions& normalised, const LipModel& model) {
    LipDimensions out;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        if (!normalised[d]) continue;
        const double x0 = lip_dim_is_relative(d) ? 0.0 : model.neutral[d].value_or(0.0);
        out[d] = x0 + model.face_scale_mm * *normalised[d];
    }
    return out;
}

LipDimensions normalise(const LipDimensions& mm, const LipModel& model) {
    return oris::normalise(mm, model.neutral, model.face_scale_mm);
}

void check_target(const LipDimensions& mm, const std::string& where) {
    bool any = false;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        if (!mm[d]) continue;
        any = true;
        const std::string field =
            where + "." + std::string(kLipDimNames[static_cast<std::size_t>(i)]);
        const double v = *mm[d];
        if (!std::isfinite(v))
            throw InvalidInput(field + ": " + general(v) + ": expected a finite number");
        if (d == LipDim::Width && v <= 0)
            throw InvalidInput(field + ": " + general(v) + " mm: a width must be > 0");
        if (d == LipDim::OuterHeight && v < 0)
            throw InvalidInput(field + ": " + general(v) +
                               " mm: the outer lip height cannot be negative");
    }
    if (!any) throw InvalidInput(where + ": no dimension observed (every value is null)");
}

void FitOptions::validate() const {
    check_weight(dimension_weight, "dimension_weight");
    check_weight(contour_weight, "contour_weight");
    check_weight(interpenetration_weight, "interpenetration_weight");
    check_weight(symmetry_weight, "symmetry_weight");
    check_weight(asymmetry_threshold_mm, "asymmetry_threshold_mm");
    check_weight(regulariser, "regulariser");
    check_weight(reach_tolerance_mm, "reach_tolerance_mm");
    if (dimension_weight <= 0) throw InvalidInput("fit options: dimension_weight must be > 0");
    if (max_iterations < 1 || max_iterations > 10000)
        throw InvalidInput("fit options: max_iterations = " + std::to_string(max_iterations) +
                           ": expected 1..10000");
}

double FitReport::max_residual_mm() const {
    double m = 0;
    for (const auto& r : residual_mm.mm)
        if (r) m = std::max(m, std::abs(*r));
    return m;
}

namespace detail {

// Iterations of plain bounded Levenberg-Marquardt before the active-set phase.
constexpr int kActiveSetAfter = 6;
// Rounds of the active-set phase (each usually 2-5 iterations; the held set settles in 1-2).
constexpr int kActiveSetRounds = 8;

bool add_pose_terms(ceres::Problem& problem,
                    const LipModel& model,
                    const FitTarget& target,
                    const FitOptions& options,
                    double* c) {
    std::array<double, kLipDimCount> t{}, w{};
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto& v = target.mm.mm[static_cast<std::size_t>(i)];
        if (!v) continue;  // not observed: left out of the cost, not guessed
        t[static_cast<std::size_t>(i)] = *v;
        w[static_cast<std::size_t>(i)] = options.dimension_weight;
    }
    problem.AddResidualBlock(DimensionCost::create(model, t, w), nullptr, c);
    if (target.contour_mm && options.contour_weight > 0)
        problem.AddResidualBlock(
            ContourCost::create(model, *target.contour_mm, options.contour_weight), nullptr, c);
    if (options.interpenetration_weight > 0)
        problem.AddResidualBlock(
            InterpenetrationCost::create(model, options.interpenetration_weight), nullptr, c);
    // Left/right alike unless the targets say otherwise (corner heights differ).
    bool symmetric = true;
    const auto& cr = target.mm[LipDim::CornerRaiseR];
    const auto& cl = target.mm[LipDim::CornerRaiseL];
    if (cr && cl && std::abs(*cr - *cl) > options.asymmetry_threshold_mm) symmetric = false;
    if (target.contour_mm) {
        // Asymmetric contour: mirror partners' vertical changes differ.
        const auto& ct = *target.contour_mm;
        for (int k = 0; k < kMouthPointCount; ++k) {
            const int mk =
                lm68::kMirror[static_cast<std::size_t>(k + lm68::kMouthFirst)] - lm68::kMouthFirst;
            if (std::abs(ct[static_cast<std::size_t>(k)].y - ct[static_cast<std::size_t>(mk)].y) >
                options.asymmetry_threshold_mm)
                symmetric = false;
        }
    }
    if (symmetric && options.symmetry_weight > 0)
        problem.AddResidualBlock(SymmetryCost::create(options.symmetry_weight), nullptr, c);
    if (options.regulariser > 0)
        problem.AddResidualBlock(AnchorCost::create(options.regulariser), nullptr, c);
    for (int i = 0; i < kParamCount; ++i) {
        problem.SetParameterLowerBound(c, i, model.lower[static_cast<std::size_t>(i)]);
        problem.SetParameterUpperBound(c, i, model.upper[static_cast<std::size_t>(i)]);
    }
    return symmetric;
}

ceres::Solver::Options pose_solver_options(const FitOptions& options) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = options.max_iterations;
    // Relative tolerances. A reachable target converges quadratically to cost ~0, where the
    // relative cost change stays large until the step tolerance stops it (tests: residuals
    // < 1e-6 mm). An out-of-reach target keeps a large cost and Levenberg-Marquardt crawls along
    // the bounds: stopping at a 1e-7 relative change leaves it micrometres from its optimum.
    so.function_tolerance = 1e-7;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-10;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    return so;
}

// Gradient of the cost with respect to block `c`, from the residual blocks' own cost functions
// (Problem::Evaluate builds a new evaluator per call, which costs more than a solver iteration).
std::array<double, kParamCount> pose_gradient(const ceres::Problem& problem, double* c) {
    std::array<double, kParamCount> g{};
    std::vector<ceres::ResidualBlockId> blocks;
    problem.GetResidualBlocks(&blocks);
    std::vector<double> r, J;
    std::vector<double*> params;
    for (const auto id : blocks) {
        const ceres::CostFunction* f = problem.GetCostFunctionForResidualBlock(id);
        problem.GetParameterBlocksForResidualBlock(id, &params);
        const int n = f->num_residuals();
        r.resize(static_cast<std::size_t>(n));
        J.resize(static_cast<std::size_t>(n) * kParamCount);
        std::vector<double*> jac(params.size(), nullptr);
        for (std::size_t b = 0; b < params.size(); ++b)
            if (params[b] == c) jac[b] = J.data();
        f->Evaluate(params.data(), r.data(), jac.data());
        for (std::size_t b = 0; b < params.size(); ++b) {
            if (params[b] != c) continue;
            for (int k = 0; k < n; ++k)
                for (int i = 0; i < kParamCount; ++i)
                    g[static_cast<std::size_t>(i)] +=
                        J[static_cast<std::size_t>(k * kParamCount + i)] *
                        r[static_cast<std::size_t>(k)];
        }
    }
    return g;
}

void solve_pose(const LipModel& model,
                const FitTarget& target,
                const FitOptions& options,
                const std::vector<Anchor>& anchors,
                double* c,
                FitReport& report) {
    ceres::Problem problem;
    report.symmetric = add_pose_terms(problem, model, target, options, c);
    for (const auto& a : anchors) {
        std::array<double, kParamCount> held{};
        std::copy(a.c, a.c + kParamCount, held.begin());  // the neighbour, held while solving
        problem.AddResidualBlock(AnchorCost::create(a.weight, held), nullptr, c);
    }
    // Phase 1: Levenberg-Marquardt with the clamp bounds. Reachable targets converge here.
    ceres::Solver::Options so = pose_solver_options(options);
    so.max_num_iterations = std::min(kActiveSetAfter, std::max(2, options.max_iterations / 2));
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    report.initial_cost = summary.initial_cost;
    int iterations = static_cast<int>(summary.iterations.size()) - 1;
    // Phase 2 (active set): when the optimum lies on the bounds, projected steps crawl along
    // them (an out-of-reach target: 25+ iterations, stopping short of the optimum). Hold every
    // contraction that sits at a bound with its gradient pointing outward and solve for the
    // others (still bounded); repeat until the held set no longer changes (the KKT conditions).
    std::vector<int> previous;
    for (int round = 0;
         round < kActiveSetRounds && summary.termination_type == ceres::NO_CONVERGENCE &&
         iterations < options.max_iterations;
         ++round) {
        const auto gradient = pose_gradient(problem, c);
        std::vector<int> held;
        for (int i = 0; i < kParamCount; ++i) {
            const double lo = model.lower[static_cast<std::size_t>(i)],
                         hi = model.upper[static_cast<std::size_t>(i)];
            const double tol = 1e-9 * std::max(1.0, hi - lo);
            if ((c[i] <= lo + tol && gradient[static_cast<std::size_t>(i)] >= 0) ||
                (c[i] >= hi - tol && gradient[static_cast<std::size_t>(i)] <= 0))
                held.push_back(i);
        }
        if (round > 0 && held == previous) {
            summary.termination_type = ceres::CONVERGENCE;  // free set converged, held set stable
            summary.message =
                "converged with " + std::to_string(held.size()) + " contractions held at a bound";
            break;
        }
        previous = held;
        if (static_cast<int>(held.size()) == kParamCount) break;
        if (!held.empty()) problem.SetManifold(c, new ceres::SubsetManifold(kParamCount, held));
        // Short rounds: a free contraction that reaches a bound mid-round would crawl again;
        // the next round holds it instead.
        so.max_num_iterations = std::min(kActiveSetAfter, options.max_iterations - iterations);
        ceres::Solve(so, &problem, &summary);
        iterations += static_cast<int>(summary.iterations.size()) - 1;
        if (!held.empty()) problem.SetManifold(c, nullptr);
        if (summary.termination_type == ceres::CONVERGENCE)
            summary.termination_type = ceres::NO_CONVERGENCE;  // re-check
        if (!summary.IsSolutionUsable()) break;
    }
    report.usable = summary.IsSolutionUsable();
    report.final_cost = summary.final_cost;
    report.iterations = iterations;
    report.message = summary.message;
    for (int i = 0; i < kParamCount; ++i)
        if (!std::isfinite(c[i])) report.usable = false;
}

void fill_residuals(const LipModel& model,
                    const LipDimensions& target_mm,
                    const double* c,
                    double reach_tolerance_mm,
                    FitReport& report) {
    std::array<double, kLipDimCount> d{};
    dimensions(model, c, d.data());
    report.target_mm = LipDimensions{};
    report.achieved_mm = LipDimensions{};
    report.residual_mm = LipDimensions{};
    report.out_of_reach.clear();
    bool finite = true;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto dim = static_cast<LipDim>(i);
        report.achieved_mm[dim] = d[static_cast<std::size_t>(i)];
        if (!std::isfinite(d[static_cast<std::size_t>(i)])) finite = false;
        if (!target_mm[dim]) continue;
        report.target_mm[dim] = *target_mm[dim];
        const double r = d[static_cast<std::size_t>(i)] - *target_mm[dim];
        report.residual_mm[dim] = r;
        if (std::abs(r) > reach_tolerance_mm) report.out_of_reach.push_back({dim, r});
    }
    std::sort(
        report.out_of_reach.begin(), report.out_of_reach.end(), [](const auto& a, const auto& b) {
            return std::abs(a.residual_mm) > std::abs(b.residual_mm);
        });
    if (!finite) report.usable = false;
    report.reached = report.usable && report.out_of_reach.empty();
}

}  // namespace detail

FitReport fit_pose(const LipModel& model,
                   const FitTarget& target,
                   const FitOptions& options,
                   Activations& a) {
    const auto t0 = std::chrono::steady_clock::now();
    options.validate();
    check_target(target.mm, "target");
    std::array<double, kParamCount> c{};
    for (int i = 0; i < kParamCount; ++i) {
        const double v = a[i];
        c[static_cast<std::size_t>(i)] = std::isfinite(v)
                                             ? std::clamp(v,
                                                          model.lower[static_cast<std::size_t>(i)],
                                                          model.upper[static_cast<std::size_t>(i)])
                                             : model.lower[static_cast<std::size_t>(i)];
    }
    FitReport report;
    detail::solve_pose(model, target, options, {}, c.data(), report);
    detail::fill_residuals(model, target.mm, c.data(), options.reach_tolerance_mm, report);
    if (report.usable)
        for (int i = 0; i < kParamCount; ++i) a[i] = c[static_cast<std::size_t>(i)];
    else
        report.message = "not usable: " + report.message;
    report.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return report;
}

FitReport transfer_pose(const LipModel& model,
                        const LipDimensions& normalised,
                        const FitOptions& options,
                        Activations& a) {
    FitTarget t;
    t.mm = denormalise(normalised, model);
    return fit_pose(model, t, options, a);
}

FitReport evaluate_pose(const LipModel& model,
                        const LipDimensions& target_mm,
                        const Activations& a,
                        double reach_tolerance_mm) {
    const auto c = speech_params(a);
    FitReport report;
    report.usable = true;
    report.message = "evaluated, not fitted";
    detail::fill_residuals(model, target_mm, c.data(), reach_tolerance_mm, report);
    return report;
}

}  // namespace oris::fit
