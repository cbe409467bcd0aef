#include "media/confusion.h"

#include <algorithm>
#include <cmath>

#include "media/detail/canvas.h"
#include "rig/vocab/format.h"

namespace oris::media {
namespace {
constexpr double kMarginLeft = 120, kMarginTop = 110, kMarginRight = 24, kMarginBottom = 24;
constexpr double kLabelPx = 15, kCellPx = 15, kTitlePx = 18;
}  // namespace

render::Image confusion_matrix_image(const std::vector<std::string>& labels,
                                     const std::vector<std::vector<double>>& rates,
                                     const std::string& title,
                                     int cell_px) {
    const int n = static_cast<int>(labels.size());
    const int width = static_cast<int>(kMarginLeft + kMarginRight) + n * cell_px;
    const int height = static_cast<int>(kMarginTop + kMarginBottom) + n * cell_px;
    detail::Canvas canvas(width, height, 1.0);
    cairo_t* cr = canvas.cr();
    cairo_set_source_rgb(cr, 0, 0, 0);
    canvas.font(kTitlePx, true);
    canvas.text(12, 30, title);
    canvas.font(kLabelPx);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    canvas.text(kMarginLeft + n * cell_px / 2.0, 58, "response", 0.5);
    canvas.text(12, kMarginTop - 12, "presented");
    for (int i = 0; i < n; ++i) {
        const auto& label = labels[static_cast<std::size_t>(i)];
        cairo_set_source_rgb(cr, 0, 0, 0);
        canvas.text(kMarginLeft + (i + 0.5) * cell_px, kMarginTop - 12, label, 0.5);
        canvas.text(kMarginLeft - 10, kMarginTop + (i + 0.5) * cell_px + 5, label, 1.0);
        for (int j = 0; j < n; ++j) {
            const double r = std::clamp(rates[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], 0.0, 1.0);
            const double x = kMarginLeft + j * cell_px, y = kMarginTop + i * cell_px;
            const double g = 1.0 - 0.85 * r;  // darker = more answers
            cairo_set_source_rgb(cr, g, g, i == j ? 1.0 - 0.5 * r : g);
            cairo_rectangle(cr, x, y, cell_px, cell_px);
            cairo_fill_preserve(cr);
            cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
            cairo_set_line_width(cr, 1);
            cairo_stroke(cr);
            if (r > 0) {
                const double ink = r > 0.55 ? 1.0 : 0.0;
                cairo_set_source_rgb(cr, ink, ink, ink);
                canvas.font(kCellPx, i == j);
                canvas.text(x + cell_px / 2.0, y + cell_px / 2.0 + 5, fixed(100 * r, 0), 0.5);
                canvas.font(kLabelPx);
            }
        }
    }
    return canvas.image();
}

}  // namespace oris::media
