#pragma once
//! \file Mouth crops of chosen frames of a captured clip (the validation report of `oris build`
//! shows, per viseme, the key frames it was pooled from beside the rig's renders).

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "rig/vocab/lip_track.h"

namespace oris::capture {

//! An 8-bit RGB image, rows top to bottom.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  //!< width * height * 3
    //! A mouth crop's mouth points (iBUG 48-67) and the clip's face scale, in the crop's pixels.
    std::array<glm::dvec2, kMouthPointCount> mouth_px{};
    double face_scale_px = 0;
};

//! For each of `frames` (indices of `track`, valid frames), a square crop of the video around
//! its mouth points (their bounding box, widened by half its size each way), scaled to
//! `size` x `size`. Frames that are invalid or beyond the video are left out of the map.
//! \throw oris::IoError when the video cannot be opened.
std::map<int, RgbImage> mouth_crops(const std::filesystem::path& video,
                                    const LipTrack& track,
                                    const std::vector<int>& frames,
                                    int size);

}  // namespace oris::capture
