#pragma once
//! \file The One Euro filter (Casiez, Roussel, Vogel, CHI 2012): a first-order low-pass whose
//! cut-off rises with speed, so a still mouth is smoothed and a fast closure is not. Applied
//! forward and backward and averaged (`smooth_series`), its lag cancels: captured offline, the
//! whole clip is known.

#include <vector>

namespace oris::capture {

struct OneEuroParams {
    double min_cutoff_hz = 4.0;   //!< cut-off at rest (> 0)
    double beta = 20.0;           //!< cut-off increase, Hz per unit/s of speed (>= 0)
    double derivative_cutoff_hz = 4.0;  //!< cut-off of the speed estimate (> 0)
};

//! Filters one evenly sampled series (rate_hz > 0) forward, backward, and averages the two.
//! An empty or one-sample series is returned unchanged.
std::vector<double> smooth_series(const std::vector<double>& x, double rate_hz, const OneEuroParams& p);

}  // namespace oris::capture
