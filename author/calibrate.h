#pragma once
//! \file `oris rig calibrate`: a rig's own parameters fitted to example shapes of its face
//! (docs/model.md 6.6), named by a shape map (author/shape_map.h).

#include <filesystem>
#include <string>
#include <vector>

#include "author/eval_scans.h"
#include "author/shape_map.h"
#include "fit/calibrate.h"
#include "rig/rig_io.h"

namespace oris::author {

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
