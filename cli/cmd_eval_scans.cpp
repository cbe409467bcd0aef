// oris eval scans: a rig measured against example shapes of its face (scans or blendshapes of one
// topology). The work is oris::author (eval_scans); this file parses the options and prints.

#include <memory>

#include "author/eval_scans.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "rig/vocab/format.h"
#include "rig/vocab/json_io.h"

namespace oris::cli {
namespace {

using nlohmann::ordered_json;

// Short column names of the ten lip dimensions, in LipDim order.
constexpr std::array<const char*, kLipDimCount> kShort = {"W", "H_in", "H_out", "U", "L", "C_R", "C_L",
                                                          "Pr", "Pr_u", "Pr_l"};

std::string shape_line(const author::ShapeEval& e) {
    std::string s = e.name;
    s.resize(std::max<std::size_t>(s.size(), 17), ' ');
    if (!e.fit.usable) return s + " not fitted: " + e.fit.message;
    s += e.pass ? " ok  " : " FAIL";
    s += " worst " + fixed(e.fit.max_residual_mm(), 2) + " mm |";
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        const auto& r = e.fit.residual_mm[d];
        s += std::string(" ") + kShort[static_cast<std::size_t>(i)] + " " + fixed(e.scan_mm[d].value_or(0), 1) +
             (r ? (*r >= 0 ? "/+" : "/") + fixed(*r, 1) : std::string("/-"));
    }
    return s;
}

void add_eval_scans_command(CLI::App& app, Report& report) {
    auto& eval = subcommand_group(app, "eval", "evaluate rigs and libraries against data");
    auto* cmd = eval.add_subcommand(
        "scans", "fit the speech functions to every mouth and jaw shape of a scan set and compare "
                 "each muscle with its matching shape");
    struct Opts {
        std::string rig, shapes;
        double tolerance_mm = 1.0;
        bool no_pairs = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--shapes", o->shapes, "folder of shapes of the rig's mesh (same topology), e.g. ARKit-named")
        ->required()
        ->check(CLI::ExistingDirectory);
    cmd->add_option("--tolerance-mm", o->tolerance_mm, "a fitted lip dimension further off fails")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_flag("--no-pairs", o->no_pairs, "do not add the combined shapes of _L/_R pairs");
    cmd->callback([o, &report] {
        const auto face = rig::load_rigged_face(o->rig);
        auto set = author::read_scan_set(o->shapes, face);
        if (!o->no_pairs) author::add_combined_pairs(set, face.mesh.positions);
        author::ScanEvalOptions opt;
        opt.tolerance_mm = o->tolerance_mm;
        const auto ev = author::evaluate_scans(face, set, opt);

        ordered_json shapes = ordered_json::array();
        for (const auto& e : ev.shapes) {
            shapes.push_back({{"name", e.name},
                              {"combined", e.combined},
                              {"core", e.core},
                              {"pass", e.pass},
                              {"fitted", e.fit.usable},
                              {"message", e.fit.message},
                              {"max_residual_mm", e.fit.max_residual_mm()},
                              {"scan_mm", jsonio::lip_dims_to_json(e.scan_mm, e.name + ".scan_mm")},
                              {"fitted_mm", jsonio::lip_dims_to_json(e.fit.achieved_mm, e.name + ".fitted_mm")},
                              {"residual_mm", jsonio::lip_dims_to_json(e.fit.residual_mm, e.name + ".residual_mm")},
                              {"contractions", contractions_json(e.contractions)}});
        }
        ordered_json muscles = ordered_json::array();
        for (const auto& m : ev.muscles)
            muscles.push_back({{"muscle", m.muscle},
                               {"shape", m.shape},
                               {"landmarks", m.landmarks},
                               {"muscle_rms_mm", m.muscle_rms_mm},
                               {"scan_rms_mm", m.scan_rms_mm},
                               {"ratio", m.ratio},
                               {"along", m.along},
                               {"cosine", m.cosine},
                               {"pass", m.pass}});
        report.summary = {{"command", "eval scans"},
                          {"rig", o->rig},
                          {"shapes_dir", o->shapes},
                          {"tolerance_mm", ev.options.tolerance_mm},
                          {"core", ev.core_count},
                          {"core_passed", ev.core_passed},
                          {"ratio_range", {ev.options.ratio_low, ev.options.ratio_high}},
                          {"muscles_passed", ev.muscles_passed},
                          {"shapes", shapes},
                          {"muscles", muscles},
                          {"missing", ev.missing}};
        report.lines.push_back("rig " + ev.rig_id + " against " + std::to_string(set.shapes.size()) +
                               " shapes in " + o->shapes + " (scan value/fit residual, mm)");
        for (const auto& e : ev.shapes) report.lines.push_back((e.core ? "* " : "  ") + shape_line(e));
        report.lines.push_back("core shapes (*) within " + fixed(ev.options.tolerance_mm, 2) + " mm: " +
                               std::to_string(ev.core_passed) + " of " + std::to_string(ev.core_count));
        report.lines.push_back("muscle at full contraction / matching shape, RMS landmark motion:");
        for (const auto& m : ev.muscles)
            report.lines.push_back("  " + m.muscle + " / " + m.shape + ": " + fixed(m.ratio, 2) + "x (" +
                                   fixed(m.muscle_rms_mm, 2) + " / " + fixed(m.scan_rms_mm, 2) + " mm over " +
                                   std::to_string(m.landmarks) + " landmarks; along " + fixed(m.along, 2) +
                                   ", cosine " + fixed(m.cosine, 2) + ")" + (m.pass ? "" : "  outside " +
                                   fixed(ev.options.ratio_low, 1) + "-" + fixed(ev.options.ratio_high, 1)));
        report.lines.push_back("muscles within range: " + std::to_string(ev.muscles_passed) + " of " +
                               std::to_string(ev.muscles.size()));
        for (const auto& m : ev.missing) report.lines.push_back("  not compared: " + m);
    });
}

const CommandRegistrar kEvalScansRegistrar(90, add_eval_scans_command);

}  // namespace
}  // namespace oris::cli
