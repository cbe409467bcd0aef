#include "author/mouth_appearance.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "rig/lip_regions.h"
#include "rig/vocab/errors.h"

namespace oris::author {
namespace {

constexpr std::size_t kOuterPoints = 12;  // iBUG 48-59, the outer lip contour, in order

}  // namespace

MouthAppearance mouth_appearance(int width,
                                 int height,
                                 const std::vector<std::uint8_t>& rgb,
                                 const std::array<glm::dvec2, kMouthPointCount>& mouth_px,
                                 double face_scale_px) {
    if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
        throw InvalidInput("mouth appearance: the picture's size and its pixels disagree");
    if (!(face_scale_px > 0) || !std::isfinite(face_scale_px))
        throw InvalidInput("mouth appearance: the face scale must be positive");
    const std::vector<glm::dvec2> outer(mouth_px.begin(), mouth_px.begin() + static_cast<std::ptrdiff_t>(kOuterPoints));
    std::vector<double> skin;
    std::vector<std::pair<double, double>> lips;  // luminance, chroma of the pixels inside
    skin.reserve(rgb.size() / 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* c = &rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
            const double r = c[0], g = c[1], b = c[2];
            const double lum = 0.299 * r + 0.587 * g + 0.114 * b;
            const double hi = std::max({r, g, b}), lo = std::min({r, g, b});
            if (rig::inside_loop({x + 0.5, y + 0.5}, outer))
                lips.emplace_back(lum, hi > 0 ? (hi - lo) / hi : 0.0);
            else
                skin.push_back(lum);
        }
    MouthAppearance out;
    if (skin.empty() || lips.empty()) return out;
    std::nth_element(skin.begin(), skin.begin() + static_cast<std::ptrdiff_t>(skin.size() / 2), skin.end());
    const double ref = skin[skin.size() / 2];
    double cavity = 0, teeth = 0;
    for (const auto& [lum, chroma] : lips) {
        if (lum < kCavityLuminanceShare * ref)
            cavity += 1;
        else if (lum >= kTeethLuminanceShare * ref && chroma < kTeethChroma)
            teeth += 1;
    }
    const double s2 = face_scale_px * face_scale_px;
    out.cavity = cavity / s2;
    out.teeth = teeth / s2;
    return out;
}

}  // namespace oris::author
