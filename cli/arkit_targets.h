#pragma once
// The named morph targets of the commands that write a .glb or ARKit curves (`oris export`,
// `oris animate|say|sync`): the library's (dectalk, oculus) and, for arkit and all, the ARKit
// shapes made by author/arkit.h from the ICT scans, with the options that choose the scans.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "author/arkit.h"
#include "cli/common.h"
#include "library/morph_targets.h"

namespace oris::cli {

struct ArkitArgs {
    std::string rig, shapes;  //!< default: samples/ict/rig.json, samples/ict/shapes
    double tolerance_mm = author::kArkitToleranceMm;
    double relative_tolerance = author::kArkitRelativeTolerance;
};
void add_arkit_options(CLI::App* cmd, ArkitArgs& a);

//! The ARKit shapes of `face` (author::make_arkit_shapes from the chosen scans).
author::ArkitShapes arkit_shapes(const rig::RiggedFace& face, const ArkitArgs& a);

struct NamedTargets {
    std::vector<library::MorphEntry> entries;  //!< dectalk, oculus, then the ARKit shapes made
    std::optional<author::ArkitShapes> arkit;  //!< set for arkit and all
};
NamedTargets named_targets(library::NameSet set,
                           const library::VisemeLibrary& lib,
                           const rig::RiggedFace& face,
                           const ArkitArgs& a);

//! The report's lines and summary["arkit"] for a set of ARKit shapes: the names made, and each
//! left-out name with its reason; with `curves`, that the ARKit curves write those names as 0.
void report_arkit(const author::ArkitShapes& shapes, Report& report, bool curves = false);

}  // namespace oris::cli
