// Painted lips by chroma key, and lip protrusion from a profile view (see chroma.h).

#include "capture/detail/chroma.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace oris::capture::detail {
namespace {

// Painted rows of one column, as [first, last] runs.
struct Run {
    int first, last;
};

std::vector<Run> column_runs(const cv::Mat& mask, int x) {
    std::vector<Run> runs;
    int start = -1;
    for (int y = 0; y < mask.rows; ++y) {
        const bool on = mask.at<std::uint8_t>(y, x) != 0;
        if (on && start < 0) start = y;
        if (!on && start >= 0) {
            runs.push_back({start, y - 1});
            start = -1;
        }
    }
    if (start >= 0) runs.push_back({start, mask.rows - 1});
    return runs;
}

// Top and bottom paint edges of a column, and the edges of the widest gap between them (both
// at the middle of the paint when there is no gap). Pixel edges: a pixel spans [y - 0.5, y + 0.5].
struct ColumnEdges {
    bool any = false;
    double top = 0, bottom = 0, gap_top = 0, gap_bottom = 0;
};

ColumnEdges column_edges(const cv::Mat& mask, int x) {
    ColumnEdges e;
    if (x < 0 || x >= mask.cols) return e;
    const auto runs = column_runs(mask, x);
    if (runs.empty()) return e;
    e.any = true;
    e.top = runs.front().first - 0.5;
    e.bottom = runs.back().last + 0.5;
    int best = -1, best_len = 0;
    for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
        const int len = runs[i + 1].first - runs[i].last - 1;
        if (len > best_len) {
            best_len = len;
            best = static_cast<int>(i);
        }
    }
    if (best >= 0) {
        e.gap_top = runs[static_cast<std::size_t>(best)].last + 0.5;
        e.gap_bottom = runs[static_cast<std::size_t>(best) + 1].first - 0.5;
    } else {
        e.gap_top = e.gap_bottom = 0.5 * (e.top + e.bottom);
    }
    return e;
}

// Keeps the components of the paint that belong to the lips: the largest and any at least a
// fifth of its area (the lower lip is a separate component when the mouth is open).
cv::Mat lip_components(const cv::Mat& mask) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    int largest = 0;
    for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
    cv::Mat out = cv::Mat::zeros(mask.size(), CV_8U);
    if (largest < 4) return out;
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 0);
    for (int i = 1; i < n; ++i) keep[static_cast<std::size_t>(i)] = stats.at<int>(i, cv::CC_STAT_AREA) * 5 >= largest;
    for (int y = 0; y < mask.rows; ++y)
        for (int x = 0; x < mask.cols; ++x)
            if (keep[static_cast<std::size_t>(labels.at<int>(y, x))]) out.at<std::uint8_t>(y, x) = 255;
    return out;
}

double row_mean_of_column(const cv::Mat& mask, int x) {
    double sum = 0;
    int count = 0;
    for (int y = 0; y < mask.rows; ++y)
        if (mask.at<std::uint8_t>(y, x)) {
            sum += y;
            ++count;
        }
    return count ? sum / count : 0.0;
}

}  // namespace

cv::Mat lip_mask(const cv::Mat& bgr, const ChromaKey& key) {
    constexpr double kMinSaturation = 0.3, kMinValue = 0.12;
    auto hue_of = [](double r, double g, double b, double& sat, double& val) {
        const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
        val = mx;
        sat = mx > 0 ? (mx - mn) / mx : 0.0;
        if (mx - mn <= 0) return 0.0;
        double h = 0;
        if (mx == r) h = 60.0 * (g - b) / (mx - mn);
        else if (mx == g) h = 120.0 + 60.0 * (b - r) / (mx - mn);
        else h = 240.0 + 60.0 * (r - g) / (mx - mn);
        return h < 0 ? h + 360.0 : h;
    };
    double ks = 0, kv = 0;
    const double key_hue = hue_of(key.rgb[0] / 255.0, key.rgb[1] / 255.0, key.rgb[2] / 255.0, ks, kv);
    // A lookup over 5-bit-per-channel colours would lose the edge precision; the per-pixel
    // arithmetic is a few ns.
    cv::Mat mask(bgr.size(), CV_8U);
    for (int y = 0; y < bgr.rows; ++y) {
        const auto* row = bgr.ptr<cv::Vec3b>(y);
        auto* out = mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < bgr.cols; ++x) {
            double sat = 0, val = 0;
            const double h = hue_of(row[x][2] / 255.0, row[x][1] / 255.0, row[x][0] / 255.0, sat, val);
            double dh = std::abs(h - key_hue);
            dh = std::min(dh, 360.0 - dh);
            out[x] = sat >= kMinSaturation && val >= kMinValue && dh <= key.hue_tolerance_deg ? 255 : 0;
        }
    }
    return mask;
}

