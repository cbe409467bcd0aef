// oris fit / refit / validate: speech muscles from measured lip dimensions (tracks and viseme
// targets), refitting a library onto another rig, and checking a library against its targets.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/common.h"
#include "cli/registry.h"
#include "fit/activation_track_io.h"
#include "fit/fit_pose.h"
#include "fit/fit_track.h"
#include "fit/lip_model.h"
#include "fit/viseme_targets.h"
#include "speech/phonemes.h"
#include "library/viseme_library.h"
#include "rig/measure.h"
#include "rig/track_io.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/format.h"

namespace oris::cli {
namespace {

using nlohmann::ordered_json;

std::string dim_name(LipDim d) { return std::string(kLipDimNames[static_cast<std::size_t>(d)]); }

ordered_json misses_json(const fit::FitReport& r) {
    ordered_json a = ordered_json::array();
    for (const auto& m : r.out_of_reach)
        a.push_back({{"dim", dim_name(m.dim)}, {"residual_mm", m.residual_mm}});
    return a;
}

std::string misses_text(const fit::FitReport& r) {
    std::string s;
    for (const auto& m : r.out_of_reach)
        s += (s.empty() ? "" : ", ") + dim_name(m.dim) + " " + fixed(m.residual_mm, 2) + " mm";
    return s;
}

bool any_value(const LipDimensions& d) {
    return std::any_of(d.mm.begin(), d.mm.end(), [](const auto& v) { return v.has_value(); });
}

fit::TargetUnit parse_unit(const std::string& s) {
    if (s == "normalised" || s == "normalized") return fit::TargetUnit::Normalised;
    if (s == "mm") return fit::TargetUnit::Millimetres;
    throw InvalidInput("--unit: '" + s + "': expected normalised or mm");
}

std::string base64(const std::vector<unsigned char>& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < in.size(); i += 3) {
        const unsigned v = (unsigned(in[i]) << 16) |
                           (i + 1 < in.size() ? unsigned(in[i + 1]) << 8 : 0u) |
                           (i + 2 < in.size() ? unsigned(in[i + 2]) : 0u);
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? k[v & 63] : '=';
    }
    return out;
}

//! A PNG as a data URI (rendered through a temporary file: render::write_png writes files).
std::string png_data_uri(const render::Image& img, const std::filesystem::path& tmp_dir) {
    const auto path = tmp_dir / "oris_validate_render.png";
    render::write_png(path, img);
    std::ifstream in(path, std::ios::binary);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                           std::istreambuf_iterator<char>());
    std::error_code ec;
    std::filesystem::remove(path, ec);
    if (bytes.empty()) throw IoError(path.string() + ": could not read the rendered image back");
    return "data:image/png;base64," + base64(bytes);
}

std::string html_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else if (c == '"')
            o += "&quot;";
        else
            o += c;
    }
    return o;
}

// ---- oris fit --------------------------------------------------------------------------------

