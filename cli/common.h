#pragma once
// Shared pieces of the oris front end: options every command has, parsing of contraction lists,
// rendering a posed face. Only the front end prints or picks files.

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "media/face_image.h"
#include "rig/deform.h"
#include "rig/rig_io.h"

namespace oris::cli {

//! What a command reports: printed as JSON on stdout with --json, else as text lines.
struct Report {
    nlohmann::ordered_json summary = nlohmann::ordered_json::object();
    std::vector<std::string> lines;
    //! Exit code of a command that ran but whose result is a failure (oris validate: 3).
    int exit_code = 0;
};

//! Parses "name=value,name=value" into contractions; checks each name and range against the rig.
//! \throw oris::InvalidInput naming the entry ("--set: 'zygomatic_majr' is not a muscle ...").
Activations parse_set(const std::string& spec, const rig::Rig& rig);

//! Lip dimensions as JSON: {"width_mm": ..., ...} and normalised {"width": ...}.
nlohmann::ordered_json lip_json(const rig::Rig& rig,
                        const std::vector<glm::dvec3>& posed,
                        const std::vector<glm::dvec3>& rest);

//! A DECtalk code given to --viseme ("" = rest). \throw oris::InvalidInput naming the option.
int parse_viseme(const std::string& code);

//! The folder with the bundled samples: $ORIS_SAMPLES, else the source tree's samples/.
std::filesystem::path samples_dir();

}  // namespace oris::cli
