// oris eval resynth: leave-one-clip-out resynthesis of a corpus (oris::author does the work;
// this file parses the options and prints the tables).

#include <memory>

#include "author/eval_corpus.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "library/viseme_library.h"
#include "media/confusion.h"
#include "media/plot.h"
#include "render/render.h"
#include "rig/mouth_parts.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/json_io.h"
#include "speech/phonemes.h"

namespace oris::cli {
namespace {

using nlohmann::ordered_json;

std::string r_text(const std::optional<double>& r) { return r ? fixed(*r, 2) : "  - "; }
ordered_json r_json(const std::optional<double>& r) { return r ? ordered_json(*r) : ordered_json(nullptr); }

ordered_json score_json(const author::ResynthScore& s) {
    return {{"openness_r", r_json(s.openness_r)}, {"openness_r_lag", r_json(s.openness_r_lag)},
            {"openness_lag", s.openness_lag},     {"width_r", r_json(s.width_r)},
            {"width_r_lag", r_json(s.width_r_lag)}, {"width_lag", s.width_lag}};
}

std::string score_text(const author::ResynthScore& s) {
    return r_text(s.openness_r) + "  " + r_text(s.openness_r_lag) + "  " + r_text(s.width_r) + "  " +
           r_text(s.width_r_lag);
}

struct ResynthOpts {
    std::string rig, manifest, starter;
    std::vector<std::string> clips;
    int jobs = 1, max_lag = 2;
    bool speech_only = false, lip_closure = false;
    std::string library_from = "others";
    std::string plots;
};

// One clip's PNG: the tracked openness against the rig's with the built and the starter library,
// over the compared frames, with the clip's phones under the time axis.
void write_resynth_plot(const std::filesystem::path& dir, const author::ResynthClip& c) {
    const auto& sr = c.series;
    std::vector<media::PlotSeries> series{{"tracked openness", {30, 30, 30}, sr.real_openness_mm},
                                          {"built library", {200, 40, 40}, sr.built_openness_mm},
                                          {"starter library", {40, 90, 200}, sr.starter_openness_mm}};
    std::vector<media::PlotLabel> labels;
    for (const auto& p : c.phones)
        labels.push_back({p.start_s, p.end_s, speech::is_pause_label(p.label) ? "_" : p.label});
    const std::string name = std::filesystem::path(c.clip).stem().string();
    render::write_png(dir / (name + ".png"),
                      media::plot_lips(sr.time_s, series, labels,
                                       name + ": openness (mm), built r " + r_text(c.built.openness_r) +
                                           ", starter r " + r_text(c.starter.openness_r)));
}

void add_resynth(CLI::App& eval, Report& report) {
    auto* cmd = eval.add_subcommand(
        "resynth", "leave one clip out: build from the others, animate the clip's phones, correlate the lips");
    auto o = std::make_shared<ResynthOpts>();
    cmd->add_option("clips", o->clips, "video clips (or --manifest)")->check(CLI::ExistingFile);
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--manifest", o->manifest, "clips, as oris build reads them")->check(CLI::ExistingFile);
    cmd->add_option("--starter", o->starter, "starter library (default: starter_library.json beside the rig)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--jobs", o->jobs, "clips captured in parallel")->capture_default_str()->check(CLI::Range(1, 256));
    cmd->add_option("--max-lag", o->max_lag, "best r within +-this many frames")->capture_default_str()->check(CLI::Range(0, 25));
    cmd->add_option("--library-from", o->library_from,
                    "each clip's library from: others (leave one out, the evaluation), all (with its own key "
                    "postures: a diagnostic), own (only its own, the rest filled: the talker's best case)")
        ->capture_default_str()->check(CLI::IsMember({"others", "all", "own"}));
    cmd->add_flag("--speech-only", o->speech_only,
                  "compare only the frames from the first phone's start to the last one's end (not the pauses)");
    cmd->add_flag("--lip-closure", o->lip_closure, "capture with lip closure (oris capture --lip-closure)");
    cmd->add_option("--plots", o->plots,
                    "directory (created) for one PNG per clip: tracked and animated openness over time");
    cmd->callback([o, &report] {
        std::vector<author::ClipSpec> clips;
        if (!o->manifest.empty()) clips = author::read_manifest(o->manifest);
        for (const auto& c : o->clips) clips.push_back({c, std::nullopt, std::nullopt, ""});
        if (clips.size() < 2) throw InvalidInput("eval resynth: give at least 2 clips (or --manifest)");
        const auto face = rig::load_rigged_face(o->rig);
        std::string starter = o->starter;
        if (starter.empty()) starter = (std::filesystem::path(o->rig).parent_path() / "starter_library.json").string();
        author::ResynthOptions opt;
        opt.corpus.jobs = o->jobs;
        opt.corpus.capture.lip_closure = o->lip_closure;
        opt.corpus.build.base = author::BaseLibrary{library::read_library(starter), starter};
        opt.corpus.build.fill_uncovered = true;
        opt.max_lag = o->max_lag;
        opt.speech_only = o->speech_only;
        opt.library = author::parse_resynth_library(o->library_from);
        const auto r = author::evaluate_resynthesis(face, clips, opt);
        report.lines.push_back("leave-one-clip-out resynthesis on " + face.rig.id + " (Pearson r with the tracked lips; "
                               "lag = best within +-" + std::to_string(o->max_lag) + " frames" +
                               (o->speech_only ? "; speech frames only" : "") +
                               (o->library_from != "others" ? "; library from " + o->library_from + " clips" : "") + ")");
        report.lines.push_back("clip                        built: open  lag  width lag | starter: open  lag  width lag");
        if (!o->plots.empty()) std::filesystem::create_directories(o->plots);
        ordered_json rows = ordered_json::array();
        for (const auto& c : r.clips) {
            const std::string name = std::filesystem::path(c.clip).filename().string();
            if (c.status != "used") {
                report.lines.push_back("  " + name + ": " + c.status);
                rows.push_back({{"clip", c.clip}, {"status", c.status}});
                continue;
            }
            std::string padded = name;
            padded.resize(std::max<std::size_t>(name.size(), 28), ' ');
            report.lines.push_back(padded + score_text(c.built) + " |        " + score_text(c.starter));
            if (!o->plots.empty()) write_resynth_plot(o->plots, c);
            const auto& sr = c.series;
            ordered_json pause = ordered_json::array();
            for (bool b : sr.pause) pause.push_back(b);
            rows.push_back({{"clip", c.clip}, {"frames", c.frames}, {"built", score_json(c.built)},
                            {"starter", score_json(c.starter)}, {"status", c.status},
                            {"series", {{"frame", sr.frame}, {"time_s", sr.time_s}, {"phone", sr.phone},
                                        {"pause", pause}, {"real_openness_mm", sr.real_openness_mm},
                                        {"built_openness_mm", sr.built_openness_mm},
                                        {"starter_openness_mm", sr.starter_openness_mm}}}});
        }
        std::string mean = "mean";
        mean.resize(28, ' ');
        report.lines.push_back(mean + score_text(r.mean_built) + " |        " + score_text(r.mean_starter));
        report.summary = {{"command", "eval resynth"}, {"rig", face.rig.id}, {"starter", starter},
                          {"max_lag", o->max_lag}, {"speech_only", o->speech_only}, {"lip_closure", o->lip_closure}, {"library_from", o->library_from}, {"clips", rows}, {"mean_built", score_json(r.mean_built)},
                          {"mean_starter", score_json(r.mean_starter)}};
    });
}

// The paper's per-class identification rates where it gives them (issue 12: 95 % for /f,v/ and
// /p,b,m/, 20 % for /sh,zh,z/); the other classes' rates are not quoted here.
// Table 2 order: a /p b m/, b /w/, c /f v/, ..., h /sh zh z/.
std::string paper_rate(std::size_t cls) {
    if (cls == 0 || cls == 2) return "95";
    if (cls == 7) return "20";
    return "-";
}

struct IdentifyOpts {
    std::string rig, manifest, starter, image;
    std::vector<std::string> clips;
    int jobs = 1;
    bool no_appearance = false, lip_closure = false;
};

std::string percent(double v) { return fixed(100 * v, 0); }
std::string padded(std::string s, std::size_t n) {
    s.resize(std::max(s.size(), n), ' ');
    return s;
}

void add_identify(CLI::App& eval, Report& report) {
    auto* cmd = eval.add_subcommand(
        "identify", "the paper's identification test, automated: classify each Table 2 viseme from its lips");
    auto o = std::make_shared<IdentifyOpts>();
    cmd->add_option("clips", o->clips, "video clips (or --manifest): the library and the real centroids")
        ->check(CLI::ExistingFile);
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--manifest", o->manifest, "clips, as oris build reads them")->check(CLI::ExistingFile);
    cmd->add_option("--starter", o->starter, "starter library (default: starter_library.json beside the rig)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--jobs", o->jobs, "clips captured in parallel")->capture_default_str()->check(CLI::Range(1, 256));
    cmd->add_option("--image", o->image, "write the confusion matrix of the built library (PNG)");
    cmd->add_flag("--no-appearance", o->no_appearance,
                  "lip dimensions only (no mouth-crop cavity feature)");
    cmd->add_flag("--lip-closure", o->lip_closure, "capture with lip closure (oris capture --lip-closure)");
    cmd->callback([o, &report] {
        std::vector<author::ClipSpec> clips;
        if (!o->manifest.empty()) clips = author::read_manifest(o->manifest);
        for (const auto& c : o->clips) clips.push_back({c, std::nullopt, std::nullopt, ""});
        if (clips.empty()) throw InvalidInput("eval identify: give clips or --manifest");
        const auto face = rig::load_rigged_face(o->rig);
        std::string starter = o->starter;
        if (starter.empty()) starter = (std::filesystem::path(o->rig).parent_path() / "starter_library.json").string();
        author::CorpusOptions opt;
        opt.jobs = o->jobs;
        opt.capture.lip_closure = o->lip_closure;
        opt.build.base = author::BaseLibrary{library::read_library(starter), starter};
        opt.build.fill_uncovered = true;
        const auto built = author::build_from_clips(face, clips, opt);
        author::IdentifyOptions io;
        io.appearance = !o->no_appearance;
        const auto asset = rig::bundled_parts_asset(samples_dir());
        if (io.appearance && std::filesystem::exists(asset))
            io.parts = rig::place_mouth_parts(face.rig, face.mesh, rig::read_parts_asset(asset, rig::parse_unit("cm")));
        const auto mine = author::evaluate_identification(face, built.report.library, built, io);
        const auto ref = author::evaluate_identification(face, opt.build.base->library, built, io);
        std::string features;
        for (const auto& f : mine.features) features += (features.empty() ? "" : ", ") + f;
        report.lines.push_back("identification of the eight Table 2 classes on " + face.rig.id +
                               " (machine observer: nearest real-clip centroid of " + features + ")");
        report.lines.push_back("class        stimuli  real  built %  observed %  starter %  paper %  observer on real (leave one clip out) %");
        ordered_json rows = ordered_json::array();
        for (std::size_t k = 0; k < mine.classes.size(); ++k) {
            const auto& rc = mine.real_correct[k];
            const auto& oc = mine.correct_observed[k];
            report.lines.push_back(padded(mine.classes[k], 13) + padded(std::to_string(mine.stimuli[k]), 9) +
                                   padded(std::to_string(mine.real_samples[k]), 6) + padded(percent(mine.correct[k]), 9) +
                                   padded(oc ? percent(*oc) : "-", 12) + padded(percent(ref.correct[k]), 11) +
                                   padded(paper_rate(k), 9) + (rc ? percent(*rc) : "-"));
            rows.push_back({{"class", mine.classes[k]}, {"stimuli", mine.stimuli[k]},
                            {"real_samples", mine.real_samples[k]}, {"built", mine.correct[k]},
                            {"built_observed", oc ? ordered_json(*oc) : ordered_json(nullptr)},
                            {"starter", ref.correct[k]}, {"rates", mine.rates[k]},
                            {"centroid", mine.centroids[k]},
                            {"real_leave_one_out", rc ? ordered_json(*rc) : ordered_json(nullptr)}});
        }
        report.lines.push_back(padded("mean", 28) + padded(percent(mine.mean_correct), 9) +
                               padded(percent(mine.mean_correct_observed), 12) + padded(percent(ref.mean_correct), 20) +
                               percent(mine.real_mean_correct));
        report.lines.push_back("(observed: only the stimuli of visemes the clips hold key postures of; * below: filled, not observed)");
        std::string answers = "answers (built):";
        ordered_json stim = ordered_json::array();
        for (const auto& a : mine.answers) {
            answers += " " + a.code + (a.observed ? "" : "*") + "->" +
                       (a.answered >= 0 ? mine.classes[static_cast<std::size_t>(a.answered)] : "?");
            stim.push_back({{"code", a.code}, {"presented", mine.classes[static_cast<std::size_t>(a.presented)]},
                            {"answered", a.answered >= 0 ? ordered_json(mine.classes[static_cast<std::size_t>(a.answered)])
                                                         : ordered_json(nullptr)},
                            {"features", a.features}, {"observed", a.observed},
                            {"normalised", jsonio::lip_dims_to_json(a.dims, "stimulus " + a.code)}});
        }
        report.lines.push_back(answers);
        ordered_json real = ordered_json::array();
        for (const auto& r : mine.real)
            real.push_back({{"label", r.label}, {"clip", r.clip}, {"frame", r.frame},
                            {"class", mine.classes[static_cast<std::size_t>(r.cls)]}, {"features", r.features},
                            {"normalised", jsonio::lip_dims_to_json(r.dims, r.clip)}});
        if (!o->image.empty()) {
            render::write_png(o->image, media::confusion_matrix_image(mine.classes, mine.rates,
                                                                       "oris identification, " + face.rig.id +
                                                                           " (built library)"));
            report.lines.push_back("wrote " + o->image);
        }
        report.summary = {{"command", "eval identify"}, {"rig", face.rig.id}, {"features", mine.features},
                          {"spread", mine.spread}, {"classes", rows}, {"stimuli", stim}, {"real", real},
                          {"mean_built", mine.mean_correct}, {"mean_built_observed", mine.mean_correct_observed},
                          {"mean_starter", ref.mean_correct},
                          {"real_leave_one_out_mean", mine.real_mean_correct}};
        if (!o->image.empty()) report.summary["image"] = o->image;
    });
}

void add_eval_corpus_commands(CLI::App& app, Report& report) {
    auto& eval = subcommand_group(app, "eval", "evaluations: measured figures of oris against real data");
    add_resynth(eval, report);
    add_identify(eval, report);
}

const CommandRegistrar kEvalCorpusRegistrar(80, add_eval_corpus_commands);

}  // namespace
}  // namespace oris::cli
