#pragma once
//! \file `oris demo`: the main job on the bundled samples, as far as the pipeline exists: place
//! the rigs of both bundled faces, render them from three views, pose every actuator alone,
//! and write contact sheets of the muscles and of the starter library's emotions.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rig/measure.h"

namespace oris::produce {

struct DemoFace {
    std::string name;                  //!< "mediapipe", "makehuman"
    std::filesystem::path rig, sheet;  //!< the placed rig; the muscles' contact sheet
    std::size_t outputs = 0;           //!< files written for this face
    //! Each actuator's name with the lips at its full contraction, in actuator order.
    std::vector<std::pair<std::string, rig::LipMeasurement>> lips_at_full_contraction;
    std::vector<std::string> notes;  //!< the rig placement's notes
};

struct DemoReport {
    std::vector<DemoFace> faces;
};

//! Runs the demo on the faces in `samples` into the folder `out` (created), images of `size`
//! pixels square. \throw oris::IoError / oris::InvalidInput naming the file.
DemoReport run_demo(const std::filesystem::path& samples, const std::filesystem::path& out, int size);

}  // namespace oris::produce
