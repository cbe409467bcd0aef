#pragma once
// Lip trajectory plot for `oris animate --plot` (like Edge & Maddock's Figure 8): width and
// openness over time, with the phoneme labels under the time axis. Drawn into an RGB image with
// a small built-in rasteriser and 5x7 bitmap font; no plotting library needed.

#include <string>
#include <vector>

#include "render/render.h"

namespace oris::media {

struct PlotSeries {
    std::string name;  //!< legend text, e.g. "width mm"
    unsigned char rgb[3];
    std::vector<double> values;  //!< one per time
};

struct PlotLabel {
    double start_s, end_s;
    std::string text;
};

//! Draws the series over `times` (seconds), labels under the axis.
render::Image plot_lips(const std::vector<double>& times,
                        const std::vector<PlotSeries>& series,
                        const std::vector<PlotLabel>& labels,
                        const std::string& title,
                        int width = 1280,
                        int height = 520);

//! Draws text (a-z, A-Z as lower case, 0-9, . - _ : ( ) / space) with its top-left at (x, y),
//! each font pixel `scale` pixels wide.
void draw_text(render::Image& img,
               int x,
               int y,
               const std::string& text,
               const unsigned char rgb[3],
               int scale = 1);
//! Width in pixels of text drawn at `scale`.
int text_width(const std::string& text, int scale = 1);

}  // namespace oris::media
