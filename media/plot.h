#pragma once
//! \file Lip trajectory plot for `oris animate --plot` (like Edge & Maddock's Figure 8): lip
//! dimensions over time, with the phoneme labels under the time axis, a title, a legend and
//! axes with ticks. Drawn with Cairo (private to oris_media).

#include <string>
#include <vector>

#include "render/render.h"

namespace oris::media {

struct PlotSeries {
    std::string name;  //!< legend text, e.g. "width"
    unsigned char rgb[3];
    std::vector<double> values;  //!< one per time, in mm; NaN leaves a gap
};

struct PlotLabel {
    double start_s, end_s;
    std::string text;  //!< a DECtalk code; "_" (silence) is drawn as a grey "sil"
};

//! Draws the series over `times` (seconds), one phoneme label per segment under the time axis,
//! into a width x height RGB image.
render::Image plot_lips(const std::vector<double>& times,
                        const std::vector<PlotSeries>& series,
                        const std::vector<PlotLabel>& labels,
                        const std::string& title,
                        int width = 1280,
                        int height = 520);

}  // namespace oris::media
