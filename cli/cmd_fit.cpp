// oris fit / refit / validate: speech muscles from measured lip dimensions (tracks and viseme
// targets), refitting a library onto another rig, and checking a library against its targets.
// The work is oris::fit (tracks) and oris::author (libraries); this file parses the options and
// prints the reports.

#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "author/build.h"
#include "author/refit.h"
#include "author/report_html.h"
#include "author/validate.h"
#include "cli/common.h"
#include "cli/neutral_report.h"
#include "cli/registry.h"
#include "fit/activation_track_io.h"
#include "fit/fit_pose.h"
#include "fit/fit_track.h"
#include "fit/lip_model.h"
#include "fit/viseme_targets.h"
#include "library/viseme_library.h"
#include "rig/track_io.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/json_io.h"

namespace oris::cli {
namespace {

using nlohmann::ordered_json;

std::string dim_name(LipDim d) { return std::string(kLipDimNames[static_cast<std::size_t>(d)]); }

ordered_json misses_json(const std::vector<fit::DimensionMiss>& misses) {
    ordered_json a = ordered_json::array();
    for (const auto& m : misses)
        a.push_back({{"dim", dim_name(m.dim)}, {"residual_mm", m.residual_mm}});
    return a;
}

std::string misses_text(const std::vector<fit::DimensionMiss>& misses) {
    std::string s;
    for (const auto& m : misses)
        s += (s.empty() ? "" : ", ") + dim_name(m.dim) + " " + fixed(m.residual_mm, 2) + " mm";
    return s;
}

fit::TargetUnit parse_unit(const std::string& s) {
    if (s == "normalised" || s == "normalized") return fit::TargetUnit::Normalised;
    if (s == "mm") return fit::TargetUnit::Millimetres;
    throw InvalidInput("--unit: '" + s + "': expected normalised or mm");
}

// ---- oris fit --------------------------------------------------------------------------------

struct FitOpts {
    std::string rig, track, targets, out, base, unit = "normalised";
    double smoothness = fit::TrackFitOptions{}.smoothness_weight;
    double tolerance_mm = 0.5;
    bool no_contour = false;
    bool fit_neutral = false;
};

void fit_track_command(const FitOpts& o, Report& report) {
    const auto face = rig::load_rigged_face(o.rig);
    const rig::Deformer deformer(face.rig, face.mesh);
    const auto model = fit::make_lip_model(deformer);
    const LipTrack track = read_lip_track(o.track);
    fit::TrackFitOptions opt;
    opt.unit = parse_unit(o.unit);
    opt.smoothness_weight = o.smoothness;
    opt.use_contour = !o.no_contour;
    opt.pose.reach_tolerance_mm = o.tolerance_mm;
    fit::TrackFit result;
    try {
        result = fit::fit_track(model, track, opt);
    } catch (const InvalidInput& e) {
        throw InvalidInput(o.track + ": " + e.what());
    }
    fit::require_fitted(result, o.track);
    fit::write_activation_track(o.out, result, face.rig.id);
    ordered_json skipped = ordered_json::array();
    for (const auto& f : result.frames)
        if (!f.fitted) skipped.push_back({{"index", f.index}, {"reason", f.skipped}});
    report.summary = {{"command", "fit"},
                      {"mode", "track"},
                      {"rig", face.rig.id},
                      {"track", o.track},
                      {"output", o.out},
                      {"unit", o.unit},
                      {"frames", result.frames.size()},
                      {"fitted", result.fitted},
                      {"skipped", result.skipped},
                      {"usable", result.usable},
                      {"max_residual_mm", result.max_residual_mm},
                      {"out_of_reach_frames", result.out_of_reach_frames},
                      {"iterations", result.iterations},
                      {"time_ms", result.time_ms},
                      {"skipped_frames", skipped}};
    report.lines.push_back("wrote " + o.out + ": " + std::to_string(result.fitted) + " of " +
                           std::to_string(result.frames.size()) + " frames fitted, " +
                           std::to_string(result.skipped) + " skipped, worst residual " +
                           fixed(result.max_residual_mm, 3) + " mm, " +
                           std::to_string(result.out_of_reach_frames) + " frames out of reach (> " +
                           fixed(o.tolerance_mm, 2) + " mm), " + fixed(result.time_ms, 1) + " ms");
}

void fit_targets_command(const FitOpts& o, Report& report) {
    const auto face = rig::load_rigged_face(o.rig);
    const auto targets = fit::read_viseme_targets(o.targets);
    author::BuildOptions options;
    options.unit = parse_unit(o.unit);
    options.tolerance_mm = o.tolerance_mm;
    options.fit_neutral = o.fit_neutral;
    if (!o.base.empty()) options.base = author::BaseLibrary{library::read_library(o.base), o.base};
    const auto built = author::build_library(face, targets, o.targets, options);
    library::write_library(o.out, built.library);
    const std::string uncovered_from = o.base.empty() ? "rest" : o.base;
    report.lines.push_back("wrote " + o.out + ": " + std::to_string(built.fitted.size()) +
                           " visemes fitted (worst residual " + fixed(built.worst_residual_mm, 3) +
                           " mm), " + std::to_string(built.uncovered.size()) +
                           " not covered by a target (" +
                           (o.base.empty() ? "left at rest" : "carried over from " + o.base) + ")");
    ordered_json entries = ordered_json::object();
    ordered_json out_of_reach = ordered_json::array();
    for (const auto& f : built.fitted) {
        entries[f.code] = {{"label", f.label},
                           {"max_residual_mm", f.max_residual_mm},
                           {"iterations", f.iterations},
                           {"symmetric", f.symmetric},
                           {"out_of_reach", misses_json(f.out_of_reach)}};
        if (f.out_of_reach.empty()) continue;
        out_of_reach.push_back(
            {{"viseme", f.code}, {"label", f.label}, {"dims", misses_json(f.out_of_reach)}});
        report.lines.push_back("  " + f.code + " (" + f.label +
                               "): out of reach: " + misses_text(f.out_of_reach));
    }
    report.summary = {{"command", "fit"},
                      {"mode", "targets"},
                      {"rig", face.rig.id},
                      {"targets", o.targets},
                      {"output", o.out},
                      {"unit", o.unit},
                      {"fitted", built.fitted.size()},
                      {"max_residual_mm", built.worst_residual_mm},
                      {"out_of_reach", out_of_reach},
                      {"uncovered", built.uncovered},
                      {"uncovered_from", uncovered_from},
                      {"unmapped_labels", built.unmapped},
                      {"visemes", entries},
                      {"notes", built.notes}};
    if (built.neutral) {
        report.summary["neutral"] = neutral_json(*built.neutral);
        report.lines.push_back(neutral_line(*built.neutral));
    }
    for (const auto& n : built.notes) report.lines.push_back("  note: " + n);
}

void add_fit_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "fit",
        "fit the twelve speech muscles to measured lip dimensions: a capture track "
        "(per-frame contractions) or viseme targets (a viseme library)");
    auto o = std::make_shared<FitOpts>();
    cmd->add_option("--rig", o->rig, "rig file (from oris rig place)")
        ->required()
        ->check(CLI::ExistingFile);
    auto* track = cmd->add_option("--track", o->track, "lip track (JSON, from oris capture)")
                      ->check(CLI::ExistingFile);
    auto* targets =
        cmd->add_option(
               "--targets", o->targets, "viseme targets (JSON, from oris capture --transcript)")
            ->check(CLI::ExistingFile);
    track->excludes(targets);
    cmd->add_option("-o,--output",
                    o->out,
                    "activations (JSON) for --track, a viseme library (JSON) for --targets")
        ->required();
    cmd->add_option("--unit",
                    o->unit,
                    "targets to fit: normalised (transfer from the captured face, X = X0 + s d) or "
                    "mm (same face)")
        ->capture_default_str();
    cmd->add_option(
           "--base", o->base, "--targets: library whose entries fill the visemes no target covers")
        ->check(CLI::ExistingFile);
    cmd->add_option(
           "--smoothness", o->smoothness, "--track: weight of the frame-to-frame smoothness term")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1000.0));
    cmd->add_option(
           "--tolerance-mm", o->tolerance_mm, "a residual beyond this is reported out of reach")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1000.0));
    cmd->add_flag("--no-contour",
                  o->no_contour,
                  "--track: fit the lip dimensions only, not the 20 mouth points");
    cmd->add_flag("--fit-neutral",
                  o->fit_neutral,
                  "--targets: solve the talker's neutral posture with the visemes (the clip's "
                  "neutral frames need not be the rig's rest; docs/model.md 15.2)");
    cmd->callback([o, &report, track, targets] {
        if (track->count() == 0 && targets->count() == 0)
            throw CLI::RequiredError("--track or --targets");
        if (track->count() > 0 && o->fit_neutral)
            throw CLI::ValidationError("--fit-neutral", "applies to --targets, not to --track");
        if (track->count() > 0)
            fit_track_command(*o, report);
        else
            fit_targets_command(*o, report);
    });
}

