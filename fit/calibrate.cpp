// Calibration of a rig's parameters against example shapes (docs/model.md 6.6).

#include "fit/calibrate.h"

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

// Parameter block layout: the 26 gain scales, then protrusion scale, plateau, corner weight,
// narrowing (mm).
constexpr int kProtrusion = kActuatorCount, kPlateau = kActuatorCount + 1, kCorner = kActuatorCount + 2,
              kNarrowing = kActuatorCount + 3, kThetaCount = kActuatorCount + 4;
constexpr double kStartPlateau = 0.3;  // a rig with the old (1 - rho^2)^2 profile starts here
constexpr double kMaxScale = 10.0, kMinScale = 0.1;

// What one landmark needs to be posed under changed parameters (docs/model.md 3, 4).
struct LandmarkParts {
    bool present = false;
    double weight = 0;                     // residual weight per mm
    glm::dvec3 rest{0.0};
    std::array<glm::dvec3, kActuatorCount> linear{};  // ids 2..25 at the current gains
    // Sphincter: in-plane offset times shield (draw direction), rho, and whether inside.
    bool in_sphincter = false;
    glm::dvec3 draw_dir{0.0};  // -(q_x x + q_y y) * S
    double rho = 1;
    glm::dvec3 narrowing{0.0};  // jaw narrowing at 1 mm
    double lower = 0, corner = 0, falloff = 0;  // jaw: label, corner proximity, fall-off
};

template <class T>
T smooth_plateau(double rho, const T& plateau) {
    // smoothstep(1, plateau, rho): 1 for rho <= plateau, 0 at rho = 1.
    T t = (T(rho) - T(1)) / (plateau - T(1));
    if (t < T(0)) t = T(0);
    if (t > T(1)) t = T(1);
    return t * t * (T(3) - T(2) * t);
}

// rig::JawWeightField::carried over T.
template <class T>
T carried(double lower, double corner_proximity, const T& kappa) {
    const T label = lower <= 0.5 ? T(2 * lower) * kappa : kappa + (T(1) - kappa) * T(2 * lower - 1);
    const T corner = kappa * T(corner_proximity);
    return corner > label ? corner : label;
}

struct Model {
    std::array<LandmarkParts, lm68::kCount> lm{};
    glm::dvec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
    glm::dvec3 pivot{0.0}, axis{1, 0, 0};
    double theta_max = 0;  // rad
    double draw_gain = 1, protrusion_mm = 0;
    double face_scale = 1;

    template <class T>
    void point(int k, const T* th, const T* c, T* out) const {
        using std::cos;
        using std::sin;
        const LandmarkParts& L = lm[static_cast<std::size_t>(k)];
        T p[3] = {T(L.rest.x), T(L.rest.y), T(L.rest.z)};
        for (int i = kFirstLinearId; i < kActuatorCount; ++i) {
            const glm::dvec3& d = L.linear[static_cast<std::size_t>(i)];
            if (d.x == 0 && d.y == 0 && d.z == 0) continue;
            const T s = c[i] * th[i];
            p[0] += s * d.x;
            p[1] += s * d.y;
            p[2] += s * d.z;
        }
        if (L.in_sphincter) {
            const T w = smooth_plateau(L.rho, th[kPlateau]);
            const T draw = c[kOrbicularisOrisId] * th[kOrbicularisOrisId] * T(draw_gain) * w;
            const T prot = c[kOrbicularisOrisId] * th[kProtrusion] * T(protrusion_mm) * w;
            for (int a = 0; a < 3; ++a) p[a] += draw * L.draw_dir[a] + prot * z[a];
        }
        for (int a = 0; a < 3; ++a) p[a] += c[kJawId] * th[kNarrowing] * L.narrowing[a];
        if ((L.lower > 0 || L.corner > 0) && L.falloff > 0) {
            T w = carried(L.lower, L.corner, th[kCorner]) * T(L.falloff);
            if (w > T(1)) w = T(1);
            const T phi = c[kJawId] * th[kJawId] * T(theta_max) * w;
            const T s = sin(phi), co = cos(phi);
            const glm::dvec3 r = L.rest - pivot;
            const glm::dvec3 kxr = glm::cross(axis, r);
            const double kr = glm::dot(axis, r);
            for (int a = 0; a < 3; ++a) p[a] += r[a] * (co - T(1)) + kxr[a] * s + axis[a] * kr * (T(1) - co);
        }
        for (int a = 0; a < 3; ++a) out[a] = p[a];
    }
};

