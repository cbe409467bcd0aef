// The rig at its landmarks, for Ceres (fit/detail/landmark_model.h).

#include "fit/detail/landmark_model.h"

#include <algorithm>
#include <map>
#include <numbers>

#include "rig/place.h"
#include "rig/rig_io.h"
#include "rig/vocab/math.h"

namespace oris::fit::detail {

LandmarkModel build_landmark_model(const rig::Deformer& d, double mouth_weight, double other_weight) {
    const rig::Rig& rig = d.rig();
    const auto& rest = d.rest();
    LandmarkModel m;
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
                L.height = nq.y;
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
            L.weight = (k >= lm68::kMouthFirst && k <= lm68::kMouthLast) ? mouth_weight : other_weight;
            m.lm[static_cast<std::size_t>(k)] = L;
        }
    }
    return m;
}

std::array<double, kThetaCount> identity_parameters(const rig::Rig& rig) {
    std::array<double, kThetaCount> th{};
    for (int i = 0; i < kActuatorCount; ++i) th[static_cast<std::size_t>(i)] = 1.0;
    th[kProtrusion] = 1.0;
    th[kPlateau] = rig.orbicularis.plateau;
    th[kCorner] = rig.jaw.corner_weight;
    th[kNarrowing] = rig.jaw.narrowing_mm;
    th[kTilt] = rig.orbicularis.protrusion_tilt;
    return th;
}

}  // namespace oris::fit::detail