std::optional<std::array<glm::dvec2, 20>> painted_mouth(const cv::Mat& bgr, const ChromaKey& key) {
    const cv::Mat mask = lip_components(lip_mask(bgr, key));
    int x_min = mask.cols, x_max = -1;
    for (int y = 0; y < mask.rows; ++y) {
        const auto* row = mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < mask.cols; ++x)
            if (row[x]) {
                x_min = std::min(x_min, x);
                x_max = std::max(x_max, x);
            }
    }
    if (x_max < 0 || x_max - x_min < 4) return std::nullopt;
    const double left = x_min - 0.5, right = x_max + 0.5;
    const double w = right - left, xc = 0.5 * (left + right);
    auto col = [&](double x) { return column_edges(mask, static_cast<int>(std::floor(x))); };
    const auto mid = col(xc);
    if (!mid.any) return std::nullopt;
    std::array<glm::dvec2, 20> m{};
    auto at = [&](int landmark) -> glm::dvec2& { return m[static_cast<std::size_t>(landmark - 48)]; };
    at(48) = {left, row_mean_of_column(mask, x_min)};
    at(54) = {right, row_mean_of_column(mask, x_max)};
    at(60) = at(48);
    at(64) = at(54);
    const std::array<std::pair<int, double>, 5> top{{{49, -w / 3}, {50, -w / 6}, {51, 0}, {52, w / 6}, {53, w / 3}}};
    const std::array<std::pair<int, double>, 5> bottom{{{59, -w / 3}, {58, -w / 6}, {57, 0}, {56, w / 6}, {55, w / 3}}};
    for (const auto& [id, dx] : top) {
        const auto e = col(xc + dx);
        at(id) = {xc + dx, e.any ? e.top : mid.top};
    }
    for (const auto& [id, dx] : bottom) {
        const auto e = col(xc + dx);
        at(id) = {xc + dx, e.any ? e.bottom : mid.bottom};
    }
    const std::array<std::pair<int, double>, 3> inner_top{{{61, -w / 4}, {62, 0}, {63, w / 4}}};
    const std::array<std::pair<int, double>, 3> inner_bottom{{{67, -w / 4}, {66, 0}, {65, w / 4}}};
    for (const auto& [id, dx] : inner_top) {
        const auto e = id == 62 ? mid : col(xc + dx);
        at(id) = {xc + dx, e.any ? e.gap_top : mid.gap_top};
    }
    for (const auto& [id, dx] : inner_bottom) {
        const auto e = id == 66 ? mid : col(xc + dx);
        at(id) = {xc + dx, e.any ? e.gap_bottom : mid.gap_bottom};
    }
    return m;
}

namespace {

// Frontmost edge (pixels) of a set of rows of a mask, looking toward `facing`; NaN when empty.
double front_of_rows(const cv::Mat& mask, int y0, int y1, int facing) {
    double best = std::nan("");
    for (int y = std::max(0, y0); y <= std::min(mask.rows - 1, y1); ++y) {
        const auto* row = mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < mask.cols; ++x) {
            if (!row[x]) continue;
            const double edge = facing > 0 ? x + 0.5 : x - 0.5;
            if (std::isnan(best) || (facing > 0 ? edge > best : edge < best)) best = edge;
        }
    }
    return best;
}

// Foreground against the plain background: the median colour of the image border is the
// background; pixels farther than a fixed distance from it are the head.
cv::Mat silhouette(const cv::Mat& bgr) {
    std::vector<int> c[3];
    auto take = [&](int y, int x) {
        const auto& p = bgr.at<cv::Vec3b>(y, x);
        for (int k = 0; k < 3; ++k) c[k].push_back(p[k]);
    };
    for (int x = 0; x < bgr.cols; ++x) {
        take(0, x);
        take(bgr.rows - 1, x);
    }
    for (int y = 0; y < bgr.rows; ++y) {
        take(y, 0);
        take(y, bgr.cols - 1);
    }
    int bg[3];
    for (int k = 0; k < 3; ++k) {
        std::nth_element(c[k].begin(), c[k].begin() + static_cast<long>(c[k].size() / 2), c[k].end());
        bg[k] = c[k][c[k].size() / 2];
    }
    constexpr int kBackgroundDistance = 40;  // sum of channel differences, 8-bit
    cv::Mat mask(bgr.size(), CV_8U);
    for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x) {
            const auto& p = bgr.at<cv::Vec3b>(y, x);
            const int d = std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]);
            mask.at<std::uint8_t>(y, x) = d > kBackgroundDistance ? 255 : 0;
        }
    return mask;
}