struct ExampleCost {
    const Model* model;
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

struct PriorCost {
    std::array<double, kThetaCount> centre{}, weight{};
    template <class T>
    bool operator()(const T* th, T* r) const {
        for (int i = 0; i < kThetaCount; ++i)
            r[i] = T(weight[static_cast<std::size_t>(i)]) * (th[i] - T(centre[static_cast<std::size_t>(i)]));
        return true;
    }
};

struct RegulariserCost {
    double weight;
    template <class T>
    bool operator()(const T* c, T* r) const {
        for (int i = 0; i < kActuatorCount; ++i) r[i] = T(weight) * c[i];
        return true;
    }
};

Model build_model(const rig::Deformer& d, const CalibrationOptions& o) {
    const rig::Rig& rig = d.rig();
    const auto& rest = d.rest();
    Model m;
    m.x = rig.frame.x;
    m.y = rig.frame.y;
    m.z = rig.frame.z;
    m.pivot = rig.jaw.pivot;
    m.axis = glm::normalize(rig.jaw.axis);
    m.theta_max = rig.jaw.max_angle_deg * std::numbers::pi / 180;
    m.draw_gain = rig.orbicularis.draw_gain;
    m.protrusion_mm = rig.orbicularis.protrusion_mm;
    m.face_scale = rig.face_scale_mm;
    std::map<int, std::vector<int>> at_vertex;  // vertex -> landmarks on it
    for (int k = 0; k < lm68::kCount; ++k)
        if (rig.landmarks.has(k)) at_vertex[rig.landmarks[k]].push_back(k);
    const rig::Mesh mesh{rest, {}, rig.unit, ""};
    const rig::JawWeightField jaw_field(rig, mesh);
    rig::Jaw unit_narrowing = rig.jaw;
    unit_narrowing.narrowing_mm = 1.0;
    if (!(unit_narrowing.narrowing_radius_mm > 0)) unit_narrowing.narrowing_radius_mm = 0.25 * rig.face_scale_mm;
    const double half = rig::rest_mouth_half_width(rig, rest);
    const auto& oo = rig.orbicularis;
    for (const auto& [v, ks] : at_vertex) {
        const auto vi = static_cast<std::size_t>(v);
        LandmarkParts L;
        L.present = true;
        L.rest = rest[vi];
        for (int id = kFirstLinearId; id < kActuatorCount; ++id) {
            const auto& B = d.basis(id);
            const auto it = std::lower_bound(B.vertex.begin(), B.vertex.end(), v);
            if (it != B.vertex.end() && *it == v)
                L.linear[static_cast<std::size_t>(id)] = B.displacement[static_cast<std::size_t>(it - B.vertex.begin())];
        }
        if (!rig.labels.excluded[vi]) {
            const glm::dvec3 dq = rest[vi] - oo.centre;
            const glm::dvec3 q(glm::dot(dq, rig.frame.x), glm::dot(dq, rig.frame.y), glm::dot(dq, rig.frame.z));
            const glm::dvec3 nq = q / oo.semi_axes;
            const double rho2 = glm::dot(nq, nq);
            if (rho2 < 1) {
                L.in_sphincter = true;
                L.rho = std::sqrt(rho2);
                const double r = std::sqrt(q.x * q.x + q.y * q.y);
                const double S = smoothstep(oo.shield_mm, 1.2 * oo.shield_mm, r);
                L.draw_dir = -S * (q.x * rig.frame.x + q.y * rig.frame.y);
            }
        }
        if (rig.labels.region[vi] != 3)
            L.narrowing = rig::jaw_narrowing_displacement(unit_narrowing, rig.frame, half, rest[vi]);
        if (rig.labels.region[vi] != 3) {  // the jaw never moves the eyes (rig::compute_jaw_weights)
            L.lower = rig.labels.lower[vi];
            L.corner = jaw_field.corner_proximity(rest[vi]);
            L.falloff = jaw_field.falloff(rest[vi]);
        }
        for (int k : ks) {
            L.weight = (k >= lm68::kMouthFirst && k <= lm68::kMouthLast) ? o.mouth_weight : o.other_weight;
            m.lm[static_cast<std::size_t>(k)] = L;
        }
    }
    return m;
}

double rms(const Model& m, const double* th, const Activations& a, const CalibrationExample& ex) {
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
    if (max_iterations < 1 || max_iterations > 10000)
        throw InvalidInput("calibration options: max_iterations = " + std::to_string(max_iterations) +
                           ": expected 1..10000");
}

CalibrationResult calibrate_rig(const rig::Deformer& deformer,
                                const std::vector<CalibrationExample>& examples,
                                const CalibrationOptions& options) {
    options.validate();
    const rig::Rig& rig = deformer.rig();
    const Model model = build_model(deformer, options);
    std::vector<int> points;
    for (int k = 0; k < lm68::kCount; ++k)
        if (model.lm[static_cast<std::size_t>(k)].present) points.push_back(k);

    std::array<double, kThetaCount> start{};
    for (int i = 0; i < kActuatorCount; ++i) start[static_cast<std::size_t>(i)] = 1.0;
    start[kProtrusion] = 1.0;
    start[kPlateau] = rig.orbicularis.plateau > 0 ? rig.orbicularis.plateau : kStartPlateau;
    start[kCorner] = rig.jaw.corner_weight;
    start[kNarrowing] = rig.jaw.narrowing_mm;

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
            } else {
                problem.AddResidualBlock(
                    new ceres::AutoDiffCostFunction<RegulariserCost, kActuatorCount, kActuatorCount>(
                        new RegulariserCost{options.regulariser}),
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

        ceres::Solver::Options so;
        so.linear_solver_type = ceres::DENSE_QR;
        so.max_num_iterations = options.max_iterations;
        so.function_tolerance = 1e-12;
        so.gradient_tolerance = 1e-12;
        so.parameter_tolerance = 1e-12;
        so.logging_type = ceres::SILENT;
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