// ---- oris refit ------------------------------------------------------------------------------

void add_refit_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("refit",
                                   "refit every viseme and emotion of a library onto another rig "
                                   "by its normalised target dimensions");
    struct Opts {
        std::string library, rig, source_rig, out;
        double tolerance_mm = -1;  // unset: the budget on this rig
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--library", o->library, "library to refit")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--rig", o->rig, "the rig to refit onto")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->out, "refitted library (JSON)")->required();
    cmd->add_option(
           "--source-rig",
           o->source_rig,
           "the library's own rig: entries without normalised targets get them by posing it")
        ->check(CLI::ExistingFile);
    cmd->add_option("--tolerance-mm",
                    o->tolerance_mm,
                    "a refitted dimension further than this is listed out of reach "
                    "(default: 1 mm or 5 % of the rig's mouth width, whichever is larger)")
        ->check(CLI::Range(0.0, 1000.0));
    cmd->callback([o, &report] {
        const auto lib = library::read_library(o->library);
        const auto face = rig::load_rigged_face(o->rig);
        std::optional<rig::RiggedFace> source;
        if (!o->source_rig.empty()) source = rig::load_rigged_face(o->source_rig);
        author::RefitOptions options;
        if (o->tolerance_mm >= 0) options.tolerance_mm = o->tolerance_mm;
        options.source = source ? &*source : nullptr;
        const auto refit = author::refit_library(lib, o->library, face, options);
        library::write_library(o->out, refit.library);
        report.lines.push_back("wrote " + o->out + ": " + std::to_string(refit.refitted) +
                               " entries refitted onto " + face.rig.id + " (worst residual " +
                               fixed(refit.worst_residual_mm, 3) + " mm, " +
                               std::to_string(refit.out_of_reach.size()) + " out of reach beyond " +
                               fixed(refit.tolerance_mm, 2) + " mm), " +
                               std::to_string(refit.carried.size()) +
                               " carried over by contractions");
        ordered_json out_of_reach = ordered_json::array();
        for (const auto& m : refit.out_of_reach) {
            out_of_reach.push_back({{"entry", m.entry}, {"dims", misses_json(m.dims)}});
            report.lines.push_back("  " + m.entry + ": out of reach: " + misses_text(m.dims));
        }
        report.summary = {{"command", "refit"},
                          {"library", o->library},
                          {"rig", face.rig.id},
                          {"output", o->out},
                          {"refitted", refit.refitted},
                          {"carried_over", refit.carried},
                          {"tolerance_mm", refit.tolerance_mm},
                          {"max_residual_mm", refit.worst_residual_mm},
                          {"out_of_reach", out_of_reach},
                          {"fit_time_ms", refit.fit_time_ms}};
    });
}

