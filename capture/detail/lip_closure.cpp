// Lip closure from the picture between the inner lips (see lip_closure.h).

#include "capture/detail/lip_closure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "capture/detail/median.h"

namespace oris::capture::detail {
namespace {

constexpr double kStepPx = 0.25;        // sampling step along a pair's segment
constexpr double kRoiMarginFrac = 0.15;  // the region around the outer contour, face scales
constexpr double kBlurFrac = 0.008;      // Gaussian sigma, face scales (as lip refinement's)
constexpr double kMinBlurPx = 0.5;
constexpr std::array<std::array<int, 2>, 3> kPairs{{{61, 67}, {62, 66}, {63, 65}}};

double bilinear(const cv::Mat& m, glm::dvec2 q) {
    const double x = std::clamp(q.x, 0.0, m.cols - 1.0), y = std::clamp(q.y, 0.0, m.rows - 1.0);
    const int x0 = std::min(static_cast<int>(x), std::max(m.cols - 2, 0));
    const int y0 = std::min(static_cast<int>(y), std::max(m.rows - 2, 0));
    const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
    const double fx = x - x0, fy = y - y0;
    auto at = [&](int yy, int xx) { return static_cast<double>(m.at<float>(yy, xx)); };
    return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x1)) + fy * ((1 - fx) * at(y1, x0) + fx * at(y1, x1));
}

std::vector<cv::Point> loop(const ClosurePoints& p, int first, int last, cv::Point2d origin) {
    std::vector<cv::Point> out;
    for (int i = first; i <= last; ++i) {
        const auto& q = p[static_cast<std::size_t>(i)];
        out.emplace_back(static_cast<int>(std::lround(q.x - origin.x)), static_cast<int>(std::lround(q.y - origin.y)));
    }
    return out;
}

}  // namespace

ClosureEvidence lip_closure(const cv::Mat& bgr, const ClosurePoints& p, double s) {
    ClosureEvidence e;
    if (bgr.empty() || bgr.type() != CV_8UC3 || !(s > 0) || !std::isfinite(s)) return e;
    double gap = 0;
    for (const auto& [u, l] : kPairs)
        gap = std::max(gap, glm::length(p[static_cast<std::size_t>(u)] - p[static_cast<std::size_t>(l)]));
    e.gap = gap / s;

    // The region around the mouth, in whole pixels, inside the picture.
    double x0 = p[48].x, x1 = p[48].x, y0 = p[48].y, y1 = p[48].y;
    for (int i = 48; i < 68; ++i) {
        const auto& q = p[static_cast<std::size_t>(i)];
        x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    }
    const double m = kRoiMarginFrac * s;
    const cv::Rect roi(static_cast<int>(std::floor(x0 - m)), static_cast<int>(std::floor(y0 - m)),
                       static_cast<int>(std::ceil(x1 - x0 + 2 * m)) + 1, static_cast<int>(std::ceil(y1 - y0 + 2 * m)) + 1);
    if ((roi & cv::Rect(0, 0, bgr.cols, bgr.rows)) != roi || roi.width < 4 || roi.height < 4) return e;

    // Luminance and R - G of the region, lightly blurred (MPEG's blocks and noise).
    cv::Mat f, lum, red;
    bgr(roi).convertTo(f, CV_32FC3);
    const double sigma = std::max(kMinBlurPx, kBlurFrac * s);
    cv::GaussianBlur(f, f, cv::Size(0, 0), sigma);
    std::array<cv::Mat, 3> ch;
    cv::split(f, ch.data());
    lum = 0.114f * ch[0] + 0.587f * ch[1] + 0.299f * ch[2];
    red = ch[2] - ch[1];

    // References: the skin's luminance (outside the outer contour) and the lips' R - G (between
    // the outer and the inner contour).
    const cv::Point2d origin(roi.x, roi.y);
    cv::Mat outer = cv::Mat::zeros(roi.size(), CV_8U), inner = cv::Mat::zeros(roi.size(), CV_8U);
    cv::fillPoly(outer, std::vector<std::vector<cv::Point>>{loop(p, 48, 59, origin)}, cv::Scalar(255));
    cv::fillPoly(inner, std::vector<std::vector<cv::Point>>{loop(p, 60, 67, origin)}, cv::Scalar(255));
    std::vector<double> skin, lips;
    for (int y = 0; y < roi.height; ++y)
        for (int x = 0; x < roi.width; ++x) {
            if (!outer.at<std::uint8_t>(y, x)) skin.push_back(lum.at<float>(y, x));
            else if (!inner.at<std::uint8_t>(y, x)) lips.push_back(red.at<float>(y, x));
        }
    if (skin.empty() || lips.empty()) return e;
    const double skin_lum = median(std::move(skin)), lip_red = median(std::move(lips));
    if (!(skin_lum > 0) || !(lip_red > 0)) return e;  // no red lips to compare with: not measured

    // Across the midline: the least redness and luminance along each pair's segment.
    double least_red = std::numeric_limits<double>::infinity(), least_lum = least_red;
    const double margin = kClosureMargin * s;
    const glm::dvec2 o(origin.x, origin.y);
    const glm::dvec2 axis = p[54] - p[48];
    const glm::dvec2 across = glm::length(axis) > 0 ? glm::dvec2(-axis.y, axis.x) / glm::length(axis) : glm::dvec2(0, 1);
    for (const auto& [u, l] : kPairs) {
        const glm::dvec2 a = p[static_cast<std::size_t>(u)] - o, b = p[static_cast<std::size_t>(l)] - o;
        // Downward across the mouth (image y down); a pair that crossed is measured the same way.
        glm::dvec2 dir = b - a;
        const double len = glm::length(dir);
        dir = len > 1e-9 ? dir / len : (across.y < 0 ? -across : across);
        if (glm::dot(dir, across.y < 0 ? -across : across) < 0) dir = -dir;
        const glm::dvec2 mid = 0.5 * (a + b);
        const double half = 0.5 * len + margin;
        for (double t = -half; t <= half + 1e-9; t += kStepPx) {
            const glm::dvec2 q = mid + t * dir;
            least_red = std::min(least_red, bilinear(red, q));
            least_lum = std::min(least_lum, bilinear(lum, q));
        }
    }
    e.measured = true;
    e.redness_share = least_red / lip_red;
    e.luminance_share = least_lum / skin_lum;
    e.closed = e.gap <= kClosureMaxGap && e.redness_share >= kClosureMinRednessShare &&
               e.luminance_share >= kClosureMinLuminanceShare;
    return e;
}

