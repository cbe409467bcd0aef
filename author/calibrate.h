#pragma once
//! \file `oris rig calibrate`: a rig's own parameters fitted to example shapes of its face
//! (docs/model.md 6.6). The map file says which example is which muscle or combination:
//!
//!     {"format": "oris-shape-map", "version": 1,
//!      "shapes": {"jawOpen": {"jaw": 1},
//!                 "mouthSmile_L": {"zygomatic_major_l": 1},
//!                 "mouthFunnel": {"orbicularis_oris": 1, "jaw": "free"}}}
//!
//! A number holds that contraction; "free" fits it within the actuator's clamp range; a pair's
//! base name ("risorius") stands for both sides. The shape names are the files' stems in the
//! shapes folder, or a pair's base name (its _L and _R combined).

#include <filesystem>
#include <string>
#include <vector>

#include "author/eval_scans.h"
#include "fit/calibrate.h"
#include "rig/rig_io.h"

namespace oris::author {

//! One map entry: a shape and how it is made.
struct ShapeRecipe {
    std::string shape;
    std::vector<std::pair<int, double>> held;  //!< actuator id, contraction
    std::vector<int> free;
};

//! Reads a map file. \throw oris::IoError for an unreadable file; oris::InvalidInput naming the
//! file and field for a wrong format, an unknown muscle, a value outside the actuator's clamp
//! range on `rig`, or an actuator named twice.
std::vector<ShapeRecipe> read_shape_map(const std::filesystem::path& path, const rig::Rig& rig);

//! The default map for ARKit-named sets (the one the bundled template is calibrated with).
std::vector<ShapeRecipe> arkit_shape_map(const rig::Rig& rig);

struct Calibration {
    rig::Rig rig;  //!< the calibrated rig
    fit::CalibrationResult result;
    std::vector<std::string> shapes;  //!< the examples, in map order
};

//! Calibrates `face`'s rig on the shapes of `set` the map names (pairs combined as needed).
//! \throw oris::InvalidInput naming a map shape that is not in the set.
Calibration calibrate_on_shapes(const rig::RiggedFace& face,
                                const ScanSet& set,
                                const std::vector<ShapeRecipe>& map,
                                const fit::CalibrationOptions& options = {});

}  // namespace oris::author
