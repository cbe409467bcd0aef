#pragma once
// The rig at its 68 landmarks, over every actuator and the rig's own parameters, templated on T
// (double or ceres::Jet) so Ceres differentiates it: calibration (fit/calibrate.cpp) solves the
// parameters, fit_shape (fit/fit_shape.cpp) the contractions at the rig's own parameters
// (identity_parameters). Mirrors rig::Deformer at the landmark vertices (docs/model.md 3, 4, 5).

#include <array>
#include <cmath>

#include <glm/glm.hpp>

#include "rig/deform.h"
#include "rig/vocab/landmarks68.h"
#include "rig/vocab/muscles.h"

namespace oris::fit::detail {

// Parameter block layout: the 26 gain scales, then protrusion scale, plateau, corner weight,
// narrowing (mm), protrusion tilt.
inline constexpr int kProtrusion = kActuatorCount, kPlateau = kActuatorCount + 1, kCorner = kActuatorCount + 2,
              kNarrowing = kActuatorCount + 3, kTilt = kActuatorCount + 4, kThetaCount = kActuatorCount + 5;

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
    double height = 0;  // q_y / b, the protrusion tilt's factor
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

struct LandmarkModel {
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
            const T prot = c[kOrbicularisOrisId] * th[kProtrusion] * T(protrusion_mm) * w *
                           (T(1) + th[kTilt] * T(L.height));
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

//! Every one of the 26 contractions pulled toward 0 with `weight` per unit (a Ceres cost).
struct RegulariserCost {
    double weight;
    template <class T>
    bool operator()(const T* c, T* r) const {
        for (int i = 0; i < kActuatorCount; ++i) r[i] = T(weight) * c[i];
        return true;
    }
};

//! The landmark model of a deformer's rig; landmarks on the mouth (48-67) weigh `mouth_weight`
//! per mm, the others `other_weight`.
LandmarkModel build_landmark_model(const rig::Deformer& d, double mouth_weight, double other_weight);

//! The parameters that pose the rig as it is: scales 1, its own plateau, corner weight, narrowing,
//! tilt.
std::array<double, kThetaCount> identity_parameters(const rig::Rig& rig);

}  // namespace oris::fit::detail
