#pragma once
//! \file A confusion matrix as an image (`oris eval identify`, like the paper's Figure 3): rows
//! the presented class, columns the response, each cell shaded by its rate and labelled in
//! percent. Drawn with Cairo (private to oris_media).

#include <string>
#include <vector>

#include "render/render.h"

namespace oris::media {

//! `rates[i][j]`: share of class i's stimuli answered j (0..1). \pre square, labels.size() rows.
render::Image confusion_matrix_image(const std::vector<std::string>& labels,
                                     const std::vector<std::vector<double>>& rates,
                                     const std::string& title,
                                     int cell_px = 72);

}  // namespace oris::media
