// oris library starter / check: the hand-authored starter library of a rig, and the check that
// every viseme's lips move the way its phoneme needs.

#include <cstdio>

#include "cli/common.h"
#include "cli/registry.h"
#include "library/animate.h"
#include "library/check.h"
#include "library/eyes.h"
#include "library/posture.h"
#include "library/starter.h"
#include "library/tongue.h"
#include "library/viseme_library.h"
#include "produce/pose.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"

namespace oris::cli {
namespace {

// The library check as a JSON row per viseme and a text line per viseme that has a requirement.
void check_report(const library::LibraryCheck& check,
                  nlohmann::ordered_json& rows,
                  std::vector<std::string>& lines) {
    for (const auto& v : check.visemes) {
        const std::string code(library::kVisemeCodes[static_cast<std::size_t>(v.code)]);
        const std::string requirement(library::requirement_name(v.requirement));
        rows[code] = {{"requirement", requirement},
                      {"pass", v.check.pass},
                      {"check", v.check.what},
                      {"lips", lip_mm_json(v.mm)}};
        if (v.requirement != library::LipRequirement::None) {
            char b[160];
            std::snprintf(b,
                          sizeof b,
                          "  %-3s %-22s %-4s %s",
                          code.c_str(),
                          requirement.c_str(),
                          v.check.pass ? "ok" : "FAIL",
                          v.check.what.c_str());
            lines.push_back(b);
        }
    }
}

}  // namespace

int parse_viseme(const std::string& code) {
    if (code.empty()) return 0;
    const int v = library::viseme_index(code);
    if (v < 0)
        throw InvalidInput("--viseme: '" + code + "' is not a DECtalk code (e.g. aa, m, uw, _)");
    return v;
}

void add_library_command(CLI::App& app, Report& report) {
    auto* lib_cmd = app.add_subcommand(
        "library", "viseme libraries: make the starter library, check a library");
    lib_cmd->require_subcommand(1);

    auto* starter = lib_cmd->add_subcommand(
        "starter", "write the hand-authored starter library of a rig (docs/model.md 7.3, 8.3 recipes)");
    struct StarterOpts {
        std::string rig, out;
    };
    auto so = std::make_shared<StarterOpts>();
    starter->add_option("--rig", so->rig, "rig file")->required()->check(CLI::ExistingFile);
    starter->add_option("-o,--output", so->out, "library file to write (JSON)")->required();
    starter->callback([so, &report] {
        const auto face = rig::load_rigged_face(so->rig);
        const rig::Deformer deformer(face.rig, face.mesh);
        const auto lib = library::starter_library(deformer);
        library::write_library(so->out, lib);
        const int failures = library::check_library(lib, face).failures;
        report.summary = {{"command", "library starter"},
                          {"output", so->out},
                          {"rig", face.rig.id},
                          {"visemes", library::kVisemeCount},
                          {"emotions", library::kEmotionCount},
                          {"failed_checks", failures}};
        report.lines.push_back("wrote " + so->out + " (56 visemes, 6 emotions for rig " +
                               face.rig.id + ")");
        report.lines.push_back(std::to_string(failures) +
                               " viseme lip checks failed (oris library check for details)");
    });

    auto* check = lib_cmd->add_subcommand(
        "check", "pose every viseme on a rig and check its lips (closed, tucked, rounded, open)");
    struct CheckOpts {
        std::string library, rig;
        bool strict = false;
    };
    auto co = std::make_shared<CheckOpts>();
    check->add_option("--library", co->library, "library file")
        ->required()
        ->check(CLI::ExistingFile);
    check->add_option("--rig", co->rig, "rig file")->required()->check(CLI::ExistingFile);
    check->add_flag("--strict", co->strict, "exit 1 when any check fails");
    check->callback([co, &report] {
        const auto lib = library::read_library(co->library);
        const auto face = rig::load_rigged_face(co->rig);
        const auto checked = library::check_library(lib, face);
        const int failures = checked.failures;
        nlohmann::ordered_json rows = nlohmann::ordered_json::object();
        std::vector<std::string> lines;
        check_report(checked, rows, lines);
        report.summary = {{"command", "library check"},
                          {"library", co->library},
                          {"rig", face.rig.id},
                          {"failed_checks", failures},
                          {"visemes", rows}};
        report.lines.push_back("lip checks of " + co->library + " on " + face.rig.id + ":");
        for (auto& l : lines) report.lines.push_back(l);
        report.lines.push_back(std::to_string(failures) + " failed");
        if (co->strict && failures > 0)
            throw InvalidInput(co->library + ": " + std::to_string(failures) +
                               " viseme lip checks failed");
    });

    auto* pose = lib_cmd->add_subcommand(
        "pose",
        "a static posture from a library: a viseme, an emotion, or both blended (png or mesh)");
    struct PoseOpts {
        std::string library, rig, viseme, emotion, out, view = "front";
        double speech_weight = 1.0;
        int width = 640, height = 480;
        bool no_parts = false;
    };
    auto po = std::make_shared<PoseOpts>();
    pose->add_option("--library", po->library, "library file")
        ->required()
        ->check(CLI::ExistingFile);
    pose->add_option("--rig", po->rig, "rig file")->required()->check(CLI::ExistingFile);
    pose->add_option("--viseme", po->viseme, "DECtalk code, e.g. ah (default: rest)");
    pose->add_option("--emotion", po->emotion, "emotion and weight, e.g. happiness:0.7");
    pose->add_option("--speech-weight", po->speech_weight, "viseme weight w_V")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    pose->add_option("-o,--output", po->out, "output .png, .obj, .ply, .off or .stl")->required();
    pose->add_option("--view", po->view, "front, profile or three-quarter")->capture_default_str();
    pose->add_flag("--no-parts", po->no_parts, "images: leave out the teeth, gums, tongue and eyes");
    pose->add_option("--width", po->width, "image width")
        ->capture_default_str()
        ->check(CLI::Range(16, 8192));
    pose->add_option("--height", po->height, "image height")
        ->capture_default_str()
        ->check(CLI::Range(16, 8192));
    pose->callback([po, &report] {
        const int code = parse_viseme(po->viseme);
        const auto mood =
            po->emotion.empty() ? library::EmotionTrack{} : library::parse_emotion(po->emotion);
        const auto view = render::parse_view(po->view);
        const std::string ext = lower_extension(po->out);
        if (ext != ".png" && ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl")
            throw InvalidInput("-o: '" + po->out +
                               "': expected a .png, .obj, .ply, .off or .stl file");
        const auto lib = library::read_library(po->library);
        const auto face = rig::load_rigged_face(po->rig);
        const Activations a = library::posture(lib, face.rig, code, mood, po->speech_weight);
        produce::PoseChannels channels;
        channels.tongue = library::tongue_posture(code);
        channels.eyes = library::posture_channels(code, mood, po->speech_weight);
        std::optional<rig::MouthParts> parts;
        if (ext == ".png" && !po->no_parts) parts = produce::bundled_mouth_parts(face, samples_dir());
        if (parts) channels.parts = &*parts;
        const auto lips = produce::write_pose(face, a, po->out, {view, false, po->width, po->height}, channels);
        report.summary = {
            {"command", "library pose"},
            {"output", po->out},
            {"viseme", std::string(library::kVisemeCodes[static_cast<std::size_t>(code)])},
            {"contractions", contractions_json(a)},
            {"lips", lip_json(lips, face.rig.face_scale_mm)}};
        report.lines.push_back("wrote " + po->out);
    });

    auto* sheet = lib_cmd->add_subcommand(
        "sheet", "a contact sheet of all 56 visemes or all six emotions of a library");
    struct SheetOpts {
        std::string library, rig, what = "visemes", emotion, out;
        int size = 240, columns = 8;
        bool no_parts = false;
    };
    auto so2 = std::make_shared<SheetOpts>();
    sheet->add_option("--library", so2->library, "library file")
        ->required()
        ->check(CLI::ExistingFile);
    sheet->add_option("--rig", so2->rig, "rig file")->required()->check(CLI::ExistingFile);
    sheet->add_option("--what", so2->what, "visemes or emotions")->capture_default_str();
    sheet->add_option(
        "--emotion", so2->emotion, "blend every viseme with this emotion, e.g. happiness:0.5");
    sheet->add_option("-o,--output", so2->out, "PNG to write")->required();
    sheet->add_flag("--no-parts", so2->no_parts, "leave out the teeth, gums, tongue and eyes");
    sheet->add_option("--size", so2->size, "tile size in pixels")
        ->capture_default_str()
        ->check(CLI::Range(64, 1024));
    sheet->add_option("--columns", so2->columns, "tiles per row")
        ->capture_default_str()
        ->check(CLI::Range(1, 64));
    sheet->callback([so2, &report] {
        if (so2->what != "visemes" && so2->what != "emotions")
            throw InvalidInput("--what: '" + so2->what + "': expected visemes or emotions");
        const auto mood =
            so2->emotion.empty() ? library::EmotionTrack{} : library::parse_emotion(so2->emotion);
        const auto lib = library::read_library(so2->library);
        const auto face = rig::load_rigged_face(so2->rig);
        std::optional<rig::MouthParts> parts;
        if (!so2->no_parts) parts = produce::bundled_mouth_parts(face, samples_dir());
        const auto sheet_image = produce::library_sheet(
            lib,
            face,
            so2->what == "visemes" ? produce::SheetContent::Visemes : produce::SheetContent::Emotions,
            mood,
            so2->size,
            so2->columns,
            parts ? &*parts : nullptr);
        render::write_png(so2->out, sheet_image.image);
        report.summary = {{"command", "library sheet"},
                          {"output", so2->out},
                          {"what", so2->what},
                          {"tiles", sheet_image.tiles}};
        report.lines.push_back("wrote " + so2->out + " (" + std::to_string(sheet_image.tiles) + " " +
                               so2->what + ")");
    });
}

namespace {
const CommandRegistrar kLibraryRegistrar(40, add_library_command);
}  // namespace

}  // namespace oris::cli
