#pragma once
//! \file The shape map of `oris rig calibrate --map`: which example shape is which muscle or
//! combination. Its one reader, apart from the calibration so that the fuzz targets (fuzz/) read
//! it without linking fit, render or media:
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
#include <utility>
#include <vector>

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

//! The actuator ids a match name stands for: one id, or the (_l, _r) pair of a base name.
//! \throw oris::InvalidInput "<where>: '<name>' is not a muscle ..." for an unknown name.
std::vector<int> match_actuators(const std::string& name, const std::string& where);

}  // namespace oris::author
