#pragma once
// Ceres cost functors of the fit (private: Ceres stays out of the public headers). Each is a
// templated functor with a static create(); tests check every one with ceres::GradientChecker.

#include <ceres/ceres.h>

#include <algorithm>
#include <array>

#include "fit/detail/lip_eval.h"
#include "fit/lip_model.h"

namespace oris::fit::detail {

//! Weighted dimension residuals: w_d * (dim_d(c) - target_d); w_d = 0 for unobserved dims.
struct DimensionCost {
    const LipModel* model;
    std::array<double, kLipDimCount> target{};
    std::array<double, kLipDimCount> weight{};

    template <class T>
    bool operator()(const T* c, T* r) const {
        T d[kLipDimCount];
        dimensions(*model, c, d);
        for (int i = 0; i < kLipDimCount; ++i)
            r[i] = weight[static_cast<std::size_t>(i)] == 0
                       ? T(0)
                       : weight[static_cast<std::size_t>(i)] *
                             (d[i] - target[static_cast<std::size_t>(i)]);
        return true;
    }
    static ceres::CostFunction* create(const LipModel& m,
                                       const std::array<double, kLipDimCount>& target,
                                       const std::array<double, kLipDimCount>& weight) {
        return new ceres::AutoDiffCostFunction<DimensionCost, kLipDimCount, kParamCount>(
            new DimensionCost{&m, target, weight});
    }
};

//! Interpenetration: w * soft_min(0, openness(c)), mm, with soft_min(0, h) =
//! (h - sqrt(h^2 + e^2)) / 2 + e / 2: ~h below -e, ~0 above +e, smooth at 0 (a kink there made
//! Levenberg-Marquardt crawl when a target asks for closed lips the rig cannot close further).
inline constexpr double kInterpenetrationSoftMm = 0.05;

struct InterpenetrationCost {
    const LipModel* model;
    double weight;

    template <class T>
    bool operator()(const T* c, T* r) const {
        using std::sqrt;
        const auto top = point(*model, mouth_index(lm68::kInnerTop), c);
        const auto bottom = point(*model, mouth_index(lm68::kInnerBottom), c);
        const T h = dot(top - bottom, model->y);
        constexpr double e = kInterpenetrationSoftMm;
        r[0] = weight * (T(0.5) * (h - sqrt(h * h + T(e * e))) + T(0.5 * e));
        return true;
    }
    static ceres::CostFunction* create(const LipModel& m, double weight) {
        return new ceres::AutoDiffCostFunction<InterpenetrationCost, 1, kParamCount>(
            new InterpenetrationCost{&m, weight});
    }
};

inline constexpr int kPairCount = (kParamCount - kFirstLinearId) / 2;  // 5 L/R speech pairs

//! Symmetry prior: w * (c_L - c_R) for each speech pair (ids 2/3, ..., 10/11). Linear, so its
//! Jacobian is written out (constant).
class SymmetryCost : public ceres::SizedCostFunction<kPairCount, kParamCount> {
public:
    explicit SymmetryCost(double weight) : weight_(weight) {}
    bool Evaluate(double const* const* p, double* r, double** J) const override {
        const double* c = p[0];
        for (int k = 0; k < kPairCount; ++k)
            r[k] = weight_ * (c[kFirstLinearId + 2 * k] - c[kFirstLinearId + 2 * k + 1]);
        if (J && J[0]) {
            std::fill(J[0], J[0] + kPairCount * kParamCount, 0.0);
            for (int k = 0; k < kPairCount; ++k) {
                J[0][k * kParamCount + kFirstLinearId + 2 * k] = weight_;
                J[0][k * kParamCount + kFirstLinearId + 2 * k + 1] = -weight_;
            }
        }
        return true;
    }
    static ceres::CostFunction* create(double weight) { return new SymmetryCost(weight); }

private:
    double weight_;
};

//! w * (c - anchor): the regulariser (anchor 0, every contraction pulled gently to rest) and
//! temporal smoothness (anchor = a neighbouring frame's contractions, held while this frame is
//! solved). Linear, Jacobian w * I.
class AnchorCost : public ceres::SizedCostFunction<kParamCount, kParamCount> {
public:
    AnchorCost(double weight, const std::array<double, kParamCount>& anchor)
        : weight_(weight), anchor_(anchor) {}
    bool Evaluate(double const* const* p, double* r, double** J) const override {
        for (int i = 0; i < kParamCount; ++i)
            r[i] = weight_ * (p[0][i] - anchor_[static_cast<std::size_t>(i)]);
        if (J && J[0]) {
            std::fill(J[0], J[0] + kParamCount * kParamCount, 0.0);
            for (int i = 0; i < kParamCount; ++i) J[0][i * kParamCount + i] = weight_;
        }
        return true;
    }
    static ceres::CostFunction* create(double weight,
                                       const std::array<double, kParamCount>& anchor = {}) {
        return new AnchorCost(weight, anchor);
    }

private:
    double weight_;
    std::array<double, kParamCount> anchor_;
};

inline constexpr int kContourResiduals = 2 * kMouthPointCount;

//! Lip contour: the centred in-plane change of shape of the 20 mouth points from rest,
//! w * ((P_k(c) - mean P(c)) - (P_k0 - mean P0) - target_k), per x and y.
struct ContourCost {
    const LipModel* model;
    std::array<glm::dvec2, kMouthPointCount> target{};
    double weight;
    std::array<glm::dvec2, kMouthPointCount> rest_centred{};  // filled by create()

    template <class T>
    bool operator()(const T* c, T* r) const {
        T px[kMouthPointCount], py[kMouthPointCount];
        T mx(0), my(0);
        for (int k = 0; k < kMouthPointCount; ++k) {
            const auto p = point(*model, k, c);
            px[k] = dot(p, model->x);
            py[k] = dot(p, model->y);
            mx += px[k];
            my += py[k];
        }
        mx /= double(kMouthPointCount);
        my /= double(kMouthPointCount);
        for (int k = 0; k < kMouthPointCount; ++k) {
            const auto& rc = rest_centred[static_cast<std::size_t>(k)];
            const auto& t = target[static_cast<std::size_t>(k)];
            r[2 * k] = weight * (px[k] - mx - rc.x - t.x);
            r[2 * k + 1] = weight * (py[k] - my - rc.y - t.y);
        }
        return true;
    }
    static std::array<glm::dvec2, kMouthPointCount> centred_rest(const LipModel& m) {
        std::array<glm::dvec2, kMouthPointCount> out{};
        glm::dvec2 mean(0.0);
        for (int k = 0; k < kMouthPointCount; ++k) {
            const auto& p = m.points[static_cast<std::size_t>(k)].rest;
            out[static_cast<std::size_t>(k)] = {glm::dot(p, m.x), glm::dot(p, m.y)};
            mean += out[static_cast<std::size_t>(k)];
        }
        mean /= double(kMouthPointCount);
        for (auto& p : out) p -= mean;
        return out;
    }
    static ceres::CostFunction* create(const LipModel& m,
                                       const std::array<glm::dvec2, kMouthPointCount>& target,
                                       double weight) {
        auto* f = new ContourCost{&m, target, weight, centred_rest(m)};
        return new ceres::AutoDiffCostFunction<ContourCost, kContourResiduals, kParamCount>(f);
    }
};

}  // namespace oris::fit::detail
