#pragma once
//! \file Lip track files: JSON (everything; what `oris fit --track` reads) and TSV (a header row,
//! then one row a frame: time_s, valid (0/1), confidence, then each dimension in mm, for
//! spreadsheets and plotting). The format is chosen by the extension.
//!
//! JSON: {"format": "oris-lip-track", "version": 1, "source": ..., "profile": ...|null, "fps",
//!        "width", "height", "mm_per_px", "scale_source", "face_scale_px",
//!        "neutral_mm": {"width": ..., ...}, "neutral_method": "first-frames"|"closed",
//!        "lip_refinement": "off"|"inner,corners"|..., "lip_closure": "off"|"on: N of M valid
//!        frames closed" (all three optional),
//!        "frames": [{"index", "time_s", "valid", "confidence",
//!                    "mouth_px": [[x, y] x 20] | null, "head_pose": {"rotation", "translation_mm",
//!                    "yaw_deg", "pitch_deg", "roll_deg"} | null,
//!                    "px": {...}, "mm": {...}, "normalised": {...}}]}
//! Dimension objects name the dimensions of rig/vocab/lip_dimensions.h; a dimension that was not
//! observed is null (protrusion without a profile view).

#include <filesystem>

#include "rig/vocab/lip_track.h"

namespace oris {

//! Writes atomically; `.json` or `.tsv`. \throw oris::InvalidInput for another extension or a
//! non-finite value; oris::IoError when the file cannot be written.
void write_lip_track(const std::filesystem::path& path, const LipTrack& track);

//! Reads a JSON track. \throw oris::IoError / oris::InvalidInput naming the file and field.
LipTrack read_lip_track(const std::filesystem::path& path);

}  // namespace oris
