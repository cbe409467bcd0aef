#pragma once
// Shared pieces of the oris front end: the report every command fills, parsing of contraction
// lists and viseme codes, report JSON of lips and contractions. Only the front end prints.

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "media/face_image.h"
#include "rig/deform.h"
#include "rig/eyelids.h"
#include "rig/mouth_parts.h"
#include "rig/measure.h"
#include "rig/rig_io.h"
#include "rig/vocab/utf8.h"

namespace oris::cli {

//! What a command reports: printed as JSON on stdout with --json, else as text lines.
struct Report {
    nlohmann::ordered_json summary = nlohmann::ordered_json::object();
    std::vector<std::string> lines;
    //! Exit code of a command that ran but whose result is a failure (oris validate: 3).
    int exit_code = 0;
};

//! The eyelid and cheek channels and the tongue postures a --set may name beside the muscles.
struct Channels {
    rig::EyeActivations eyes{};
    rig::TongueActivations tongue{};
};

//! Parses "name=value,name=value" into contractions; checks each name and range against the rig.
//! With `channels`, the eye channels (blink_l ...) and tongue postures (tongue_tip_up ...) are
//! names too and go there.
//! \throw oris::InvalidInput naming the entry ("--set: 'zygomatic_majr' is not a muscle ...").
Activations parse_set(const std::string& spec, const rig::Rig& rig, Channels* channels = nullptr);

//! Lip dimensions in mm as JSON: {"width_mm": ..., ...}.
nlohmann::ordered_json lip_mm_json(const LipDimensions& mm);

//! A lip measurement as JSON: {"mm": {"width_mm": ...}, "normalised": {"width": ...},
//! "face_scale_mm": ...}.
nlohmann::ordered_json lip_json(const rig::LipMeasurement& lips, double face_scale_mm);

//! The non-zero contractions as JSON: {"jaw": 0.4, ...}, in actuator order.
nlohmann::ordered_json contractions_json(const Activations& a);

//! A DECtalk code given to --viseme ("" = rest). \throw oris::InvalidInput naming the option.
int parse_viseme(const std::string& code);

//! The subcommand group `name` of `app` (e.g. `oris eval`, `oris rig`), made on first use, so
//! several cmd_*.cpp files can each add their subcommands to one group.
CLI::App& subcommand_group(CLI::App& app, const std::string& name, const std::string& description);

//! The check of a text option whose value goes on into outputs (--id, --text, --talker): UTF-8, what
//! a JSON output and the speech tools can hold. A usage error (exit 2) naming the option and the
//! bytes, before any work is done (an oris build used to capture every clip and then fail
//! writing the report).
inline CLI::Validator utf8_text() {
    return CLI::Validator(
        [](std::string& value) -> std::string {
            if (is_utf8(value)) return {};
            return "'" + show_bytes(value) + "' is not UTF-8 text";
        },
        "UTF-8", "UTF-8");
}

//! The folder with the bundled samples: $ORIS_SAMPLES, else the source tree's samples/.
std::filesystem::path samples_dir();

}  // namespace oris::cli
