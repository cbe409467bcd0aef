#include "media/plot.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>

#include "media/detail/canvas.h"
#include "rig/vocab/format.h"

namespace oris::media {
namespace {

// A tick spacing of 1, 2 or 5 times a power of ten giving about `target_ticks` ticks.
double nice_step(double range, int target_ticks) {
    const double raw = range / std::max(1, target_ticks);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

// Decimals that show every tick of spacing `step` distinctly.
int tick_decimals(double step) {
    return std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

// A tick's value as text: the tick at zero (reached by adding steps) is "0", never "-0".
std::string tick_label(double v, double step, int decimals) {
    return fixed(std::abs(v) < step * 1e-6 ? 0.0 : v, decimals);
}

void grey(cairo_t* cr, double g) { cairo_set_source_rgb(cr, g, g, g); }

// Plot layout in pixels: the data area, and the strip under it for the phoneme labels.
constexpr double kLeft = 78, kRight = 28, kTop = 66, kBottom = 112;
constexpr double kStrip = 46;  // phoneme label strip under the axis (two rows)
constexpr double kTitlePx = 19, kLegendPx = 14, kTickPx = 13, kPhonePx = 14;

}  // namespace

render::Image plot_lips(const std::vector<double>& times,
                        const std::vector<PlotSeries>& series,
                        const std::vector<PlotLabel>& labels,
                        const std::string& title,
                        int width,
                        int height) {
    detail::Canvas canvas(width, height, 1.0);
    cairo_t* cr = canvas.cr();
    const double left = kLeft, right = width - kRight, top = kTop, bottom = height - kBottom;

    const double t0 = times.empty() ? 0.0 : times.front();
    const double t1 = times.empty() || times.back() <= t0 ? t0 + 1.0 : times.back();
    double lo = 0, hi = 0;
    for (const auto& s : series)
        for (double v : s.values)
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    if (hi - lo < 1e-9) hi = lo + 1;
    const double ystep = nice_step(hi - lo, 6);
    lo = std::floor(lo / ystep + 1e-9) * ystep;
    hi = std::ceil(hi / ystep - 1e-9) * ystep;
    auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * (right - left); };
    auto Y = [&](double v) { return bottom - (v - lo) / (hi - lo) * (bottom - top); };

    // phoneme segments: every other one shaded, from the top of the data down through the label
    // strip, the labels in two alternating rows so that short segments keep theirs legible
    canvas.font(kPhonePx);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const auto& l = labels[i];
        const double xa = std::clamp(X(l.start_s), left, right),
                     xb = std::clamp(X(l.end_s), left, right);
        if (xb <= xa) continue;
        if (i % 2 == 1) {
            cairo_set_source_rgb(cr, 0.955, 0.96, 0.97);
            cairo_rectangle(cr, xa, top, xb - xa, bottom + kStrip - top);
            cairo_fill(cr);
        }
        const bool silence = l.text == "_";
        grey(cr, silence ? 0.62 : 0.15);
        canvas.text((xa + xb) / 2,
                    bottom + 19 + static_cast<double>(i % 2) * 20,
                    silence ? "sil" : l.text,
                    0.5);
    }

    // horizontal grid with the value ticks
    cairo_set_line_width(cr, 1);
    canvas.font(kTickPx);
    const int ydec = tick_decimals(ystep);
    for (double v = lo; v <= hi + ystep * 1e-6; v += ystep) {
        const double y = std::round(Y(v)) + 0.5;
        grey(cr, std::abs(v) < ystep * 1e-6 ? 0.62 : 0.86);
        cairo_move_to(cr, left, y);
        cairo_line_to(cr, right, y);
        cairo_stroke(cr);
        grey(cr, 0.2);
        canvas.text(left - 8, y + 4.5, tick_label(v, ystep, ydec), 1.0);
    }
    // time ticks under the label strip
    const double tstep = nice_step(t1 - t0, 10);
    const int tdec = std::max(1, tick_decimals(tstep));
    const double tick_y = bottom + kStrip;
    for (double t = std::ceil(t0 / tstep - 1e-9) * tstep; t <= t1 + tstep * 1e-6; t += tstep) {
        const double x = std::round(X(t)) + 0.5;
        grey(cr, 0.2);
        cairo_move_to(cr, x, bottom);
        cairo_line_to(cr, x, bottom + 5);
        cairo_move_to(cr, x, tick_y);
        cairo_line_to(cr, x, tick_y + 5);
        cairo_stroke(cr);
        canvas.text(x, tick_y + 20, tick_label(t, tstep, tdec), 0.5);
    }
    // axes: the value axis, the time axis under the data and again under the label strip
    grey(cr, 0.2);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, std::round(left) + 0.5, top);
    cairo_line_to(cr, std::round(left) + 0.5, tick_y);
    cairo_move_to(cr, left, std::round(bottom) + 0.5);
    cairo_line_to(cr, right, std::round(bottom) + 0.5);
    cairo_move_to(cr, left, std::round(tick_y) + 0.5);
    cairo_line_to(cr, right, std::round(tick_y) + 0.5);
    cairo_stroke(cr);
    canvas.font(kLegendPx);
    canvas.text((left + right) / 2, height - 14, "time (s)", 0.5);
    cairo_save(cr);
    cairo_translate(cr, 24, (top + bottom) / 2);
    cairo_rotate(cr, -std::numbers::pi / 2);
    canvas.text(0, 0, "lip dimension (mm)", 0.5);
    cairo_restore(cr);
    grey(cr, 0.45);
    canvas.text(left - 8, bottom + 19, "phones", 1.0);
    grey(cr, 0.05);
    canvas.font(kTitlePx, true);
    canvas.text(left, 32, title);

    // the curves, clipped to the data area, and their legend at the top right
    cairo_save(cr);
    cairo_rectangle(cr, left, top - 2, right - left, bottom - top + 4);
    cairo_clip(cr);
    cairo_set_line_width(cr, 2.2);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (const auto& s : series) {
        cairo_set_source_rgb(cr, s.rgb[0] / 255.0, s.rgb[1] / 255.0, s.rgb[2] / 255.0);
        bool pen_down = false;
        for (std::size_t i = 0; i < times.size() && i < s.values.size(); ++i) {
            if (!std::isfinite(s.values[i])) {
                pen_down = false;
                continue;
            }
            if (pen_down)
                cairo_line_to(cr, X(times[i]), Y(s.values[i]));
            else
                cairo_move_to(cr, X(times[i]), Y(s.values[i]));
            pen_down = true;
        }
        cairo_stroke(cr);
    }
    cairo_restore(cr);
    canvas.font(kLegendPx);
    double lx = right;
    for (auto it = series.rbegin(); it != series.rend(); ++it) {
        lx -= canvas.text_width(it->name);
        grey(cr, 0.15);
        canvas.text(lx, 32, it->name);
        lx -= 30;
        cairo_set_source_rgb(cr, it->rgb[0] / 255.0, it->rgb[1] / 255.0, it->rgb[2] / 255.0);
        cairo_set_line_width(cr, 3);
        cairo_move_to(cr, lx, 27);
        cairo_line_to(cr, lx + 22, 27);
        cairo_stroke(cr);
        lx -= 22;
    }
    return canvas.image();
}

}  // namespace oris::media
