// Every actuator fitted to lip, brow and nose dimensions (fit/fit_shape.h).

#include "fit/fit_shape.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fit/detail/landmark_model.h"
#include "fit/detail/problem.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"

namespace oris::fit {
namespace {

using detail::kThetaCount;
using detail::LandmarkModel;

// One observed dimension: which group (lips 0, brows 1), its index, its target.
struct Observed {
    int group;
    int index;
    double target;
};

template <class T>
struct P3 {
    T v[3];
};

struct DimensionCost {
    const LandmarkModel* model;
    std::array<double, kThetaCount> theta;
    std::vector<Observed> observed;
    double weight, interpenetration;
    template <class T>
    P3<T> at(int k, const T* c) const {
        T th[kThetaCount];
        for (int i = 0; i < kThetaCount; ++i) th[i] = T(theta[static_cast<std::size_t>(i)]);
        P3<T> p;
        model->point(k, th, c, p.v);
        return p;
    }
    template <class T>
    T along(const P3<T>& p, const glm::dvec3& axis) const {
        return p.v[0] * axis.x + p.v[1] * axis.y + p.v[2] * axis.z;
    }
    template <class T>
    T raise(int k, const T* c) const {  // y.(P_k - P_k rest)
        return along(at(k, c), model->y) - T(glm::dot(model->lm[static_cast<std::size_t>(k)].rest, model->y));
    }
    template <class T>
    T distance(int a, int b, const T* c) const {
        using std::sqrt;
        const auto pa = at(a, c), pb = at(b, c);
        T s = T(0);
        for (int i = 0; i < 3; ++i) s += (pa.v[i] - pb.v[i]) * (pa.v[i] - pb.v[i]);
        return sqrt(s);
    }
    template <class T>
    T lip(LipDim d, const T* c) const {
        using namespace lm68;
        const auto& y = model->y;
        const auto& z = model->z;
        auto fwd = [&](int k) {
            return along(at(k, c), z) - T(glm::dot(model->lm[static_cast<std::size_t>(k)].rest, z));
        };
        switch (d) {
            case LipDim::Width: return distance(kOuterCornerR, kOuterCornerL, c);
            case LipDim::Openness: return along(at(kInnerTop, c), y) - along(at(kInnerBottom, c), y);
            case LipDim::OuterHeight: return along(at(kOuterTop, c), y) - along(at(kOuterBottom, c), y);
            case LipDim::UpperRaise: return raise(kOuterTop, c);
            case LipDim::LowerDrop: return -raise(kOuterBottom, c);
            case LipDim::CornerRaiseR: return raise(kOuterCornerR, c);
            case LipDim::CornerRaiseL: return raise(kOuterCornerL, c);
            case LipDim::Protrusion: return T(0.5) * (fwd(kOuterTop) + fwd(kOuterBottom));
            case LipDim::ProtrusionUpper: return fwd(kOuterTop);
            case LipDim::ProtrusionLower: return fwd(kOuterBottom);
        }
        return T(0);
    }
    template <class T>
    T brow(BrowDim d, const T* c) const {
        using namespace lm68;
        switch (d) {
            case BrowDim::InnerRaiseR: return raise(kBrowInnerR, c);
            case BrowDim::InnerRaiseL: return raise(kBrowInnerL, c);
            case BrowDim::OuterRaiseR: return raise(kBrowOuterR, c);
            case BrowDim::OuterRaiseL: return raise(kBrowOuterL, c);
            case BrowDim::Squeeze: {
                const auto& r = model->lm;
                const double rest = glm::length(r[kBrowInnerR].rest - r[kBrowInnerL].rest);
                return T(rest) - distance(kBrowInnerR, kBrowInnerL, c);
            }
            case BrowDim::NoseRaiseR: return raise(kNoseWingR, c);
            case BrowDim::NoseRaiseL: return raise(kNoseWingL, c);
        }
        return T(0);
    }
    template <class T>
    bool operator()(const T* c, T* r) const {
        std::size_t n = 0;
        for (const auto& o : observed) {
            const T v = o.group == 0 ? lip(static_cast<LipDim>(o.index), c) : brow(static_cast<BrowDim>(o.index), c);
            r[n++] = T(weight) * (v - T(o.target));
        }
        const T open = lip(LipDim::Openness, c);
        r[n] = open < T(0) ? T(interpenetration) * open : T(0);
        return true;
    }
};

void check_weight(double v, const char* field) {
    if (!std::isfinite(v) || v < 0)
        throw InvalidInput(std::string("shape fit options: ") + field + " = " + general(v) +
                           ": expected a finite value >= 0");
}

template <class F>
void each(const ShapeTarget& t, F&& f) {
    for (const auto& v : t.lips.mm) f(v);
    for (const auto& v : t.brows.mm) f(v);
}

ShapeTarget difference(const ShapeTarget& achieved, const ShapeTarget& target) {
    ShapeTarget out;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        if (target.lips[d] && achieved.lips[d]) out.lips[d] = *achieved.lips[d] - *target.lips[d];
    }
    for (int i = 0; i < kBrowDimCount; ++i) {
        const auto d = static_cast<BrowDim>(i);
        if (target.brows[d] && achieved.brows[d]) out.brows[d] = *achieved.brows[d] - *target.brows[d];
    }
    return out;
}

}  // namespace

void ShapeFitOptions::validate() const {
    check_weight(dimension_weight, "dimension_weight");
    check_weight(interpenetration_weight, "interpenetration_weight");
    check_weight(regulariser, "regulariser");
    if (dimension_weight <= 0) throw InvalidInput("shape fit options: dimension_weight must be > 0");
    if (max_iterations < 1 || max_iterations > 10000)
        throw InvalidInput("shape fit options: max_iterations = " + std::to_string(max_iterations) +
                           ": expected 1..10000");
}