// ---- oris validate ---------------------------------------------------------------------------

//! "  <name>     <ok|FAIL> worst <dim>            <mm> mm": one line of the validation table.
std::string verdict_line(const author::Verdict& v) {
    std::ostringstream s;
    s << "  " << std::left << std::setw(10) << v.name << " " << std::setw(4)
      << (v.pass ? "ok" : "FAIL") << " worst " << std::setw(16) << dim_name(v.worst_dim) << " "
      << std::right << std::setw(7) << fixed(v.worst_mm, 3) << " mm";
    return s.str();
}

void add_validate_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("validate",
                                   "pose every library entry on a rig and compare its lips with "
                                   "its targets (exit 3 if any fails)");
    struct Opts {
        std::string library, rig, html;
        double tolerance_mm = 1.0;
        int width = 320, height = 240;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--library", o->library, "library file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option(
           "--tolerance-mm", o->tolerance_mm, "largest allowed |achieved - target| per dimension")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1000.0));
    cmd->add_option(
        "--report", o->html, "write a self-contained HTML report (renders and a residual chart)");
    cmd->add_option("--image-width", o->width, "render width in the report")
        ->capture_default_str()
        ->check(CLI::Range(64, 2048));
    cmd->add_option("--image-height", o->height, "render height in the report")
        ->capture_default_str()
        ->check(CLI::Range(48, 2048));
    cmd->callback([o, &report] {
        const auto lib = library::read_library(o->library);
        const auto face = rig::load_rigged_face(o->rig);
        const auto validation = author::validate_library(lib, face, o->tolerance_mm);
        ordered_json entries = ordered_json::array();
        report.lines.push_back("validate " + o->library + " on " + face.rig.id + " (tolerance " +
                               fixed(o->tolerance_mm, 2) + " mm), worst first:");
        for (const auto& r : validation.verdicts) {
            ordered_json j = {{"name", r.name},
                              {"kind", r.viseme ? "viseme" : "emotion"},
                              {"checked", r.checked}};
            if (r.checked) {
                j["pass"] = r.pass;
                j["worst_dim"] = dim_name(r.worst_dim);
                j["worst_residual_mm"] = r.worst_mm;
                j["target_mm"] = jsonio::lip_dims_to_json(r.target, "target_mm");
                j["achieved_mm"] = jsonio::lip_dims_to_json(r.achieved, "achieved_mm");
                j["residual_mm"] = jsonio::lip_dims_to_json(r.residual, "residual_mm");
                report.lines.push_back(verdict_line(r));
            } else {
                j["reason"] = r.why;
            }
            entries.push_back(j);
        }
        report.lines.push_back(std::to_string(validation.passed) + " of " +
                               std::to_string(validation.checked) + " pass, " +
                               std::to_string(validation.failed) + " fail, " +
                               std::to_string(validation.unchecked) + " without targets");
        if (!o->html.empty()) {
            const std::string page = author::validation_report_html(
                validation, o->library, face, o->width, o->height);
            write_file_atomically(o->html, [&](std::ostream& os) { os << page; });
            report.lines.push_back("wrote " + o->html);
        }
        report.summary = {
            {"command", "validate"},
            {"library", o->library},
            {"rig", face.rig.id},
            {"tolerance_mm", o->tolerance_mm},
            {"checked", validation.checked},
            {"passed", validation.passed},
            {"failed", validation.failed},
            {"unchecked", validation.unchecked},
            {"all_pass", validation.failed == 0},
            {"report", o->html.empty() ? ordered_json(nullptr) : ordered_json(o->html)},
            {"entries", entries}};
        if (validation.failed > 0)
            report.exit_code = 3;  // validation failed: a result, not an error
    });
}

const CommandRegistrar kFitRegistrar(60, add_fit_command);
const CommandRegistrar kRefitRegistrar(61, add_refit_command);
const CommandRegistrar kValidateRegistrar(62, add_validate_command);

}  // namespace
}  // namespace oris::cli
