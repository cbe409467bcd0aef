#include "rig/deform.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rig/eyelids.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"
#include "rig/vocab/math.h"

namespace oris::rig {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

// sin and cos by their Taylor series to degree 13/12: exact to 1e-13 for |x| <= 0.8 rad (the jaw
// never turns more than 45 degrees), and several times faster than libm's in the per-vertex loop.
inline void sincos_small(double x, double& s, double& c) {
    const double x2 = x * x;
    s = x * (1 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800 + x2 * (1.0 / 6227020800.0)))))));
    c = 1 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600.0))))));
}

}  // namespace

glm::dvec3 linear_muscle_displacement(const LinearMuscle& m, const glm::dvec3& p0, double lower, bool skin,
                                      const Frame& frame) {
    if (!skin) return glm::dvec3(0.0);
    // Trimming G: a muscle of one lip does not reach the other (weights ramp at the corners).
    const double g = m.lip_side == LipSide::Both ? 1.0 : m.lip_side == LipSide::Lower ? lower : 1.0 - lower;
    if (g <= 0) return glm::dvec3(0.0);
    const glm::dvec3 axis = m.insertion - m.attachment;
    const glm::dvec3 b = p0 - m.attachment;
    const double D = glm::length(b);
    if (D <= 0 || D >= m.falloff_finish_mm) return glm::dvec3(0.0);
    // Depth limit of the skin mask: nothing behind the attachment by more than half the reach
    // (the back of the head sits inside a long cone).
    if (glm::dot(b, frame.z) < -0.5 * m.falloff_finish_mm) return glm::dvec3(0.0);
    const double cos_a = std::clamp(glm::dot(axis, b) / (glm::length(axis) * D), -1.0, 1.0);
    const double alpha = std::acos(cos_a);
    const double omega = m.zone_deg * std::numbers::pi / 180;
    if (alpha >= omega) return glm::dvec3(0.0);
    const double A = std::cos(alpha / omega * kHalfPi);
    const double rs = m.falloff_start_mm, rf = m.falloff_finish_mm;
    const double R = D <= rs ? std::cos((1 - D / rs) * kHalfPi) : std::cos((D - rs) / (rf - rs) * kHalfPi);
    return (m.gain_mm * A * R * g / D) * (-b);
}

glm::dvec3 sphincter_displacement(const Sphincter& oo, const Frame& frame, const glm::dvec3& p0) {
    const glm::dvec3 d = p0 - oo.centre;
    const glm::dvec3 q(glm::dot(d, frame.x), glm::dot(d, frame.y), glm::dot(d, frame.z));
    const glm::dvec3 n = q / oo.semi_axes;
    const double rho2 = glm::dot(n, n);
    if (rho2 >= 1) return glm::dvec3(0.0);
    // w = (1 - rho^2)^2, C1 at the edge; with a plateau rho_p, full inside rho_p and a smoothstep
    // down to 0 at the edge (docs/model.md 3). Either way largest at the centre, 0 on the surface.
    const double w = oo.plateau > 0 ? smoothstep(1.0, oo.plateau, std::sqrt(rho2)) : (1 - rho2) * (1 - rho2);
    const double r = std::sqrt(q.x * q.x + q.y * q.y);
    const double S = smoothstep(oo.shield_mm, 1.2 * oo.shield_mm, r);  // shield: 0 for r <= b
    const glm::dvec3 draw = -oo.draw_gain * w * S * (q.x * frame.x + q.y * frame.y);
    const glm::dvec3 pucker = oo.protrusion_mm * w * (1 + oo.protrusion_tilt * q.y / oo.semi_axes.y) * frame.z;
    return draw + pucker;
}

double rest_mouth_half_width(const Rig& rig, const std::vector<glm::dvec3>& rest) {
    const int a = rig.landmarks[lm68::kOuterCornerR], b = rig.landmarks[lm68::kOuterCornerL];
    if (a < 0 || b < 0 || static_cast<std::size_t>(std::max(a, b)) >= rest.size()) return 0;
    return 0.5 * glm::length(rest[static_cast<std::size_t>(b)] - rest[static_cast<std::size_t>(a)]);
}

glm::dvec3 jaw_narrowing_displacement(const Jaw& jaw, const Frame& fr, double half, const glm::dvec3& p0) {
    if (!(jaw.narrowing_mm > 0) || !(half > 0)) return glm::dvec3(0.0);
    const glm::dvec3 q = p0 - fr.origin;
    const double x = glm::dot(q, fr.x), y = glm::dot(q, fr.y);
    const double R = jaw.narrowing_radius_mm;
    const double ax = std::abs(x);
    // Full at the corners, falling linearly to 0 at the midline (the lips compress evenly), and
    // smoothly to 0 within R beyond the corners and above or below the mouth line.
    const double across = ax <= half ? ax / half : 1.0 - smoothstep(half, half + R, ax);
    const double along = 1.0 - smoothstep(0.0, R, std::abs(y));
    const double w = across * along;
    if (w <= 0) return glm::dvec3(0.0);
    return (-jaw.narrowing_mm * w * (x < 0 ? -1.0 : 1.0)) * fr.x;
}

