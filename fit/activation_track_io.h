#pragma once
//! \file Activation track files: what `oris fit --track` writes, per-frame speech contractions.
//!
//! Format (JSON): {"format": "oris-activation-track", "version": 1, "rig": "<rig id>",
//!   "source": "<video>", "fps": 25, "unit": "normalised" | "mm",
//!   "actuators": ["jaw", "orbicularis_oris", ... the 12 speech functions, ids 0-11],
//!   "report": {"frames", "fitted", "skipped", "usable", "iterations", "final_cost", "time_ms",
//!              "max_residual_mm", "out_of_reach_frames"},
//!   "frames": [{"index": 0, "time_s": 0.0, "fitted": true,
//!               "contractions": {"jaw": 0.31, ...},          (named, ids 0-11)
//!               "residual_mm": {"width": 0.01, ...},         (observed dims; null = not observed)
//!               "max_residual_mm": 0.02, "contour": true,
//!               "out_of_reach": [{"dim": "width", "residual_mm": -2.1}]},
//!              {"index": 7, "time_s": 0.28, "fitted": false, "skipped": "invalid frame ..."}]}
//! Skipped frames are kept, in order, with the reason; their contractions are absent.

#include <filesystem>
#include <string>
#include <vector>

#include "fit/fit_track.h"

namespace oris::fit {

//! Writes atomically. \throw oris::InvalidInput for a non-finite value; oris::IoError.
void write_activation_track(const std::filesystem::path& path,
                            const TrackFit& fit,
                            const std::string& rig_id);

struct ActivationFrame {
    int index = 0;
    double time_s = 0;
    bool fitted = false;
    Activations contractions;
};
struct ActivationTrack {
    std::string rig_id, source;
    double fps = 0;
    std::vector<ActivationFrame> frames;
};

//! Reads an activation track. \throw oris::IoError / oris::InvalidInput naming file and field.
ActivationTrack read_activation_track(const std::filesystem::path& path);

}  // namespace oris::fit
