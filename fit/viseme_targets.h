#pragma once
//! \file Viseme target files, written by `oris capture VIDEO --transcript T` and read by
//! `oris fit --targets`: per phone label, the pooled lip dimensions of its key postures.
//!
//! Format (JSON): {"format": "oris-viseme-targets", "version": 1, "source": "<video>",
//!   "phone_set": "arpabet" | "dectalk" | ..., "face_scale_mm": <s of the captured face> | null,
//!   "targets": {"<phone label>": {"mm": {<dims>}, "normalised": {<dims>},
//!                                 "spread_mm": {<dims>}, "samples": n, "frames": [i, ...]}, ...}}
//! Dimension objects are keyed by the names of rig/vocab/lip_dimensions.h; null = not observed.
//!
//! Optional, for pooling (`oris pool`, fit/viseme_pool.h): "sources": [{"clip": ..., "talker": ...,
//! "face_scale_mm": ...}], and per target "observations": [{"clip": ..., "frame": i, "mm": {...},
//! "normalised": {...}}] (every key posture pooled), "spread_normalised": {<dims>} and
//! "outliers": ["clip@frame", ...].

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rig/vocab/lip_dimensions.h"

namespace oris::fit {

//! One key posture that went into a target: its clip, frame and lip dimensions.
struct TargetObservation {
    std::string clip;
    int frame = 0;
    LipDimensions mm, normalised;  //!< normalised by the clip's own neutral and face scale
};

//! One clip whose key postures a targets file holds.
struct TargetSource {
    std::string clip;
    std::string talker;  //!< "" = not known
    std::optional<double> face_scale_mm;
};

struct VisemeTarget {
    std::string label;  //!< phone label in the file's phone set
    LipDimensions mm, normalised, spread_mm;
    int samples = 0;
    std::vector<int> frames;
    std::vector<TargetObservation> observations;  //!< empty in files that do not keep them
    LipDimensions spread_normalised;              //!< written by the pool; not observed otherwise
    std::vector<std::string> outliers;            //!< "clip@frame" of outlying observations
};

struct VisemeTargets {
    int version = 1;
    std::string source;
    std::string phone_set;
    std::optional<double> face_scale_mm;
    std::vector<VisemeTarget> targets;  //!< in file order
    std::vector<TargetSource> sources;  //!< empty in files that do not list them
};

//! Reads and checks a targets file: unknown dimension names, non-numbers, NaN, a negative width
//! or spread, negative sample counts are errors naming the file and field
//! (`targets.json: targets.aa.mm.widht: unknown lip dimension`).
//! \throw oris::IoError (unreadable, bad JSON) / oris::InvalidInput
VisemeTargets read_viseme_targets(const std::filesystem::path& path);

//! Writes atomically (for tests and tools). \throw oris::InvalidInput for a non-finite value;
//! oris::IoError.
void write_viseme_targets(const std::filesystem::path& path, const VisemeTargets& targets);

}  // namespace oris::fit
