#include "capture/lip_geometry.h"

#include <algorithm>
#include <cmath>

namespace oris::capture {
namespace {

double foreshortening(double angle_rad) {
    return std::cos(std::clamp(angle_rad, -kMaxCorrectedAngleRad, kMaxCorrectedAngleRad));
}

}  // namespace

double face_scale_px(const Points68& p, double yaw_rad) {
    return glm::length(p[45] - p[36]) / foreshortening(yaw_rad);
}

Points68 to_head_frame(const Points68& p, double yaw_rad, double pitch_rad, double reference_scale_px) {
    const glm::dvec2 origin = 0.25 * (p[36] + p[39] + p[42] + p[45]);
    const glm::dvec2 axis = p[45] - p[36];
    const double len = glm::length(axis);
    const glm::dvec2 ex = axis / len;
    const glm::dvec2 ey_down{-ex.y, ex.x};  // image y points down
    const double cy = foreshortening(yaw_rad), cp = foreshortening(pitch_rad);
    const double k = reference_scale_px / (len / cy);  // to the reference face scale
    Points68 out{};
    for (std::size_t i = 0; i < p.size(); ++i) {
        const glm::dvec2 d = p[i] - origin;
        out[i] = {k * glm::dot(d, ex) / cy, -k * glm::dot(d, ey_down) / cp};
    }
    return out;
}

LipDimensions lip_dimensions(const Points68& h, const Points68& n) {
    LipDimensions d;
    d[LipDim::Width] = glm::length(h[48] - h[54]);
    d[LipDim::Openness] = h[62].y - h[66].y;
    d[LipDim::OuterHeight] = h[51].y - h[57].y;
    d[LipDim::UpperRaise] = h[51].y - n[51].y;
    d[LipDim::LowerDrop] = -(h[57].y - n[57].y);
    d[LipDim::CornerRaiseR] = h[48].y - n[48].y;
    d[LipDim::CornerRaiseL] = h[54].y - n[54].y;
    return d;
}

}  // namespace oris::capture
