// oris rig calibrate: a rig's own parameters fitted to example shapes of its face. The work is
// oris::author (calibrate) over oris::fit; this file parses the options and prints.

#include <memory>

#include "author/calibrate.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "rig/vocab/format.h"

namespace oris::cli {
namespace {

using nlohmann::ordered_json;

void add_rig_calibrate_command(CLI::App& app, Report& report) {
    auto& rig_cmd = subcommand_group(app, "rig", "build and inspect muscle rigs");
    auto* cmd = rig_cmd.add_subcommand(
        "calibrate", "fit the rig's gains, sphincter and jaw parameters to example shapes of its face");
    struct Opts {
        std::string rig, shapes, map, out;
        double prior = fit::CalibrationOptions{}.prior_weight;
        double magnitude = fit::CalibrationOptions{}.magnitude_weight;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--shapes", o->shapes, "folder of shapes of the rig's mesh (same topology)")
        ->required()
        ->check(CLI::ExistingDirectory);
    cmd->add_option("--map", o->map, "shape map (JSON, oris-shape-map): which shape is which muscle; "
                                     "'arkit' for the built-in ARKit map")
        ->required();
    cmd->add_option("-o,--output", o->out, "calibrated rig file to write")->required();
    cmd->add_option("--prior", o->prior, "weight pulling each parameter toward the rig's value")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e6));
    cmd->add_option("--magnitude", o->magnitude,
                    "weight per mm matching each held example's RMS landmark motion (0: positions only)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e6));
    cmd->callback([o, &report] {
        const auto face = rig::load_rigged_face(o->rig);
        const auto map = o->map == "arkit" ? author::arkit_shape_map(face.rig) : author::read_shape_map(o->map, face.rig);
        auto set = author::read_scan_set(o->shapes, face);
        author::add_combined_pairs(set, face.mesh.positions);
        fit::CalibrationOptions opt;
        opt.prior_weight = o->prior;
        opt.magnitude_weight = o->magnitude;
        const auto cal = author::calibrate_on_shapes(face, set, map, opt);
        rig::Rig out = cal.rig;
        // The mesh path stays relative to the new rig file's folder.
        const auto from = std::filesystem::absolute(o->rig).parent_path();
        const auto to = std::filesystem::absolute(o->out).parent_path();
        out.mesh_path = std::filesystem::relative(from / face.rig.mesh_path, to).string();
        rig::write_rig(o->out, out);

        const auto& adj = cal.result.adjustment;
        ordered_json scales = ordered_json::object();
        for (int i = 0; i < kActuatorCount; ++i) scales[std::string(kActuatorNames[static_cast<std::size_t>(i)])] = adj.gain_scale[static_cast<std::size_t>(i)];
        ordered_json shapes = ordered_json::array();
        for (std::size_t e = 0; e < cal.shapes.size(); ++e)
            shapes.push_back({{"shape", cal.shapes[e]},
                              {"rms_before_mm", cal.result.rms_before_mm[e]},
                              {"rms_after_mm", cal.result.rms_after_mm[e]},
                              {"contractions", contractions_json(cal.result.contractions[e])}});
        report.summary = {{"command", "rig calibrate"},
                          {"rig", o->out},
                          {"converged", cal.result.converged},
                          {"iterations", cal.result.iterations},
                          {"gain_scale", scales},
                          {"protrusion_scale", adj.protrusion_scale},
                          {"plateau", adj.plateau},
                          {"protrusion_tilt", adj.protrusion_tilt},
                          {"corner_weight", adj.corner_weight},
                          {"narrowing_mm", adj.narrowing_mm},
                          {"shapes", shapes}};
        report.lines.push_back("wrote " + o->out + " (" + std::to_string(cal.shapes.size()) + " shapes, " +
                               std::to_string(cal.result.iterations) + " iterations" +
                               (cal.result.converged ? "" : ", not converged: " + cal.result.message) + ")");
        report.lines.push_back("  jaw angle x" + fixed(adj.gain_scale[kJawId], 3) + ", corner weight " +
                               fixed(adj.corner_weight, 3) + ", narrowing " + fixed(adj.narrowing_mm, 2) +
                               " mm; sphincter draw x" + fixed(adj.gain_scale[kOrbicularisOrisId], 3) +
                               ", protrusion x" + fixed(adj.protrusion_scale, 3) + ", plateau " + fixed(adj.plateau, 3) +
                               ", tilt " + fixed(adj.protrusion_tilt, 3));
        std::string gains = "  gains:";
        for (int i = kFirstLinearId; i < kActuatorCount; ++i)
            gains += " " + std::string(kActuatorNames[static_cast<std::size_t>(i)]) + " x" +
                     fixed(adj.gain_scale[static_cast<std::size_t>(i)], 2);
        report.lines.push_back(gains);
        for (std::size_t e = 0; e < cal.shapes.size(); ++e)
            report.lines.push_back("  " + cal.shapes[e] + ": landmark RMS " + fixed(cal.result.rms_before_mm[e], 2) +
                                   " -> " + fixed(cal.result.rms_after_mm[e], 2) + " mm");
    });
}

const CommandRegistrar kRigCalibrateRegistrar(11, add_rig_calibrate_command);

}  // namespace
}  // namespace oris::cli