Deformer::Deformer(const Rig& rig, const Mesh& rest) : rig_(&rig), rest_(rest.positions) {
    const std::size_t n = rest_.size();
    if (rig.labels.lower.size() != n)
        throw InvalidInput(rest.source + ": mesh has " + std::to_string(n) + " vertices, the rig " +
                           std::to_string(rig.labels.lower.size()));
    basis_.resize(kActuatorCount);
    auto add = [&](int id, auto&& field) {
        auto& B = basis_[static_cast<std::size_t>(id)];
        for (std::size_t v = 0; v < n; ++v) {
            const glm::dvec3 d = field(v);
            if (d.x != 0 || d.y != 0 || d.z != 0) {
                B.vertex.push_back(static_cast<int>(v));
                B.displacement.push_back(d);
            }
        }
    };
    // The jaw's linear part, its narrowing field (docs/model.md 4); the eyes do not move.
    const double half = rest_mouth_half_width(rig, rest_);
    add(kJawId, [&](std::size_t v) {
        return rig.labels.region[v] == 3 ? glm::dvec3(0.0)
                                         : jaw_narrowing_displacement(rig.jaw, rig.frame, half, rest_[v]);
    });
    add(kOrbicularisOrisId, [&](std::size_t v) {
        return rig.labels.excluded[v] ? glm::dvec3(0.0) : sphincter_displacement(rig.orbicularis, rig.frame, rest_[v]);
    });
    // The linear muscles leave the upper lid margin to the lid's own channel (docs/model.md 6.7).
    const std::vector<double> hold = upper_lid_hold(rig, rest_);
    for (int id = kFirstLinearId; id < kActuatorCount; ++id) {
        const auto& m = rig.linear[static_cast<std::size_t>(id - kFirstLinearId)];
        add(id, [&](std::size_t v) {
            return hold[v] * linear_muscle_displacement(m, rest_[v], rig.labels.lower[v], !rig.labels.excluded[v], rig.frame);
        });
    }
    jaw_axis_ = glm::normalize(rig.jaw.axis);
}

Activations Deformer::clamped(const Activations& a) const {
    Activations out;
    for (int i = 0; i < kActuatorCount; ++i) {
        const auto r = rig_->clamp(i);
        const double c = a[i];
        out[i] = std::isnan(c) ? r[0] : std::clamp(c, r[0], r[1]);
    }
    return out;
}

glm::dvec3 Deformer::jaw_displacement(const glm::dvec3& p0, double w, double c) const {
    const double phi = c * rig_->jaw.max_angle_deg * std::numbers::pi / 180 * w;
    double s, co;
    sincos_small(phi, s, co);
    // Rodrigues: rotate r = p0 - pivot about the unit axis k by phi.
    const glm::dvec3& k = jaw_axis_;
    const glm::dvec3 r = p0 - rig_->jaw.pivot;
    const glm::dvec3 rot = r * co + glm::cross(k, r) * s + k * (glm::dot(k, r) * (1 - co));
    return rot - r;
}

void Deformer::pose(const Activations& in, std::vector<glm::dvec3>& out) const {
    const Activations a = clamped(in);
    out = rest_;
    for (int id = 0; id < kActuatorCount; ++id) {  // the jaw's narrowing is linear too
        const double c = a[id];
        if (c == 0) continue;
        const auto& B = basis_[static_cast<std::size_t>(id)];
        const std::size_t m = B.vertex.size();
        const int* vi = B.vertex.data();
        const glm::dvec3* d = B.displacement.data();
        glm::dvec3* o = out.data();
        for (std::size_t k = 0; k < m; ++k) o[vi[k]] += c * d[k];
    }
    const double cj = a[kJawId];
    if (cj != 0) {
        const auto& wv = rig_->jaw.weight_vertices;
        const auto& ww = rig_->jaw.weight_values;
        for (std::size_t k = 0; k < wv.size(); ++k) {
            const auto v = static_cast<std::size_t>(wv[k]);
            out[v] += jaw_displacement(rest_[v], ww[k], cj);
        }
    }
}

std::vector<glm::dvec3> Deformer::pose(const Activations& a) const {
    std::vector<glm::dvec3> out;
    pose(a, out);
    return out;
}

}  // namespace oris::rig
