#include "media/plot.h"
#include "rig/vocab/format.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace oris::media {
namespace {

constexpr int kGlyphW = 5, kGlyphH = 7, kAdvance = 6;

struct Glyph {
    char c;
    const char* rows;  // 7 rows of 5 pixels, '1' = ink
};

// A 5x7 font, drawn for this plot (lower case, digits and a little punctuation).
// clang-format off
constexpr Glyph kFont[] = {
    {'a', "00000" "00000" "01110" "00001" "01111" "10001" "01111"},
    {'b', "10000" "10000" "10110" "11001" "10001" "10001" "11110"},
    {'c', "00000" "00000" "01110" "10000" "10000" "10001" "01110"},
    {'d', "00001" "00001" "01101" "10011" "10001" "10001" "01111"},
    {'e', "00000" "00000" "01110" "10001" "11111" "10000" "01110"},
    {'f', "00110" "01001" "01000" "11100" "01000" "01000" "01000"},
    {'g', "00000" "01111" "10001" "10001" "01111" "00001" "01110"},
    {'h', "10000" "10000" "10110" "11001" "10001" "10001" "10001"},
    {'i', "00100" "00000" "01100" "00100" "00100" "00100" "01110"},
    {'j', "00010" "00000" "00110" "00010" "00010" "10010" "01100"},
    {'k', "10000" "10000" "10010" "10100" "11000" "10100" "10010"},
    {'l', "01100" "00100" "00100" "00100" "00100" "00100" "01110"},
    {'m', "00000" "00000" "11010" "10101" "10101" "10001" "10001"},
    {'n', "00000" "00000" "10110" "11001" "10001" "10001" "10001"},
    {'o', "00000" "00000" "01110" "10001" "10001" "10001" "01110"},
    {'p', "00000" "00000" "11110" "10001" "11110" "10000" "10000"},
    {'q', "00000" "00000" "01101" "10011" "01111" "00001" "00001"},
    {'r', "00000" "00000" "10110" "11001" "10000" "10000" "10000"},
    {'s', "00000" "00000" "01110" "10000" "01110" "00001" "11110"},
    {'t', "01000" "01000" "11100" "01000" "01000" "01001" "00110"},
    {'u', "00000" "00000" "10001" "10001" "10001" "10011" "01101"},
    {'v', "00000" "00000" "10001" "10001" "10001" "01010" "00100"},
    {'w', "00000" "00000" "10001" "10001" "10101" "10101" "01010"},
    {'x', "00000" "00000" "10001" "01010" "00100" "01010" "10001"},
    {'y', "00000" "00000" "10001" "10001" "01111" "00001" "01110"},
    {'z', "00000" "00000" "11111" "00010" "00100" "01000" "11111"},
    {'0', "01110" "10001" "10011" "10101" "11001" "10001" "01110"},
    {'1', "00100" "01100" "00100" "00100" "00100" "00100" "01110"},
    {'2', "01110" "10001" "00001" "00010" "00100" "01000" "11111"},
    {'3', "11111" "00010" "00100" "00010" "00001" "10001" "01110"},
    {'4', "00010" "00110" "01010" "10010" "11111" "00010" "00010"},
    {'5', "11111" "10000" "11110" "00001" "00001" "10001" "01110"},
    {'6', "00110" "01000" "10000" "11110" "10001" "10001" "01110"},
    {'7', "11111" "00001" "00010" "00100" "01000" "01000" "01000"},
    {'8', "01110" "10001" "10001" "01110" "10001" "10001" "01110"},
    {'9', "01110" "10001" "10001" "01111" "00001" "00010" "01100"},
    {'.', "00000" "00000" "00000" "00000" "00000" "01100" "01100"},
    {'-', "00000" "00000" "00000" "11111" "00000" "00000" "00000"},
    {'_', "00000" "00000" "00000" "00000" "00000" "00000" "11111"},
    {':', "00000" "01100" "01100" "00000" "01100" "01100" "00000"},
    {'(', "00010" "00100" "01000" "01000" "01000" "00100" "00010"},
    {')', "01000" "00100" "00010" "00010" "00010" "00100" "01000"},
    {'/', "00000" "00001" "00010" "00100" "01000" "10000" "00000"},
    {',', "00000" "00000" "00000" "00000" "01100" "00100" "01000"},
    {'#', "01010" "11111" "01010" "01010" "01010" "11111" "01010"},
};
// clang-format on

const Glyph* glyph(char c) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const auto& g : kFont)
        if (g.c == c) return &g;
    return nullptr;
}

void put(render::Image& img, int x, int y, const unsigned char rgb[3]) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    auto* p = &img.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                        static_cast<std::size_t>(x)) *
                       3];
    p[0] = rgb[0];
    p[1] = rgb[1];
    p[2] = rgb[2];
}

void fill_rect(render::Image& img, int x0, int y0, int x1, int y1, const unsigned char rgb[3]) {
    for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y)
        for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) put(img, x, y, rgb);
}