struct FitOpts {
    std::string rig, track, targets, out, base, unit = "normalised";
    double smoothness = fit::TrackFitOptions{}.smoothness_weight;
    double tolerance_mm = 0.5;
    bool no_contour = false;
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
    if (result.fitted == 0)
        throw InvalidInput(o.track + ": no frame could be fitted (" +
                           std::to_string(result.skipped) + " skipped" +
                           (result.frames.empty() ? ", the track has no frames"
                                                  : ": " + result.frames.front().skipped) +
                           ")");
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
    const rig::Deformer deformer(face.rig, face.mesh);
    const auto model = fit::make_lip_model(deformer);
    const auto targets = fit::read_viseme_targets(o.targets);
    const auto unit = parse_unit(o.unit);
    speech::PhoneSet set;
    try {
        set = speech::parse_phone_set(targets.phone_set);
    } catch (const InvalidInput& e) {
        throw InvalidInput(o.targets + ": phone_set: " + e.what());
    }
    library::VisemeLibrary lib;
    std::vector<std::string> notes;
    if (!o.base.empty()) {
        lib = library::read_library(o.base);
        if (lib.rig_id != face.rig.id)
            notes.push_back("base library " + o.base + " was made for rig '" + lib.rig_id +
                            "', not '" + face.rig.id +
                            "': carried-over contractions may look different here");
    }
    lib.rig_id = face.rig.id;
    lib.face_scale_mm = face.rig.face_scale_mm;
    // One target per DECtalk code: labels that map to the same code keep the best sampled one.
    std::map<int, const fit::VisemeTarget*> by_code;
    ordered_json unmapped = ordered_json::array();
    for (const auto& t : targets.targets) {
        const auto code = speech::map_phone(t.label, set);
        if (!code) {
            unmapped.push_back(t.label);
            notes.push_back("label '" + t.label + "' is not a " + targets.phone_set +
                            " phone: ignored");
            continue;
        }
        auto& slot = by_code[*code];
        if (slot)
            notes.push_back("labels '" + slot->label + "' and '" + t.label + "' are both viseme '" +
                            std::string(library::kVisemeCodes[static_cast<std::size_t>(*code)]) +
                            "': kept the one with more samples");
        if (!slot || t.samples > slot->samples) slot = &t;
    }
    fit::FitOptions fo;
    fo.reach_tolerance_mm = o.tolerance_mm;
    ordered_json entries = ordered_json::object();
    ordered_json out_of_reach = ordered_json::array();
    ordered_json uncovered = ordered_json::array();
    int fitted = 0;
    double worst = 0;
    for (int v = 0; v < library::kVisemeCount; ++v) {
        const std::string code(library::kVisemeCodes[static_cast<std::size_t>(v)]);
        auto& entry = lib.visemes[static_cast<std::size_t>(v)];
        const auto it = by_code.find(v);
        if (it == by_code.end()) {
            uncovered.push_back(code);
            if (o.base.empty()) entry = library::LibraryEntry{};  // left at rest
            continue;
        }
        const fit::VisemeTarget& t = *it->second;
        fit::FitTarget ft;
        if (unit == fit::TargetUnit::Normalised) {
            if (!any_value(t.normalised))
                throw InvalidInput(o.targets + ": targets." + t.label +
                                   ".normalised: no dimension observed (use --unit mm for a "
                                   "capture of this face)");
            ft.mm = fit::denormalise(t.normalised, model);
        } else {
            if (!any_value(t.mm))
                throw InvalidInput(o.targets + ": targets." + t.label +
                                   ".mm: no dimension observed");
            ft.mm = t.mm;
        }
        try {
            fit::check_target(ft.mm, o.targets + ": targets." + t.label + " on rig " + face.rig.id);
        } catch (const InvalidInput& e) {
            throw InvalidInput(std::string(e.what()) + " (the target is impossible on this face)");
        }
        Activations a;
        const auto r = fit::fit_pose(model, ft, fo, a);
        if (!r.usable)
            throw InvalidInput(o.targets + ": targets." + t.label +
                               ": the fit failed: " + r.message);
        library::LibraryEntry e;
        e.contractions = a;
        e.target_mm = ft.mm;
        e.target_normalised = fit::normalise(ft.mm, model);
        library::Provenance p;
        p.source = targets.source;
        p.frames = t.frames;
        p.samples = t.samples;
        p.spread_mm = t.spread_mm;
        p.fit_residual_mm = r.max_residual_mm();
        p.method = "fit";
        e.provenance = p;
        entry = e;
        ++fitted;
        worst = std::max(worst, r.max_residual_mm());
        entries[code] = {{"label", t.label},
                         {"max_residual_mm", r.max_residual_mm()},
                         {"iterations", r.iterations},
                         {"symmetric", r.symmetric},
                         {"out_of_reach", misses_json(r)}};
        if (!r.out_of_reach.empty()) {
            out_of_reach.push_back(
                {{"viseme", code}, {"label", t.label}, {"dims", misses_json(r)}});
            report.lines.push_back("  " + code + " (" + t.label +
                                   "): out of reach: " + misses_text(r));
        }
    }
    if (o.base.empty())
        for (auto& e : lib.emotions) e = library::LibraryEntry{};
    library::write_library(o.out, lib);
    report.summary = {{"command", "fit"},
                      {"mode", "targets"},
                      {"rig", face.rig.id},
                      {"targets", o.targets},
                      {"output", o.out},
                      {"unit", o.unit},
                      {"fitted", fitted},
                      {"max_residual_mm", worst},
                      {"out_of_reach", out_of_reach},
                      {"uncovered", uncovered},
                      {"uncovered_from", o.base.empty() ? "rest" : o.base},
                      {"unmapped_labels", unmapped},
                      {"visemes", entries},
                      {"notes", notes}};
    report.lines.insert(report.lines.begin(),
                        "wrote " + o.out + ": " + std::to_string(fitted) +
                            " visemes fitted (worst residual " + fixed(worst, 3) + " mm), " +
                            std::to_string(uncovered.size()) + " not covered by a target (" +
                            (o.base.empty() ? "left at rest" : "carried over from " + o.base) +
                            ")");
    for (const auto& n : notes) report.lines.push_back("  note: " + n);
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
    cmd->callback([o, &report, track, targets] {
        if (track->count() == 0 && targets->count() == 0)
            throw CLI::RequiredError("--track or --targets");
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
        const rig::Deformer deformer(face.rig, face.mesh);
        const auto model = fit::make_lip_model(deformer);
        std::optional<rig::RiggedFace> source;
        std::unique_ptr<rig::Deformer> source_deformer;
        if (!o->source_rig.empty()) {
            source = rig::load_rigged_face(o->source_rig);
            source_deformer = std::make_unique<rig::Deformer>(source->rig, source->mesh);
        }
        const double tolerance =
            o->tolerance_mm >= 0 ? o->tolerance_mm
                                 : std::max(1.0, 0.05 * model.neutral[LipDim::Width].value_or(0));
        fit::FitOptions fo;
        fo.reach_tolerance_mm = tolerance;
        library::VisemeLibrary out = lib;
        out.rig_id = face.rig.id;
        out.face_scale_mm = face.rig.face_scale_mm;
        ordered_json out_of_reach = ordered_json::array(), carried = ordered_json::array();
        int refitted = 0;
        double worst = 0, total_ms = 0;
        auto refit_entry = [&](library::LibraryEntry& e, const std::string& name, bool viseme) {
            std::optional<LipDimensions> normalised = e.target_normalised;
            if (normalised && !any_value(*normalised)) normalised.reset();
            if (!normalised && source_deformer) {
                const auto m = rig::measure_lips_full(
                    source->rig, source_deformer->pose(e.contractions), source->mesh.positions);
                normalised = m.normalised;
            }
            if (!normalised) {
                carried.push_back(name);
                if (e.provenance)
                    e.provenance->method = "carried over by contractions (no targets)";
                return;
            }
            // Emotions keep their expression muscles (ids 12-25) and refit the speech ones on top.
            const auto m =
                viseme ? model : fit::with_fixed_actuators(model, deformer, e.contractions);
            Activations a = e.contractions;  // warm start from the source contractions
            const auto r = fit::transfer_pose(m, *normalised, fo, a);
            if (!r.usable)
                throw InvalidInput(o->library + ": " + name + ": refit failed: " + r.message);
            total_ms += r.time_ms;
            if (viseme)
                for (int i = fit::kParamCount; i < kActuatorCount; ++i)
                    a[i] = 0;  // visemes use ids 0-11
            e.contractions = a;
            e.target_normalised = *normalised;
            e.target_mm = fit::denormalise(*normalised, model);
            library::Provenance p = e.provenance.value_or(library::Provenance{});
            p.source = "refit of " + (lib.rig_id.empty() ? o->library : lib.rig_id) + " (" +
                       p.source + ")";
            p.fit_residual_mm = r.max_residual_mm();
            p.method = "refit";
            e.provenance = p;
            ++refitted;
            worst = std::max(worst, r.max_residual_mm());
            if (!r.out_of_reach.empty()) {
                out_of_reach.push_back({{"entry", name}, {"dims", misses_json(r)}});
                report.lines.push_back("  " + name + ": out of reach: " + misses_text(r));
            }
        };
        for (int v = 0; v < library::kVisemeCount; ++v)
            refit_entry(out.visemes[static_cast<std::size_t>(v)],
                        std::string(library::kVisemeCodes[static_cast<std::size_t>(v)]),
                        true);
        for (int k = 0; k < library::kEmotionCount; ++k)
            refit_entry(out.emotions[static_cast<std::size_t>(k)],
                        std::string(library::kEmotionNames[static_cast<std::size_t>(k)]),
                        false);
        library::write_library(o->out, out);
        report.summary = {{"command", "refit"},
                          {"library", o->library},
                          {"rig", face.rig.id},
                          {"output", o->out},
                          {"refitted", refitted},
                          {"carried_over", carried},
                          {"tolerance_mm", tolerance},
                          {"max_residual_mm", worst},
                          {"out_of_reach", out_of_reach},
                          {"fit_time_ms", total_ms}};
        report.lines.insert(report.lines.begin(),
                            "wrote " + o->out + ": " + std::to_string(refitted) +
                                " entries refitted onto " + face.rig.id + " (worst residual " +
                                fixed(worst, 3) + " mm, " + std::to_string(out_of_reach.size()) +
                                " out of reach beyond " + fixed(tolerance, 2) + " mm), " +
                                std::to_string(carried.size()) + " carried over by contractions");
    });
}

