// oris build / oris pool: a viseme library from a corpus of clips (the map, the reduce and the
// fit are oris::author's and oris::fit's; this file parses the options and prints the reports).

#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "author/corpus_build.h"
#include "author/report_html.h"
#include "author/validate.h"
#include "rig/vocab/atomic_file.h"
#include "cli/common.h"
#include "cli/neutral_report.h"
#include "cli/registry.h"
#include "fit/viseme_pool.h"
#include "fit/viseme_targets.h"
#include "library/viseme_library.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"

namespace oris::cli {
namespace {

using nlohmann::ordered_json;

// The report's renders and mouth crops, pixels.
constexpr int kRenderWidth = 320, kRenderHeight = 240, kKeyFrameSize = 120;

std::string pad(std::string s, std::size_t n) {
    if (s.size() < n) s.append(n - s.size(), ' ');
    return s;
}

ordered_json stage_json(const author::StageTimes& t) {
    return {{"capture_s", t.capture_s}, {"timings_s", t.timings_s}, {"key_postures_s", t.key_postures_s},
            {"pool_s", t.pool_s},       {"fit_s", t.fit_s},         {"total_s", t.total_s}};
}

struct BuildOpts {
    std::string rig, manifest, out, transcript, text, talker, starter, targets, html, model = capture::kDefaultModelPath;
    std::vector<std::string> clips;
    int jobs = 1;
    double tolerance_mm = 0.5;
    double report_tolerance_mm = 1.0;
    int key_frames = 6;
    bool no_fill = false, no_recognise = false, fit_neutral = false, lip_closure = false;
};

void build_command(const BuildOpts& o, Report& report) {
    std::vector<author::ClipSpec> clips;
    if (!o.manifest.empty()) clips = author::read_manifest(o.manifest);
    for (const auto& c : o.clips) clips.push_back({c, std::nullopt, std::nullopt, ""});
    if (clips.empty()) throw InvalidInput("build: give clips or --manifest");
    if ((!o.transcript.empty() || !o.text.empty() || !o.talker.empty()) && clips.size() != 1)
        throw InvalidInput("--transcript, --text, --talker: for one clip only (use --manifest for many)");
    if (!o.transcript.empty()) clips[0].transcript = o.transcript;
    if (!o.text.empty()) clips[0].text = o.text;
    if (!o.talker.empty()) clips[0].talker = o.talker;

    const auto face = rig::load_rigged_face(o.rig);
    author::CorpusOptions opt;
    opt.capture.model = o.model;
    opt.capture.lip_closure = o.lip_closure;
    opt.jobs = o.jobs;
    opt.recognise = !o.no_recognise;
    opt.build.tolerance_mm = o.tolerance_mm;
    std::string starter = o.starter;
    if (starter.empty()) {
        const auto next_to_rig = std::filesystem::path(o.rig).parent_path() / "starter_library.json";
        if (std::filesystem::exists(next_to_rig)) starter = next_to_rig.string();
    }
    if (!starter.empty() && starter != "none")
        opt.build.base = author::BaseLibrary{library::read_library(starter), starter};
    opt.build.fill_uncovered = !o.no_fill && opt.build.base.has_value();
    opt.build.fit_neutral = o.fit_neutral;

    const auto built = author::build_from_clips(face, clips, opt);
    library::write_library(o.out, built.report.library);
    if (!o.targets.empty()) fit::write_viseme_targets(o.targets, built.pooled);
    std::optional<author::Validation> validation;
    if (!o.html.empty()) {
        validation = author::validate_library(built.report.library, face, o.report_tolerance_mm);
        const auto frames = author::video_key_frames(built, o.key_frames, kKeyFrameSize);
        const std::string page = author::validation_report_html(*validation, o.out, face, kRenderWidth, kRenderHeight, frames);
        write_file_atomically(o.html, [&](std::ostream& out) { out << page; });
    }

    const auto& rec = *built.report.library.build;
    int used = 0;
    ordered_json clips_json = ordered_json::array();
    for (const auto& c : rec.clips) {
        const bool ok = c.status.rfind("used", 0) == 0;
        used += ok ? 1 : 0;
        clips_json.push_back({{"clip", c.clip}, {"talker", c.talker}, {"timings", c.timings}, {"frames", c.frames},
                              {"valid", c.valid}, {"segments", c.segments}, {"key_postures", c.key_postures},
                              {"status", c.status}});
        if (ok)
            report.lines.push_back("  " + c.clip + ": " + std::to_string(c.valid) + "/" + std::to_string(c.frames) +
                                   " frames valid, " + std::to_string(c.key_postures) + " key postures; timings: " +
                                   c.timings + (c.status == "used" ? "" : " (" + c.status.substr(6) + ")"));
        else
            report.lines.push_back("  " + c.status);
    }
    report.lines.insert(report.lines.begin(),
                        "wrote " + o.out + ": " + std::to_string(used) + " of " + std::to_string(rec.clips.size()) +
                            " clips used, " + std::to_string(built.report.fitted.size()) + " visemes observed, " +
                            std::to_string(built.report.filled.size()) + " filled (" +
                            (opt.build.base ? "from their lip class or " + starter + " rescaled" : "none: no starter") +
                            "), worst residual " + fixed(built.report.worst_residual_mm, 2) + " mm");
    report.lines.push_back("coverage (observed key postures, outliers, worst fit residual mm, method):");
    ordered_json cov = ordered_json::array();
    for (const auto& r : rec.coverage) {
        cov.push_back({{"code", r.code}, {"observed", r.observed}, {"labels", r.labels}, {"outliers", r.outliers},
                       {"residual_mm", r.residual_mm ? ordered_json(*r.residual_mm) : ordered_json(nullptr)},
                       {"method", r.method}});
        report.lines.push_back("  " + pad(r.code, 4) + pad(std::to_string(r.observed), 5) +
                               pad(std::to_string(r.outliers), 4) +
                               pad(r.residual_mm ? fixed(*r.residual_mm, 2) : "-", 7) + r.method);
    }
    ordered_json out_of_reach = ordered_json::array();
    for (const auto& f : built.report.fitted)
        for (const auto& m : f.out_of_reach)
            out_of_reach.push_back({{"viseme", f.code},
                                    {"dim", std::string(kLipDimNames[static_cast<std::size_t>(m.dim)])},
                                    {"residual_mm", m.residual_mm}});
    const auto& t = built.times;
    report.lines.push_back("stages (s; capture, timings and key postures summed over the clips, " +
                           std::to_string(opt.jobs) + " job(s)): capture " + fixed(t.capture_s, 2) + ", timings " +
                           fixed(t.timings_s, 2) + ", key postures " + fixed(t.key_postures_s, 3) + ", pool " +
                           fixed(t.pool_s, 3) + ", fit " + fixed(t.fit_s, 2) + "; wall " + fixed(t.total_s, 2));
    if (built.report.neutral) report.lines.push_back(neutral_line(*built.report.neutral));
    if (!o.targets.empty()) report.lines.push_back("wrote " + o.targets + " (pooled targets)");
    if (validation)
        report.lines.push_back("wrote " + o.html + ": validation within " + fixed(o.report_tolerance_mm, 2) + " mm, " +
                               std::to_string(validation->passed) + " of " + std::to_string(validation->checked) +
                               " pass, with the video key frames of each observed viseme");
    for (const auto& n : built.report.notes) report.lines.push_back("  note: " + n);
    report.summary = {{"command", "build"},
                      {"rig", face.rig.id},
                      {"output", o.out},
                      {"clips", clips_json},
                      {"used", used},
                      {"observed", built.report.fitted.size()},
                      {"filled", built.report.filled.size()},
                      {"starter", starter},
                      {"max_residual_mm", built.report.worst_residual_mm},
                      {"out_of_reach", out_of_reach},
                      {"coverage", cov},
                      {"stages", stage_json(t)},
                      {"jobs", opt.jobs}};
    if (!o.targets.empty()) report.summary["targets"] = o.targets;
    if (built.report.neutral) report.summary["neutral"] = neutral_json(*built.report.neutral);
    if (validation)
        report.summary["report"] = {{"path", o.html}, {"tolerance_mm", o.report_tolerance_mm},
                                    {"checked", validation->checked}, {"passed", validation->passed}};
}

void add_build_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "build", "build a viseme library from video clips: capture, phone timings, key postures, pool, fit, fill");
    auto o = std::make_shared<BuildOpts>();
    cmd->add_option("clips", o->clips, "video clips (or --manifest)")->check(CLI::ExistingFile);
    cmd->add_option("--rig", o->rig, "rig file (from oris rig place)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--manifest", o->manifest,
                    "clips, one a line: video [transcript] [text] [talker], tab-separated ('-' = none)")
        ->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->out, "viseme library (JSON)")->required();
    cmd->add_option("--jobs", o->jobs, "clips captured in parallel")->capture_default_str()->check(CLI::Range(1, 256));
    cmd->add_option("--transcript", o->transcript, "one clip: its timed transcript (any format oris reads)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--text", o->text, "one clip: what is said, aligned on its audio")->check(utf8_text());
    cmd->add_option("--talker", o->talker, "one clip: who speaks (default: from a GRID name, s1_...)")
        ->check(utf8_text());
    cmd->add_option("--starter", o->starter,
                    "library whose targets, rescaled, fill visemes no clip covers and whose emotions are kept "
                    "(default: starter_library.json beside the rig; 'none')");
    cmd->add_flag("--no-fill", o->no_fill, "leave uncovered visemes as the starter has them (not refitted)");
    cmd->add_flag("--lip-closure", o->lip_closure, "capture with lip closure (oris capture --lip-closure)");
    cmd->add_flag("--fit-neutral", o->fit_neutral,
                  "solve the talker's neutral posture with the visemes, one for the pooled clips "
                  "(docs/model.md 15.2)");
    cmd->add_flag("--no-recognise", o->no_recognise,
                  "leave out clips without transcript, text or GRID name instead of recognising their phones");
    cmd->add_option("--targets", o->targets, "also write the pooled targets (JSON, as oris pool)");
    cmd->add_option("--tolerance-mm", o->tolerance_mm, "a residual beyond this is reported out of reach")
        ->capture_default_str()->check(CLI::Range(0.0, 1000.0));
    cmd->add_option("--report", o->html,
                    "also validate and write the HTML report: renders beside the video mouth crops each viseme was "
                    "pooled from");
    cmd->add_option("--report-tolerance-mm", o->report_tolerance_mm, "the report's validation tolerance")
        ->capture_default_str()->check(CLI::Range(0.0, 1000.0));
    cmd->add_option("--key-frames", o->key_frames, "video key frames shown per viseme in the report")
        ->capture_default_str()->check(CLI::Range(0, 100));
    cmd->add_option("--model", o->model, "dlib 68-point landmark model")->capture_default_str();
    cmd->callback([o, &report] { build_command(*o, report); });
}