// Bresenham, `thick` pixels square pen.
void line(
    render::Image& img, int x0, int y0, int x1, int y1, const unsigned char rgb[3], int thick = 1) {
    const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    while (true) {
        fill_rect(
            img, x0 - thick / 2, y0 - thick / 2, x0 + (thick - 1) / 2, y0 + (thick - 1) / 2, rgb);
        if (x0 == x1 && y0 == y1) break;
        const int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

double nice_step(double range, int target_ticks) {
    const double raw = range / std::max(1, target_ticks);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

}  // namespace

int text_width(const std::string& text, int scale) {
    return text.empty() ? 0 : (static_cast<int>(text.size()) * kAdvance - 1) * scale;
}

void draw_text(render::Image& img,
               int x,
               int y,
               const std::string& text,
               const unsigned char rgb[3],
               int scale) {
    for (char c : text) {
        if (const Glyph* g = glyph(c))
            for (int r = 0; r < kGlyphH; ++r)
                for (int col = 0; col < kGlyphW; ++col)
                    if (g->rows[r * kGlyphW + col] == '1')
                        fill_rect(img,
                                  x + col * scale,
                                  y + r * scale,
                                  x + (col + 1) * scale - 1,
                                  y + (r + 1) * scale - 1,
                                  rgb);
        x += kAdvance * scale;
    }
}

render::Image plot_lips(const std::vector<double>& times,
                        const std::vector<PlotSeries>& series,
                        const std::vector<PlotLabel>& labels,
                        const std::string& title,
                        int width,
                        int height) {
    render::Image img;
    img.width = width;
    img.height = height;
    img.rgb.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3, 255);
    const unsigned char black[3] = {20, 20, 20}, grey[3] = {200, 200, 200},
                        light[3] = {235, 235, 235}, label_rgb[3] = {60, 60, 60};
    const int left = 70, right = width - 20, top = 50, bottom = height - 90;
    const double t0 = times.empty() ? 0.0 : times.front();
    const double t1 = times.empty() || times.back() <= t0 ? t0 + 1.0 : times.back();
    double lo = 0, hi = 1;
    bool any = false;
    for (const auto& s : series)
        for (double v : s.values) {
            if (!std::isfinite(v)) continue;
            lo = any ? std::min(lo, v) : v;
            hi = any ? std::max(hi, v) : v;
            any = true;
        }
    lo = std::min(lo, 0.0);
    if (hi - lo < 1e-9) hi = lo + 1;
    const double ystep = nice_step(hi - lo, 6);
    lo = std::floor(lo / ystep) * ystep;
    hi = std::ceil(hi / ystep) * ystep;
    auto X = [&](double t) {
        return left + static_cast<int>(std::lround((t - t0) / (t1 - t0) * (right - left)));
    };
    auto Y = [&](double v) {
        return bottom - static_cast<int>(std::lround((v - lo) / (hi - lo) * (bottom - top)));
    };

    // phoneme segments: light boundaries, labels in two alternating rows under the axis
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const auto& l = labels[i];
        const int xa = X(l.start_s), xb = X(l.end_s);
        line(img, xa, top, xa, bottom, light);
        const int xc = (xa + xb) / 2 - text_width(l.text, 2) / 2;
        draw_text(img, xc, bottom + 8 + static_cast<int>(i % 2) * 18, l.text, label_rgb, 2);
    }
    // grid and axes
    for (double v = lo; v <= hi + 1e-9; v += ystep) {
        line(img, left, Y(v), right, Y(v), v == 0 ? grey : light);
        const std::string s = fixed(v, ystep < 1 ? 1 : 0);
        draw_text(img, left - 8 - text_width(s), Y(v) - 3, s, black);
    }
    const double tstep = nice_step(t1 - t0, 10);
    for (double t = std::ceil(t0 / tstep) * tstep; t <= t1 + 1e-9; t += tstep) {
        line(img, X(t), bottom, X(t), bottom + 4, black);
        const std::string s = fixed(t, tstep < 0.1 ? 2 : 1);
        draw_text(img, X(t) - text_width(s) / 2, bottom + 50, s, black);
    }
    line(img, left, top, left, bottom, black);
    line(img, left, bottom, right, bottom, black);
    draw_text(img, (left + right) / 2 - text_width("time s") / 2, bottom + 66, "time s", black);
    draw_text(img, left, 12, title, black, 2);
    // the curves and their legend
    int lx = right;
    for (auto it = series.rbegin(); it != series.rend(); ++it) {
        lx -= text_width(it->name) + 40;
        fill_rect(img, lx, 20, lx + 20, 23, it->rgb);
        draw_text(img, lx + 26, 18, it->name, black);
        for (std::size_t i = 1; i < times.size() && i < it->values.size(); ++i) {
            if (!std::isfinite(it->values[i - 1]) || !std::isfinite(it->values[i])) continue;
            line(img,
                 X(times[i - 1]),
                 Y(it->values[i - 1]),
                 X(times[i]),
                 Y(it->values[i]),
                 it->rgb,
                 2);
        }
    }
    return img;
}

}  // namespace oris::media