double centroid_x(const cv::Mat& mask) {
    const cv::Moments mo = cv::moments(mask, true);
    return mo.m00 > 0 ? mo.m10 / mo.m00 : 0.5 * mask.cols;
}

}  // namespace

std::optional<ProfileLips> profile_lips(const cv::Mat& bgr, const std::optional<ChromaKey>& key) {
    const cv::Mat head = silhouette(bgr);
    if (cv::countNonZero(head) == 0) return std::nullopt;
    ProfileLips out;
    if (key) {
        // The vermilion borders on the midline (P51, P57) are where the paint begins and ends
        // along the front edge of the silhouette: the first and last rows whose frontmost head
        // pixel (one pixel in, clear of the edge) is painted.
        const cv::Mat paint = lip_mask(bgr, *key);
        if (cv::countNonZero(paint) == 0) return std::nullopt;
        out.facing = centroid_x(paint) >= centroid_x(head) ? 1 : -1;
        int first = -1;
        double first_x = 0, last_x = 0;
        for (int y = 0; y < head.rows; ++y) {
            const double f = front_of_rows(head, y, y, out.facing);
            if (std::isnan(f)) continue;
            const int xi = static_cast<int>(std::lround(f - out.facing * 0.5)) - out.facing;
            if (xi < 0 || xi >= paint.cols || !paint.at<std::uint8_t>(y, xi)) continue;
            if (first < 0) {
                first = y;
                first_x = f;
            }
            last_x = f;
        }
        if (first < 0) return std::nullopt;
        out.upper_front_px = first_x;
        out.lower_front_px = last_x;
    } else {
        // The silhouette's front edge per row; the nose tip is the frontmost point overall.
        const double cx = centroid_x(head);
        const double whole_front_r = front_of_rows(head, 0, head.rows - 1, 1);
        const double whole_front_l = front_of_rows(head, 0, head.rows - 1, -1);
        out.facing = (whole_front_r - cx) >= (cx - whole_front_l) ? 1 : -1;
        std::vector<double> front(static_cast<std::size_t>(head.rows), std::nan(""));
        for (int y = 0; y < head.rows; ++y) front[static_cast<std::size_t>(y)] = out.facing * front_of_rows(head, y, y, out.facing);
        int nose = -1;
        for (int y = 0; y < head.rows; ++y)
            if (!std::isnan(front[static_cast<std::size_t>(y)]) && (nose < 0 || front[static_cast<std::size_t>(y)] > front[static_cast<std::size_t>(nose)])) nose = y;
        // Below the nose: subnasale (a minimum), upper lip (a maximum), stomion (a minimum),
        // lower lip (a maximum); a turn counts once the edge has moved back by kTurnPx.
        constexpr double kTurnPx = 1.0;
        std::vector<int> maxima;
        bool descending = true;
        int extreme = nose;
        for (int y = nose + 1; y < head.rows && maxima.size() < 2; ++y) {
            const double f = front[static_cast<std::size_t>(y)];
            if (std::isnan(f)) break;
            const double fe = front[static_cast<std::size_t>(extreme)];
            if (descending) {
                if (f < fe) extreme = y;
                else if (f > fe + kTurnPx) { descending = false; extreme = y; }
            } else {
                if (f > fe) extreme = y;
                else if (f < fe - kTurnPx) { maxima.push_back(extreme); descending = true; extreme = y; }
            }
        }
        if (maxima.size() < 2) return std::nullopt;
        out.upper_front_px = out.facing * front[static_cast<std::size_t>(maxima[0])];
        out.lower_front_px = out.facing * front[static_cast<std::size_t>(maxima[1])];
    }
    if (std::isnan(out.upper_front_px) || std::isnan(out.lower_front_px)) return std::nullopt;
    return out;
}

}  // namespace oris::capture::detail
