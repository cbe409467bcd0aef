// Calibration of a rig's parameters against example shapes (docs/model.md 6.6).

#include "fit/calibrate.h"

#include "fit/detail/landmark_model.h"
#include "fit/detail/problem.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "rig/place.h"
#include "rig/rig_io.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/math.h"

namespace oris::fit {
namespace {

constexpr double kStartPlateau = 0.3;  // a rig with the old (1 - rho^2)^2 profile starts here
constexpr double kMaxScale = 10.0, kMinScale = 0.1;
using detail::kCorner;
using detail::kNarrowing;
using detail::kPlateau;
using detail::kProtrusion;
using detail::kThetaCount;
using detail::kTilt;
using detail::LandmarkModel;

struct ExampleCost {
    const LandmarkModel* model;
    const CalibrationExample* ex;
    std::vector<int> points;
    template <class T>
    bool operator()(const T* th, const T* c_free, T* r) const {
        T c[kActuatorCount];
        for (int i = 0; i < kActuatorCount; ++i)
            c[i] = ex->held[static_cast<std::size_t>(i)] ? T(*ex->held[static_cast<std::size_t>(i)]) : c_free[i];
        int n = 0;
        for (int k : points) {
            T p[3];
            model->point(k, th, c, p);
            const auto& L = model->lm[static_cast<std::size_t>(k)];
            const glm::dvec3& t = ex->landmarks[static_cast<std::size_t>(k)];
            for (int a = 0; a < 3; ++a) r[n++] = T(L.weight) * (p[a] - T(t[a]));
        }
        return true;
    }
};

// The muscle's motion magnitude against the example's (docs/model.md 6.6): the RMS landmark motion
// of the held contractions over the landmarks the example moves by at least `moved_fraction` of its
// largest landmark motion, minus the example's RMS motion there (the ratio oris eval scans reports,
// docs/model.md 12.4). Positions alone give a muscle whose direction differs from its example a
// smaller strength than the example's motion (least squares shrinks toward the projection).
struct MagnitudeCost {
    const LandmarkModel* model;
    const CalibrationExample* ex;
    std::vector<int> points;  // the moved landmarks
    double target_rms = 0;    // the example's RMS motion over them (mm)
    double weight = 0;
    template <class T>
    bool operator()(const T* th, T* r) const {
        T c[kActuatorCount];
        for (int i = 0; i < kActuatorCount; ++i) c[i] = T(ex->held[static_cast<std::size_t>(i)].value_or(0.0));
        T sum(0);
        for (int k : points) {
            T p[3];
            model->point(k, th, c, p);
            const auto& rest = model->lm[static_cast<std::size_t>(k)].rest;
            for (int a = 0; a < 3; ++a) sum += (p[a] - T(rest[a])) * (p[a] - T(rest[a]));
        }
        using std::sqrt;
        r[0] = T(weight) * (sqrt(sum / T(static_cast<double>(points.size())) + T(1e-12)) - T(target_rms));
        return true;
    }
};

struct PriorCost {
    std::array<double, kThetaCount> centre{}, weight{};
    template <class T>
    bool operator()(const T* th, T* r) const {
        for (int i = 0; i < kThetaCount; ++i)
            r[i] = T(weight[static_cast<std::size_t>(i)]) * (th[i] - T(centre[static_cast<std::size_t>(i)]));
        return true;
    }
};

double rms(const LandmarkModel& m, const double* th, const Activations& a, const CalibrationExample& ex) {
    double s = 0;
    int n = 0;
    for (int k = 0; k < lm68::kCount; ++k) {
        if (!m.lm[static_cast<std::size_t>(k)].present) continue;
        double p[3];
        m.point(k, th, a.c.data(), p);
        const glm::dvec3 t = ex.landmarks[static_cast<std::size_t>(k)];
        s += (p[0] - t.x) * (p[0] - t.x) + (p[1] - t.y) * (p[1] - t.y) + (p[2] - t.z) * (p[2] - t.z);
        ++n;
    }
    return n ? std::sqrt(s / n) : 0;
}

}  // namespace

RigAdjustment RigAdjustment::of(const rig::Rig& rig) {
    RigAdjustment a;
    a.gain_scale.fill(1.0);
    a.plateau = rig.orbicularis.plateau;
    a.corner_weight = rig.jaw.corner_weight;
    a.narrowing_mm = rig.jaw.narrowing_mm;
    a.protrusion_tilt = rig.orbicularis.protrusion_tilt;
    return a;
}

void CalibrationOptions::validate() const {
    auto check = [](double v, const char* f) {
        if (!std::isfinite(v) || v < 0)
            throw InvalidInput(std::string("calibration options: ") + f + " = " + general(v) +
                               ": expected a finite value >= 0");
    };
    check(mouth_weight, "mouth_weight");
    check(other_weight, "other_weight");
    check(prior_weight, "prior_weight");
    check(regulariser, "regulariser");
    check(magnitude_weight, "magnitude_weight");
    if (!(moved_fraction > 0 && moved_fraction <= 1))
        throw InvalidInput("calibration options: moved_fraction = " + general(moved_fraction) + ": expected 0 < f <= 1");
    if (max_iterations < 1 || max_iterations > 10000)
        throw InvalidInput("calibration options: max_iterations = " + std::to_string(max_iterations) +
                           ": expected 1..10000");
}

CalibrationResult calibrate_rig(const rig::Deformer& deformer,
                                const std::vector<CalibrationExample>& examples,
                                const CalibrationOptions& options) {
    options.validate();
    const rig::Rig& rig = deformer.rig();
    const LandmarkModel model = detail::build_landmark_model(deformer, options.mouth_weight, options.other_weight);
    std::vector<int> points;
    for (int k = 0; k < lm68::kCount; ++k)
        if (model.lm[static_cast<std::size_t>(k)].present) points.push_back(k);

    std::array<double, kThetaCount> start{};
    for (int i = 0; i < kActuatorCount; ++i) start[static_cast<std::size_t>(i)] = 1.0;
    start[kProtrusion] = 1.0;
    start[kPlateau] = rig.orbicularis.plateau > 0 ? rig.orbicularis.plateau : kStartPlateau;
    start[kCorner] = rig.jaw.corner_weight;
    start[kNarrowing] = rig.jaw.narrowing_mm;
    start[kTilt] = rig.orbicularis.protrusion_tilt;

    // One solve from a starting plateau. The plateau weight is flat inside rho_p, so a landmark
    // inside it gives no gradient: the solve is repeated from several plateaus and the lowest
    // cost kept (the prior still pulls toward the rig's own value).
    auto solve_from = [&](double plateau0, std::array<double, kThetaCount>& th,
                          std::vector<std::array<double, kActuatorCount>>& c, ceres::Solver::Summary& summary) {
        th = start;
        th[kPlateau] = plateau0;
        c.assign(examples.size(), {});
        ceres::Problem problem;
        for (std::size_t e = 0; e < examples.size(); ++e) {
            const auto& ex = examples[e];
            std::array<bool, kActuatorCount> seen{};
            for (int id : ex.free) {
                if (id < 0 || id >= kActuatorCount)
                    throw InvalidInput(ex.name + ": actuator id " + std::to_string(id) + " out of range");
                if (seen[static_cast<std::size_t>(id)] || ex.held[static_cast<std::size_t>(id)])
                    throw InvalidInput(ex.name + ": " + std::string(kActuatorNames[static_cast<std::size_t>(id)]) +
                                       " named twice");
                seen[static_cast<std::size_t>(id)] = true;
            }
            auto& ce = c[e];
            for (int i = 0; i < kActuatorCount; ++i) {
                const auto& h = ex.held[static_cast<std::size_t>(i)];
                ce[static_cast<std::size_t>(i)] = h ? *h : 0.0;
            }
            const int nres = 3 * static_cast<int>(points.size());
            auto* cost = new ceres::AutoDiffCostFunction<ExampleCost, ceres::DYNAMIC, kThetaCount, kActuatorCount>(
                new ExampleCost{&model, &ex, points}, nres);
            problem.AddResidualBlock(cost, nullptr, th.data(), ce.data());
            if (ex.free.empty()) {
                problem.SetParameterBlockConstant(ce.data());
                if (options.magnitude_weight > 0) {
                    // Every contraction is held: the example is the muscles' full action, so their
                    // motion should be as large as the example's.
                    MagnitudeCost mc{&model, &ex, {}, 0.0, options.magnitude_weight};
                    double largest = 0;
                    for (int k : points)
                        largest = std::max(largest, glm::length(ex.landmarks[static_cast<std::size_t>(k)] -
                                                                model.lm[static_cast<std::size_t>(k)].rest));
                    double ss = 0;
                    for (int k : points) {
                        const double d = glm::length(ex.landmarks[static_cast<std::size_t>(k)] -
                                                     model.lm[static_cast<std::size_t>(k)].rest);
                        if (largest > 0 && d >= options.moved_fraction * largest) {
                            mc.points.push_back(k);
                            ss += d * d;
                        }
                    }
                    if (!mc.points.empty()) {
                        mc.target_rms = std::sqrt(ss / static_cast<double>(mc.points.size()));
                        problem.AddResidualBlock(
                            new ceres::AutoDiffCostFunction<MagnitudeCost, 1, kThetaCount>(new MagnitudeCost(mc)),
                            nullptr, th.data());
                    }
                }
            } else {
                problem.AddResidualBlock(
                    new ceres::AutoDiffCostFunction<detail::RegulariserCost, kActuatorCount, kActuatorCount>(
                        new detail::RegulariserCost{options.regulariser}),
                    nullptr, ce.data());
                std::vector<int> fixed;
                for (int i = 0; i < kActuatorCount; ++i)
                    if (!seen[static_cast<std::size_t>(i)]) fixed.push_back(i);
                if (!fixed.empty()) problem.SetManifold(ce.data(), new ceres::SubsetManifold(kActuatorCount, fixed));
                for (int id : ex.free) {
                    const auto r = rig.clamp(id);
                    problem.SetParameterLowerBound(ce.data(), id, r[0]);
                    problem.SetParameterUpperBound(ce.data(), id, r[1]);
                }
            }
        }
        PriorCost prior;
        prior.centre = start;
        for (int i = 0; i < kThetaCount; ++i) prior.weight[static_cast<std::size_t>(i)] = options.prior_weight;
        prior.weight[kNarrowing] = options.prior_weight / rig.face_scale_mm;
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, kThetaCount, kThetaCount>(new PriorCost(prior)),
                                 nullptr, th.data());
        // Bounds that keep the rig valid (docs/model.md 2.3, 3, 4) and the anatomy plausible.
        for (int id = kFirstLinearId; id < kActuatorCount; ++id) {
            const auto& m = rig.linear[static_cast<std::size_t>(id - kFirstLinearId)];
            const double hi = m.gain_mm > 0 ? 0.63 * m.falloff_start_mm / (m.gain_mm * m.clamp[1]) : kMaxScale;
            problem.SetParameterLowerBound(th.data(), id, kMinScale);
            problem.SetParameterUpperBound(th.data(), id, std::max(kMinScale, std::min(kMaxScale, hi)));
        }
        const auto& oo = rig.orbicularis;
        problem.SetParameterLowerBound(th.data(), kOrbicularisOrisId, kMinScale);
        problem.SetParameterUpperBound(th.data(), kOrbicularisOrisId,
                                       std::max(kMinScale, 1.0 / std::max(1e-9, oo.draw_gain * oo.clamp[1])));
        problem.SetParameterLowerBound(th.data(), kJawId, 0.5);
        problem.SetParameterUpperBound(th.data(), kJawId, 45.0 / (rig.jaw.max_angle_deg * rig.jaw.clamp[1]));
        problem.SetParameterLowerBound(th.data(), kProtrusion, kMinScale);
        problem.SetParameterUpperBound(th.data(), kProtrusion, kMaxScale);
        problem.SetParameterLowerBound(th.data(), kPlateau, 0.0);
        problem.SetParameterUpperBound(th.data(), kPlateau, 0.9);
        problem.SetParameterLowerBound(th.data(), kCorner, 0.0);
        problem.SetParameterUpperBound(th.data(), kCorner, 1.0);
        problem.SetParameterLowerBound(th.data(), kNarrowing, 0.0);
        problem.SetParameterUpperBound(th.data(), kNarrowing, 0.15 * rig.face_scale_mm);
        problem.SetParameterLowerBound(th.data(), kTilt, -rig::kMaxProtrusionTilt);
        problem.SetParameterUpperBound(th.data(), kTilt, rig::kMaxProtrusionTilt);

        const ceres::Solver::Options so = detail::tight_solver_options(options.max_iterations);
        ceres::Solve(so, &problem, &summary);
    };
    CalibrationResult out;
    std::array<double, kThetaCount> th{};
    std::vector<std::array<double, kActuatorCount>> c;
    ceres::Solver::Summary summary;
    bool first = true;
    for (double p0 : {start[kPlateau], 0.2, 0.45, 0.7}) {
        std::array<double, kThetaCount> th_try{};
        std::vector<std::array<double, kActuatorCount>> c_try;
        ceres::Solver::Summary s_try;
        solve_from(p0, th_try, c_try, s_try);
        if (first || s_try.final_cost < summary.final_cost) {
            th = th_try;
            c = c_try;
            summary = s_try;
        }
        if (first) {  // the examples' held contractions at the rig's own values
            for (std::size_t e = 0; e < examples.size(); ++e) {
                Activations a;
                for (int i = 0; i < kActuatorCount; ++i)
                    a[i] = examples[e].held[static_cast<std::size_t>(i)].value_or(0.0);
                out.rms_before_mm.push_back(rms(model, start.data(), a, examples[e]));
            }
        }
        first = false;
    }
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.iterations = static_cast<int>(summary.iterations.size());
    out.message = summary.message;
    out.adjustment = RigAdjustment::of(rig);
    for (int i = 0; i < kActuatorCount; ++i) out.adjustment.gain_scale[static_cast<std::size_t>(i)] = th[static_cast<std::size_t>(i)];
    out.adjustment.protrusion_scale = th[kProtrusion];
    out.adjustment.plateau = th[kPlateau];
    out.adjustment.corner_weight = th[kCorner];
    out.adjustment.narrowing_mm = th[kNarrowing];
    out.adjustment.protrusion_tilt = th[kTilt];
    for (std::size_t e = 0; e < examples.size(); ++e) {
        Activations a;
        a.c = c[e];
        out.contractions.push_back(a);
        out.rms_after_mm.push_back(rms(model, th.data(), a, examples[e]));
    }
    return out;
}

