#pragma once
// Templated twin of the rig's landmark motion and lip measurement, over plain T (double or
// ceres::Jet) so Ceres can differentiate it automatically. Tested against rig::measure_lips.

#include <array>
#include <cmath>

#include "fit/lip_model.h"
#include "rig/vocab/landmarks68.h"

namespace oris::fit::detail {

template <class T>
struct V3 {
    T x, y, z;
};

template <class T>
V3<T> operator-(const V3<T>& a, const V3<T>& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}

template <class T>
T dot(const V3<T>& a, const glm::dvec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

//! Index into LipModel::points of an iBUG point (48..67).
inline constexpr int mouth_index(int ibug) { return ibug - lm68::kMouthFirst; }

//! Position of mouth landmark `k` (0..19) for speech contractions c[0..11], mm.
template <class T>
V3<T> point(const LipModel& m, int k, const T* c) {
    using std::cos;
    using std::sin;
    const LandmarkBasis& b = m.points[static_cast<std::size_t>(k)];
    V3<T> p{T(b.rest.x + b.offset.x), T(b.rest.y + b.offset.y), T(b.rest.z + b.offset.z)};
    for (int i = 0; i < kParamCount; ++i) {
        const glm::dvec3& d = b.basis[static_cast<std::size_t>(i)];
        if (d.x == 0 && d.y == 0 && d.z == 0) continue;
        p.x += c[i] * d.x;
        p.y += c[i] * d.y;
        p.z += c[i] * d.z;
    }
    if (b.jaw_weight != 0) {
        // Rodrigues rotation of r = p0 - pivot about the unit axis k by phi (docs/model.md 4).
        const T phi = c[0] * (m.jaw_max_rad * b.jaw_weight);
        const T s = sin(phi), co = cos(phi);
        const glm::dvec3 r = b.rest - m.jaw_pivot;
        const glm::dvec3& a = m.jaw_axis;
        const glm::dvec3 kxr = glm::cross(a, r);
        const double kr = glm::dot(a, r);
        const T one_minus = T(1) - co;
        p.x += r.x * (co - T(1)) + kxr.x * s + a.x * kr * one_minus;
        p.y += r.y * (co - T(1)) + kxr.y * s + a.y * kr * one_minus;
        p.z += r.z * (co - T(1)) + kxr.z * s + a.z * kr * one_minus;
    }
    return p;
}

//! The ten lip dimensions, in LipDim order, mm (as rig::measure_lips).
template <class T>
void dimensions(const LipModel& m, const T* c, T* out) {
    using std::sqrt;
    const auto p48 = point(m, mouth_index(lm68::kOuterCornerR), c);
    const auto p54 = point(m, mouth_index(lm68::kOuterCornerL), c);
    const auto p51 = point(m, mouth_index(lm68::kOuterTop), c);
    const auto p57 = point(m, mouth_index(lm68::kOuterBottom), c);
    const auto p62 = point(m, mouth_index(lm68::kInnerTop), c);
    const auto p66 = point(m, mouth_index(lm68::kInnerBottom), c);
    const glm::dvec3 r48 = m.points[mouth_index(lm68::kOuterCornerR)].rest;
    const glm::dvec3 r54 = m.points[mouth_index(lm68::kOuterCornerL)].rest;
    const glm::dvec3 r51 = m.points[mouth_index(lm68::kOuterTop)].rest;
    const glm::dvec3 r57 = m.points[mouth_index(lm68::kOuterBottom)].rest;
    const V3<T> w = p48 - p54;
    out[static_cast<int>(LipDim::Width)] = sqrt(w.x * w.x + w.y * w.y + w.z * w.z);
    out[static_cast<int>(LipDim::Openness)] = dot(p62 - p66, m.y);
    out[static_cast<int>(LipDim::OuterHeight)] = dot(p51 - p57, m.y);
    out[static_cast<int>(LipDim::UpperRaise)] = dot(p51, m.y) - glm::dot(r51, m.y);
    out[static_cast<int>(LipDim::LowerDrop)] = glm::dot(r57, m.y) - dot(p57, m.y);
    out[static_cast<int>(LipDim::CornerRaiseR)] = dot(p48, m.y) - glm::dot(r48, m.y);
    out[static_cast<int>(LipDim::CornerRaiseL)] = dot(p54, m.y) - glm::dot(r54, m.y);
    const T pu = dot(p51, m.z) - glm::dot(r51, m.z);
    const T pl = dot(p57, m.z) - glm::dot(r57, m.z);
    out[static_cast<int>(LipDim::Protrusion)] = T(0.5) * (pu + pl);
    out[static_cast<int>(LipDim::ProtrusionUpper)] = pu;
    out[static_cast<int>(LipDim::ProtrusionLower)] = pl;
}

}  // namespace oris::fit::detail