void add_pool_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "pool", "pool viseme targets of many clips (the reduce of a corpus build): median, spread, count, outliers");
    auto inputs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    cmd->add_option("targets", *inputs, "targets files (oris capture --targets, oris build --targets, oris pool)")
        ->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", *out, "pooled targets (JSON)")->required();
    cmd->callback([inputs, out, &report] {
        std::vector<fit::VisemeTargets> parts;
        for (const auto& p : *inputs) parts.push_back(fit::read_viseme_targets(p));
        const auto pooled = fit::pool_viseme_targets(parts, *inputs);
        fit::write_viseme_targets(*out, pooled);
        int observations = 0, outliers = 0;
        ordered_json labels = ordered_json::object();
        for (const auto& t : pooled.targets) {
            observations += t.samples;
            outliers += static_cast<int>(t.outliers.size());
            labels[t.label] = {{"samples", t.samples}, {"outliers", t.outliers}};
        }
        report.lines.push_back("wrote " + *out + ": " + std::to_string(pooled.sources.size()) + " clips, " +
                               std::to_string(pooled.targets.size()) + " labels, " + std::to_string(observations) +
                               " key postures, " + std::to_string(outliers) + " outliers");
        for (const auto& t : pooled.targets) {
            std::string line = "  " + pad(t.label, 4) + "n=" + pad(std::to_string(t.samples), 4) + " openness " +
                               (t.mm[LipDim::Openness] ? fixed(*t.mm[LipDim::Openness], 1) : "-") + " mm (spread " +
                               (t.spread_mm[LipDim::Openness] ? fixed(*t.spread_mm[LipDim::Openness], 1) : "-") + ")";
            if (!t.outliers.empty()) {
                line += ", outliers:";
                for (const auto& x : t.outliers) line += " " + x;
            }
            report.lines.push_back(line);
        }
        report.summary = {{"command", "pool"}, {"output", *out}, {"inputs", *inputs},
                          {"clips", pooled.sources.size()}, {"labels", labels}};
    });
}

const CommandRegistrar kBuildRegistrar(63, add_build_command);
const CommandRegistrar kPoolRegistrar(64, add_pool_command);

}  // namespace
}  // namespace oris::cli
