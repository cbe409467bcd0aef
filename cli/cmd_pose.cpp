// oris pose / oris measure: pose a rigged face, write a mesh or an image, print lip dimensions.

#include <string>

#include "cli/common.h"
#include "cli/registry.h"
#include "library/eyes.h"
#include "library/posture.h"
#include "library/tongue.h"
#include "produce/pose.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"

namespace oris::cli {
namespace {

std::string dims_text(const nlohmann::ordered_json& lips) {
    std::string s;
    for (auto it = lips["mm"].begin(); it != lips["mm"].end(); ++it)
        s += "  " + it.key() + " = " + fixed(it.value().get<double>(), 2) + '\n';
    return s;
}

}  // namespace

void add_pose_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("pose", "pose a rigged face and write a mesh (obj, ply, off, stl) or an image (png)");
    struct Opts {
        std::string rig, set, out, view = "front", library, viseme, emotion;
        bool show_muscles = false, no_parts = false;
        int width = 640, height = 480;
        double speech_weight = 1.0;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--rig", o->rig, "rig file (from oris rig place)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--set", o->set, "contractions, e.g. zygomatic_major_l=0.8,jaw=0.4,blink_l=1,tongue_dental=1 (with --library: set on top)");
    cmd->add_option("--library", o->library, "viseme library: pose a viseme and/or an emotion from it")
        ->check(CLI::ExistingFile);
    cmd->add_option("--viseme", o->viseme, "with --library: DECtalk code, e.g. ah (default: rest)");
    cmd->add_option("--emotion", o->emotion, "with --library: emotion and weight, e.g. happiness:0.7");
    cmd->add_option("--speech-weight", o->speech_weight, "with --library: viseme weight w_V")
        ->capture_default_str()->check(CLI::Range(0.0, 1.0));
    cmd->add_option("-o,--output", o->out, "output .png, .obj, .ply, .off or .stl")->required();
    cmd->add_option("--view", o->view, "front, profile or three-quarter (images)")->capture_default_str();
    cmd->add_flag("--show-muscles", o->show_muscles, "draw each muscle from attachment to insertion (images)");
    cmd->add_flag("--no-parts", o->no_parts, "images: leave out the teeth, gums, tongue and eyes");
    cmd->add_option("--width", o->width, "image width")->capture_default_str()->check(CLI::Range(16, 8192));
    cmd->add_option("--height", o->height, "image height")->capture_default_str()->check(CLI::Range(16, 8192));
    cmd->callback([o, &report] {
        const std::string ext = lower_extension(o->out);
        const bool image = ext == ".png";
        if (!image && ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl")
            throw InvalidInput("-o: '" + o->out + "': expected a .png, .obj, .ply, .off or .stl file");
        const auto view = render::parse_view(o->view);  // checked before any work
        const auto face = rig::load_rigged_face(o->rig);
        Activations a;
        Channels extra;
        produce::PoseChannels channels;
        if (!o->library.empty()) {
            const int code = parse_viseme(o->viseme);
            const auto mood = o->emotion.empty() ? library::EmotionTrack{} : library::parse_emotion(o->emotion);
            a = library::posture(library::read_library(o->library), face.rig, code, mood, o->speech_weight);
            a = produce::set_on_top(a, parse_set(o->set, face.rig, &extra));
            channels.tongue = library::tongue_posture(code);
            channels.eyes = library::posture_channels(code, mood, o->speech_weight);
        } else {
            if (!o->viseme.empty() || !o->emotion.empty())
                throw InvalidInput("--viseme and --emotion need --library");
            a = parse_set(o->set, face.rig, &extra);
        }
        for (std::size_t k = 0; k < extra.eyes.size(); ++k)
            if (extra.eyes[k] != 0) channels.eyes[k] = extra.eyes[k];
        for (std::size_t k = 0; k < extra.tongue.size(); ++k)
            if (extra.tongue[k] != 0) channels.tongue[k] = extra.tongue[k];
        std::optional<rig::MouthParts> parts;
        if (image && !o->no_parts) parts = produce::bundled_mouth_parts(face, samples_dir());
        if (parts) channels.parts = &*parts;
        const auto lips = lip_json(
            produce::write_pose(face, a, o->out, {view, o->show_muscles, o->width, o->height}, channels),
            face.rig.face_scale_mm);
        const auto set = contractions_json(a);
        report.summary = {{"command", "pose"}, {"output", o->out}, {"contractions", set}, {"lips", lips}};
        report.lines.push_back("wrote " + o->out);
        report.lines.push_back(dims_text(lips));
    });
}

void add_measure_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("measure", "print the lip dimensions of a rigged face, at rest or posed");
    struct Opts {
        std::string rig, set;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--set", o->set, "contractions, e.g. orbicularis_oris=1");
    cmd->callback([o, &report] {
        const auto face = rig::load_rigged_face(o->rig);
        const Activations a = parse_set(o->set, face.rig);
        const auto lips = lip_json(produce::measure_pose(face, a), face.rig.face_scale_mm);
        report.summary = {{"command", "measure"}, {"rig", o->rig}, {"lips", lips}};
        report.lines.push_back("lip dimensions of " + face.rig.id + " (mm):");
        report.lines.push_back(dims_text(lips));
    });
}

namespace {
const CommandRegistrar kPoseRegistrar(20, add_pose_command);
const CommandRegistrar kMeasureRegistrar(30, add_measure_command);
}  // namespace

}  // namespace oris::cli