void close_inner_lips(ClosurePoints& p) {
    for (const auto& [u, l] : kPairs) {
        const glm::dvec2 mid = 0.5 * (p[static_cast<std::size_t>(u)] + p[static_cast<std::size_t>(l)]);
        p[static_cast<std::size_t>(u)] = mid;
        p[static_cast<std::size_t>(l)] = mid;
    }
}

std::array<double, 3> closed_lip_offsets(const std::vector<const ClosurePoints*>& closed) {
    std::array<double, 3> out{0, 0, 0};
    if (static_cast<int>(closed.size()) < kClosureMinFramesForOffset) return out;
    for (std::size_t k = 0; k < kPairs.size(); ++k) {
        std::vector<double> g;
        for (const auto* p : closed) {
            const double s = glm::length((*p)[45] - (*p)[36]);
            if (s > 0) g.push_back(glm::length((*p)[static_cast<std::size_t>(kPairs[k][0])] - (*p)[static_cast<std::size_t>(kPairs[k][1])]) / s);
        }
        if (!g.empty()) out[k] = median(std::move(g));
    }
    return out;
}

void remove_closed_lip_offset(ClosurePoints& p, const std::array<double, 3>& offsets) {
    const double s = glm::length(p[45] - p[36]);
    for (std::size_t k = 0; k < kPairs.size(); ++k) {
        auto& u = p[static_cast<std::size_t>(kPairs[k][0])];
        auto& l = p[static_cast<std::size_t>(kPairs[k][1])];
        const glm::dvec2 d = l - u;
        const double len = glm::length(d);
        const double cut = offsets[k] * s;
        if (len <= cut || len <= 0) {
            const glm::dvec2 mid = 0.5 * (u + l);
            u = mid;
            l = mid;
        } else {
            const glm::dvec2 step = (0.5 * cut / len) * d;
            u += step;
            l -= step;
        }
    }
}

}  // namespace oris::capture::detail