// ---- oris validate ---------------------------------------------------------------------------

struct Verdict {
    std::string name;
    bool viseme = true;
    bool checked = false;
    bool pass = false;
    std::string why;  // unchecked: why
    LipDimensions target, achieved, residual;
    LipDim worst_dim = LipDim::Width;
    double worst_mm = 0;
    const library::LibraryEntry* entry = nullptr;
};

std::string html_report(const std::vector<Verdict>& rows,
                        const std::string& library_path,
                        const rig::RiggedFace& face,
                        double tolerance_mm,
                        int width,
                        int height) {
    render::Renderer renderer(width, height);
    const rig::Deformer deformer(face.rig, face.mesh);
    const auto tmp =
        std::filesystem::temp_directory_path() / ("oris_validate_" + std::to_string(::getpid()));
    std::filesystem::create_directories(tmp);
    std::ostringstream h;
    int fails = 0, checked = 0;
    double max_mm = tolerance_mm;
    for (const auto& r : rows) {
        if (!r.checked) continue;
        ++checked;
        fails += r.pass ? 0 : 1;
        max_mm = std::max(max_mm, r.worst_mm);
    }
    h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>oris validate: "
      << html_escape(library_path)
      << "</title>\n<style>body{font-family:sans-serif;margin:1.5em;background:#fafafa}"
         "table{border-collapse:collapse}td,th{padding:2px 8px;border-bottom:1px solid "
         "#ddd;font-size:13px;text-align:right}"
         ".entry{display:flex;gap:1em;align-items:flex-start;margin:1em "
         "0;padding:.5em;background:#fff;border:1px solid #ccc}"
         ".fail{color:#b00}.pass{color:#070}img{border:1px solid #999}</style></head><body>\n";
    h << "<h1>oris validate</h1><p>Library <code>" << html_escape(library_path)
      << "</code> on rig <code>" << html_escape(face.rig.id) << "</code>, tolerance "
      << fixed(tolerance_mm, 2) << " mm: <b>" << checked - fails << " of " << checked << " pass</b>"
      << (fails ? ", <span class=fail>" + std::to_string(fails) + " fail</span>" : "")
      << ". Worst entries first.</p>\n";
    // Bar chart of each entry's worst |residual|, with the tolerance line.
    const int bar_h = 14, label_w = 90, chart_w = 520;
    const int n = checked;
    h << "<h2>Worst residual per entry (mm)</h2>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\""
      << label_w + chart_w + 60 << "\" height=\"" << n * bar_h + 30
      << "\" font-size=\"11\" font-family=\"sans-serif\">\n";
    int y = 0;
    for (const auto& r : rows) {
        if (!r.checked) continue;
        const double w = chart_w * r.worst_mm / max_mm;
        h << "<text x=\"" << label_w - 4 << "\" y=\"" << y + 11 << "\" text-anchor=\"end\">"
          << html_escape(r.name) << "</text><rect x=\"" << label_w << "\" y=\"" << y + 2
          << "\" width=\"" << fixed(std::max(w, 0.5), 1) << "\" height=\"" << bar_h - 3
          << "\" fill=\"" << (r.pass ? "#4a9d4a" : "#c83c3c") << "\"/><text x=\"" << label_w + w + 4
          << "\" y=\"" << y + 11 << "\">" << fixed(r.worst_mm, 2) << " " << dim_name(r.worst_dim)
          << "</text>\n";
        y += bar_h;
    }
    const double tol_x = label_w + chart_w * tolerance_mm / max_mm;
    h << "<line x1=\"" << fixed(tol_x, 1) << "\" y1=\"0\" x2=\"" << fixed(tol_x, 1) << "\" y2=\"" << y
      << "\" stroke=\"#333\" stroke-dasharray=\"4 3\"/><text x=\"" << fixed(tol_x, 1) << "\" y=\""
      << y + 14 << "\" text-anchor=\"middle\">tolerance " << fixed(tolerance_mm, 2)
      << " mm</text>\n</svg>\n";
    h << "<h2>Entries</h2>\n";
    std::vector<glm::dvec3> posed;
    for (const auto& r : rows) {
        h << "<div class=entry><div><h3 class=" << (r.checked ? (r.pass ? "pass" : "fail") : "")
          << ">" << html_escape(r.name) << (r.viseme ? " (viseme)" : " (emotion)") << ": "
          << (r.checked ? (r.pass ? "pass" : "FAIL") : "not checked") << "</h3>";
        if (r.entry) {
            deformer.pose(r.entry->contractions, posed);
            h << "<img alt=\"front\" src=\""
              << png_data_uri(media::render_face(renderer, face, posed, render::View::Front, false), tmp)
              << "\"> <img alt=\"profile\" src=\""
              << png_data_uri(media::render_face(renderer, face, posed, render::View::Profile, false), tmp)
              << "\">";
        }
        h << "</div><div>";
        if (!r.checked) {
            h << "<p>" << html_escape(r.why) << "</p>";
        } else {
            h << "<table><tr><th>dimension</th><th>target mm</th><th>achieved mm</th><th>residual "
                 "mm</th></tr>";
            for (int i = 0; i < kLipDimCount; ++i) {
                const auto d = static_cast<LipDim>(i);
                if (!r.target[d]) continue;
                const bool bad = std::abs(*r.residual[d]) > tolerance_mm;
                h << "<tr" << (bad ? " class=fail" : "") << "><td style=\"text-align:left\">"
                  << dim_name(d) << "</td><td>" << fixed(*r.target[d], 2) << "</td><td>"
                  << fixed(*r.achieved[d], 2) << "</td><td>" << fixed(*r.residual[d], 2)
                  << "</td></tr>";
            }
            h << "</table>";
        }
        if (r.entry) {
            h << "<p style=\"font-size:12px\">contractions: ";
            bool any = false;
            for (int i = 0; i < kActuatorCount; ++i)
                if (r.entry->contractions[i] != 0) {
                    h << (any ? ", " : "") << kActuatorNames[static_cast<std::size_t>(i)] << " "
                      << fixed(r.entry->contractions[i], 2);
                    any = true;
                }
            h << (any ? "" : "none (rest)") << "</p>";
        }
        h << "</div></div>\n";
    }
    h << "</body></html>\n";
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    return h.str();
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
    cmd->callback([o, &report, &app, cmd] {
        const auto lib = library::read_library(o->library);
        const auto face = rig::load_rigged_face(o->rig);
        const rig::Deformer deformer(face.rig, face.mesh);
        const auto model = fit::make_lip_model(deformer);
        std::vector<Verdict> rows;
        std::vector<glm::dvec3> posed;
        auto check = [&](const library::LibraryEntry& e, const std::string& name, bool viseme) {
            Verdict v;
            v.name = name;
            v.viseme = viseme;
            v.entry = &e;
            std::optional<LipDimensions> target;
            if (e.target_normalised && any_value(*e.target_normalised))
                target = fit::denormalise(*e.target_normalised, model);
            else if (e.target_mm && any_value(*e.target_mm) && lib.rig_id == face.rig.id)
                target = e.target_mm;
            if (!target) {
                v.why = e.target_mm ? "targets in mm for rig '" + lib.rig_id +
                                          "' only: no normalised targets"
                                    : "no targets";
                rows.push_back(v);
                return;
            }
            deformer.pose(e.contractions, posed);
            v.achieved = rig::measure_lips(face.rig, posed, face.mesh.positions);
            v.target = *target;
            v.checked = true;
            v.pass = true;
            for (int i = 0; i < kLipDimCount; ++i) {
                const auto d = static_cast<LipDim>(i);
                if (!v.target[d]) continue;
                const double r = *v.achieved[d] - *v.target[d];
                v.residual[d] = r;
                if (std::abs(r) > v.worst_mm || (v.worst_mm == 0 && i == 0)) {
                    v.worst_mm = std::abs(r);
                    v.worst_dim = d;
                }
                if (!(std::abs(r) <= o->tolerance_mm)) v.pass = false;
            }
            rows.push_back(v);
        };
        for (int i = 0; i < library::kVisemeCount; ++i)
            check(lib.visemes[static_cast<std::size_t>(i)],
                  std::string(library::kVisemeCodes[static_cast<std::size_t>(i)]),
                  true);
        for (int i = 0; i < library::kEmotionCount; ++i)
            check(lib.emotions[static_cast<std::size_t>(i)],
                  std::string(library::kEmotionNames[static_cast<std::size_t>(i)]),
                  false);
        // Worst first; unchecked entries last.
        std::stable_sort(rows.begin(), rows.end(), [](const Verdict& a, const Verdict& b) {
            if (a.checked != b.checked) return a.checked;
            return a.worst_mm > b.worst_mm;
        });
        int fails = 0, checked = 0;
        ordered_json entries = ordered_json::array();
        report.lines.push_back("validate " + o->library + " on " + face.rig.id + " (tolerance " +
                               fixed(o->tolerance_mm, 2) + " mm), worst first:");
        for (const auto& r : rows) {
            ordered_json j = {{"name", r.name},
                              {"kind", r.viseme ? "viseme" : "emotion"},
                              {"checked", r.checked}};
            if (r.checked) {
                ++checked;
                fails += r.pass ? 0 : 1;
                j["pass"] = r.pass;
                j["worst_dim"] = dim_name(r.worst_dim);
                j["worst_residual_mm"] = r.worst_mm;
                j["target_mm"] = jsonio::lip_dims_to_json(r.target, "target_mm");
                j["achieved_mm"] = jsonio::lip_dims_to_json(r.achieved, "achieved_mm");
                j["residual_mm"] = jsonio::lip_dims_to_json(r.residual, "residual_mm");
                char b[200];
                std::snprintf(b,
                              sizeof b,
                              "  %-10s %-4s worst %-16s %7.3f mm",
                              r.name.c_str(),
                              r.pass ? "ok" : "FAIL",
                              dim_name(r.worst_dim).c_str(),
                              r.worst_mm);
                report.lines.push_back(b);
            } else {
                j["reason"] = r.why;
            }
            entries.push_back(j);
        }
        const int unchecked = static_cast<int>(rows.size()) - checked;
        report.lines.push_back(std::to_string(checked - fails) + " of " + std::to_string(checked) +
                               " pass, " + std::to_string(fails) + " fail, " +
                               std::to_string(unchecked) + " without targets");
        if (!o->html.empty()) {
            const std::string page =
                html_report(rows, o->library, face, o->tolerance_mm, o->width, o->height);
            write_file_atomically(o->html, [&](std::ostream& os) { os << page; });
            report.lines.push_back("wrote " + o->html);
        }
        report.summary = {
            {"command", "validate"},
            {"library", o->library},
            {"rig", face.rig.id},
            {"tolerance_mm", o->tolerance_mm},
            {"checked", checked},
            {"passed", checked - fails},
            {"failed", fails},
            {"unchecked", unchecked},
            {"all_pass", fails == 0},
            {"report", o->html.empty() ? ordered_json(nullptr) : ordered_json(o->html)},
            {"entries", entries}};
        if (fails > 0) report.exit_code = 3;  // validation failed: a result, not an error
    });
}

const CommandRegistrar kFitRegistrar(60, add_fit_command);
const CommandRegistrar kRefitRegistrar(61, add_refit_command);
const CommandRegistrar kValidateRegistrar(62, add_validate_command);

}  // namespace
}  // namespace oris::cli