rig::Rig adjusted_rig(const rig::Rig& in, const rig::Mesh& rest, const RigAdjustment& adj) {
    rig::Rig r = in;
    for (int id = kFirstLinearId; id < kActuatorCount; ++id)
        r.linear[static_cast<std::size_t>(id - kFirstLinearId)].gain_mm *= adj.gain_scale[static_cast<std::size_t>(id)];
    r.orbicularis.draw_gain *= adj.gain_scale[kOrbicularisOrisId];
    r.orbicularis.protrusion_mm *= adj.protrusion_scale;
    r.orbicularis.plateau = adj.plateau;
    r.orbicularis.protrusion_tilt = adj.protrusion_tilt;
    r.jaw.max_angle_deg *= adj.gain_scale[kJawId];
    r.jaw.clamp[0] = std::max(-1.0, r.jaw.clamp[0] / adj.gain_scale[kJawId]);  // the same closing angle
    r.jaw.corner_weight = adj.corner_weight;
    r.jaw.narrowing_mm = adj.narrowing_mm;
    if (!(r.jaw.narrowing_radius_mm > 0)) r.jaw.narrowing_radius_mm = 0.25 * r.face_scale_mm;
    rig::compute_jaw_weights(r, rest);
    rig::validate_rig(r, "calibrated rig " + r.id);
    return r;
}

}  // namespace oris::fit