double max_abs_mm(const ShapeTarget& t) {
    double m = 0;
    each(t, [&](const std::optional<double>& v) {
        if (v) m = std::max(m, std::abs(*v));
    });
    return m;
}

double rms_mm(const ShapeTarget& t) {
    double s = 0;
    int n = 0;
    each(t, [&](const std::optional<double>& v) {
        if (!v) return;
        s += *v * *v;
        ++n;
    });
    return n ? std::sqrt(s / n) : 0.0;
}

double ShapeFitReport::max_residual_mm() const { return max_abs_mm(residual); }
double ShapeFitReport::max_rest_residual_mm() const { return max_abs_mm(rest_residual); }
double ShapeFitReport::rms_residual_mm() const { return rms_mm(residual); }
double ShapeFitReport::rms_rest_residual_mm() const { return rms_mm(rest_residual); }

ShapeTarget measure_shape(const rig::Deformer& deformer, const Activations& a) {
    const auto posed = deformer.pose(a);
    return {rig::measure_lips(deformer.rig(), posed, deformer.rest()),
            rig::measure_brows(deformer.rig(), posed, deformer.rest())};
}

ShapeFitReport fit_shape(const rig::Deformer& deformer,
                         const ShapeTarget& target,
                         const ShapeFitOptions& options,
                         Activations& a) {
    options.validate();
    const rig::Rig& rig = deformer.rig();
    const LandmarkModel model = detail::build_landmark_model(deformer, 1.0, 1.0);
    auto cost = std::make_unique<DimensionCost>();
    cost->model = &model;
    cost->theta = detail::identity_parameters(rig);
    cost->weight = options.dimension_weight;
    cost->interpenetration = options.interpenetration_weight;
    auto need = [&](int k, const std::string& what) {
        if (!model.lm[static_cast<std::size_t>(k)].present)
            throw InvalidInput("shape fit: " + what + " needs landmark " + std::to_string(k) + ", which the rig lacks");
    };
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto& v = target.lips.mm[static_cast<std::size_t>(i)];
        if (!v) continue;
        if (!std::isfinite(*v))
            throw InvalidInput("shape fit: " + std::string(kLipDimNames[static_cast<std::size_t>(i)]) + " = " +
                               general(*v) + ": expected a finite number");
        cost->observed.push_back({0, i, *v});
    }
    for (int i = 0; i < kBrowDimCount; ++i) {
        const auto& v = target.brows.mm[static_cast<std::size_t>(i)];
        if (!v) continue;
        const std::string name(kBrowDimNames[static_cast<std::size_t>(i)]);
        if (!std::isfinite(*v))
            throw InvalidInput("shape fit: " + name + " = " + general(*v) + ": expected a finite number");
        using namespace lm68;
        static constexpr std::array<std::array<int, 2>, kBrowDimCount> kPoints = {{{kBrowInnerR, kBrowInnerR},
                                                                                   {kBrowInnerL, kBrowInnerL},
                                                                                   {kBrowOuterR, kBrowOuterR},
                                                                                   {kBrowOuterL, kBrowOuterL},
                                                                                   {kBrowInnerR, kBrowInnerL},
                                                                                   {kNoseWingR, kNoseWingR},
                                                                                   {kNoseWingL, kNoseWingL}}};
        for (int k : kPoints[static_cast<std::size_t>(i)]) need(k, name);
        cost->observed.push_back({1, i, *v});
    }
    if (cost->observed.empty()) throw InvalidInput("shape fit: no dimension observed (every value is empty)");
    const int residuals = static_cast<int>(cost->observed.size()) + 1;
    const DimensionCost* view = cost.get();

    // Two starts (rest, and every actuator a fifth of its range up): the lower final cost is kept.
    ShapeFitReport out;
    Activations best;
    double best_cost = 0;
    bool first = true;
    for (double from : {0.0, 0.2}) {
        std::array<double, kActuatorCount> c{};
        for (int i = 0; i < kActuatorCount; ++i) {
            const auto r = rig.clamp(i);
            c[static_cast<std::size_t>(i)] = std::clamp(from * r[1], r[0], r[1]);
        }
        ceres::Problem problem;
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<DimensionCost, ceres::DYNAMIC, kActuatorCount>(new DimensionCost(*view),
                                                                                           residuals),
            nullptr, c.data());
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<detail::RegulariserCost, kActuatorCount, kActuatorCount>(
                                     new detail::RegulariserCost{options.regulariser}),
                                 nullptr, c.data());
        for (int i = 0; i < kActuatorCount; ++i) {
            const auto r = rig.clamp(i);
            problem.SetParameterLowerBound(c.data(), i, r[0]);
            problem.SetParameterUpperBound(c.data(), i, r[1]);
        }
        const ceres::Solver::Options so = detail::tight_solver_options(options.max_iterations);
        ceres::Solver::Summary summary;
        ceres::Solve(so, &problem, &summary);
        const bool finite = std::all_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); });
        if (!finite || summary.termination_type == ceres::FAILURE) continue;
        if (first || summary.final_cost < best_cost) {
            best.c = c;
            best_cost = summary.final_cost;
            out.iterations = static_cast<int>(summary.iterations.size());
            out.message = summary.message;
            out.usable = true;
            first = false;
        }
    }
    a = out.usable ? best : Activations{};
    out.achieved = measure_shape(deformer, a);
    out.residual = difference(out.achieved, target);
    out.rest_residual = difference(measure_shape(deformer, Activations{}), target);
    return out;
}

}  // namespace oris::fit
