#include "rig/measure.h"

#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"

namespace oris::rig {

LipDimensions measure_lips(const Rig& rig,
                           const std::vector<glm::dvec3>& posed,
                           const std::vector<glm::dvec3>& rest) {
    auto at = [&](const std::vector<glm::dvec3>& pts, int point) {
        const int v = rig.landmarks[point];
        if (v < 0 || static_cast<std::size_t>(v) >= pts.size())
            throw InvalidInput("landmark " + std::to_string(point) + ": vertex " + std::to_string(v) +
                               " is outside the mesh of " + std::to_string(pts.size()) + " vertices");
        return pts[static_cast<std::size_t>(v)];
    };
    const glm::dvec3 y = rig.frame.y, z = rig.frame.z;
    using namespace lm68;
    const glm::dvec3 p48 = at(posed, kOuterCornerR), p54 = at(posed, kOuterCornerL);
    const glm::dvec3 p51 = at(posed, kOuterTop), p57 = at(posed, kOuterBottom);
    const glm::dvec3 r48 = at(rest, kOuterCornerR), r54 = at(rest, kOuterCornerL);
    const glm::dvec3 r51 = at(rest, kOuterTop), r57 = at(rest, kOuterBottom);
    LipDimensions d;
    d[LipDim::Width] = glm::length(p48 - p54);
    d[LipDim::Openness] = glm::dot(at(posed, kInnerTop) - at(posed, kInnerBottom), y);
    d[LipDim::OuterHeight] = glm::dot(p51 - p57, y);
    d[LipDim::UpperRaise] = glm::dot(p51 - r51, y);
    d[LipDim::LowerDrop] = -glm::dot(p57 - r57, y);
    d[LipDim::CornerRaiseR] = glm::dot(p48 - r48, y);
    d[LipDim::CornerRaiseL] = glm::dot(p54 - r54, y);
    d[LipDim::Protrusion] = glm::dot(0.5 * (p51 + p57) - 0.5 * (r51 + r57), z);
    d[LipDim::ProtrusionUpper] = glm::dot(p51 - r51, z);
    d[LipDim::ProtrusionLower] = glm::dot(p57 - r57, z);
    return d;
}

BrowDimensions measure_brows(const Rig& rig,
                             const std::vector<glm::dvec3>& posed,
                             const std::vector<glm::dvec3>& rest) {
    auto has = [&](int point) {
        const int v = rig.landmarks[point];
        if (v < 0) return false;
        if (static_cast<std::size_t>(v) >= posed.size() || static_cast<std::size_t>(v) >= rest.size())
            throw InvalidInput("landmark " + std::to_string(point) + ": vertex " + std::to_string(v) +
                               " is outside the mesh of " + std::to_string(posed.size()) + " vertices");
        return true;
    };
    auto at = [&](const std::vector<glm::dvec3>& pts, int point) {
        return pts[static_cast<std::size_t>(rig.landmarks[point])];
    };
    const glm::dvec3 y = rig.frame.y;
    BrowDimensions d;
    auto raise = [&](BrowDim dim, int point) {
        if (has(point)) d[dim] = glm::dot(at(posed, point) - at(rest, point), y);
    };
    raise(BrowDim::InnerRaiseR, lm68::kBrowInnerR);
    raise(BrowDim::InnerRaiseL, lm68::kBrowInnerL);
    raise(BrowDim::OuterRaiseR, lm68::kBrowOuterR);
    raise(BrowDim::OuterRaiseL, lm68::kBrowOuterL);
    if (has(lm68::kBrowInnerR) && has(lm68::kBrowInnerL))
        d[BrowDim::Squeeze] = glm::length(at(rest, lm68::kBrowInnerR) - at(rest, lm68::kBrowInnerL)) -
                              glm::length(at(posed, lm68::kBrowInnerR) - at(posed, lm68::kBrowInnerL));
    raise(BrowDim::NoseRaiseR, lm68::kNoseWingR);
    raise(BrowDim::NoseRaiseL, lm68::kNoseWingL);
    return d;
}

LipMeasurement measure_lips_full(const Rig& rig,
                                 const std::vector<glm::dvec3>& posed,
                                 const std::vector<glm::dvec3>& rest) {
    LipMeasurement m;
    m.mm = measure_lips(rig, posed, rest);
    const LipDimensions neutral = measure_lips(rig, rest, rest);
    m.normalised = normalise(m.mm, neutral, rig.face_scale_mm);
    return m;
}

}  // namespace oris::rig
