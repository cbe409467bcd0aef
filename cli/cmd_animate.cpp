// oris animate: a timed transcript (+ emotion) through the viseme library to contraction curves,
// meshes, a rendered H.264 MP4 with the audio muxed in, and a lip-trajectory plot.

#include <filesystem>

#include "cli/arkit_targets.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "library/animate.h"
#include "library/morph_targets.h"
#include "library/viseme_library.h"
#include "produce/animate_to_video.h"
#include "produce/pose.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"
#include "speech/transcript.h"

namespace oris::cli {
void add_animate_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "animate",
        "animate a timed transcript with a viseme library: MP4, curves, meshes, lip plot");
    struct Opts {
        std::string library, rig, transcript, format, phone_set, audio, emotion, emotion_track, out,
            curves, meshes, plot, mode = "interpolate", interpolation = "cubic", view = "front",
                                  dictionary, names = "dectalk", curves_format = "oris";
        double fps = 30, speech_weight = 1.0;
        int width = 640, height = 480;
        bool words = false, no_blinks = false;
        std::uint64_t blink_seed = 1;
        ArkitArgs arkit;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--library",
                    o->library,
                    "viseme library (JSON), e.g. samples/makehuman/starter_library.json")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option(
           "--transcript",
           o->transcript,
           "timed transcript: .lab (HTK), .TextGrid, .json (MFA or Rhubarb), .align (GRID), .tsv")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--format",
                    o->format,
                    "transcript format: lab, textgrid, mfa, rhubarb-tsv, rhubarb-json, align, tsv "
                    "(default: by extension)");
    cmd->add_option(
        "--phone-set", o->phone_set, "arpabet, timit, espeak or dectalk (default: detected)");
    cmd->add_flag(
        "--words", o->words, "the transcript holds words: expand them with the CMU dictionary");
    cmd->add_option("--dictionary",
                    o->dictionary,
                    "CMU-format pronouncing dictionary (default: pocketsphinx-en-us)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--audio", o->audio, "audio to mux into the MP4 (WAV or anything FFmpeg reads)")
        ->check(CLI::ExistingFile);
    cmd->add_option(
        "--emotion", o->emotion, "constant emotion, e.g. happiness:0.6 (several: a:0.3,b:0.2)");
    cmd->add_option("--emotion-track",
                    o->emotion_track,
                    "timed emotion track: lines 'time_s emotion weight'")
        ->check(CLI::ExistingFile);
    cmd->add_flag("--no-blinks", o->no_blinks, "no spontaneous blinks (on by default)");
    cmd->add_option("--blink-seed", o->blink_seed, "seed of the blink timing (the same seed, the same blinks)")
        ->capture_default_str();
    cmd->add_option("--speech-weight", o->speech_weight, "viseme weight w_V")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--fps", o->fps, "frames per second")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 240.0));
    cmd->add_option("--mode", o->mode, "interpolate, coarticulate or dynamics")
        ->capture_default_str();
    cmd->add_option("--interpolation", o->interpolation, "interpolate mode: linear or cubic")
        ->capture_default_str();
    cmd->add_option("-o,--output", o->out, "MP4 to write (H.264), or a glTF binary (.glb, the audio beside as .wav)");
    cmd->add_option("--curves-format", o->curves_format,
                    "--curves layout: oris (contractions, lips), oculus (15 viseme weights), arkit (Live Link Face CSV), rhubarb (mouth cues .json/.tsv)")
        ->capture_default_str();
    cmd->add_option("--names", o->names, "-o .glb: named targets besides the muscles: dectalk, oculus, arkit, all")
        ->capture_default_str();
    add_arkit_options(cmd, o->arkit);
    cmd->add_option("--curves", o->curves, "CSV of per-frame contractions and lip dimensions");
    cmd->add_option("--meshes", o->meshes, "folder for one OBJ per frame");
    cmd->add_option("--plot", o->plot, "PNG of width and openness over time with the phonemes");
    cmd->add_option("--view", o->view, "front, profile or three-quarter")->capture_default_str();
    cmd->add_option("--width", o->width, "video width")
        ->capture_default_str()
        ->check(CLI::Range(16, 4096));
    cmd->add_option("--height", o->height, "video height")
        ->capture_default_str()
        ->check(CLI::Range(16, 4096));
    cmd->callback([o, &report] {
        namespace fs = std::filesystem;
        if (o->out.empty() && o->curves.empty() && o->meshes.empty() && o->plot.empty())
            throw InvalidInput("animate: nothing to write: give -o, --curves, --meshes or --plot");
        if (!o->emotion.empty() && !o->emotion_track.empty())
            throw InvalidInput("animate: give --emotion or --emotion-track, not both");
        // every option is checked before any work
        library::AnimateOptions ao;
        ao.mode = library::parse_transition_mode(o->mode);
        ao.interpolation = library::parse_interpolation(o->interpolation);
        ao.fps = o->fps;
        ao.speech_weight = o->speech_weight;
        ao.blinks = !o->no_blinks;
        ao.blink.seed = o->blink_seed;
        const auto view = render::parse_view(o->view);
        speech::TranscriptOptions to;
        if (!o->format.empty()) to.format = speech::parse_transcript_format(o->format);
        if (!o->phone_set.empty()) to.phone_set = speech::parse_phone_set(o->phone_set);
        if (o->words) to.level = speech::TranscriptLevel::Words;
        std::optional<speech::PronouncingDictionary> dict;
        if (!o->dictionary.empty()) {
            dict = speech::PronouncingDictionary::read(o->dictionary);
            to.dictionary = &*dict;
        }
        const library::EmotionTrack mood =
            !o->emotion_track.empty() ? library::read_emotion_track(o->emotion_track)
            : !o->emotion.empty()     ? library::parse_emotion(o->emotion)
                                      : library::EmotionTrack{};

        const auto curves_format = produce::parse_curves_format(o->curves_format);  // checked early
        const auto name_set = library::parse_name_set(o->names);
        const auto lib = library::read_library(o->library);
        const auto face = rig::load_rigged_face(o->rig);
        const auto timeline = speech::read_transcript(o->transcript, to);
        produce::AnimateOutputs out;
        std::optional<author::ArkitShapes> arkit;
        if (lower_extension(o->out) == ".glb") {
            out.glb = o->out;
            auto named = named_targets(name_set, lib, face, o->arkit);
            out.glb_targets = std::move(named.entries);
            arkit = std::move(named.arkit);
            if (arkit) out.glb_mesh_extras_json = R"({"arkit": )" + arkit->json() + "}";
            if (!o->audio.empty()) out.audio = produce::AudioTrack{o->audio, {}, 0};
            out.glb_parts = produce::bundled_mouth_parts(face, samples_dir());
        } else if (!o->out.empty()) {
            out.video = produce::VideoRequest{o->out, o->width, o->height, view, {}, {}};
            out.video->parts = produce::bundled_mouth_parts(face, samples_dir());
            if (!o->audio.empty()) out.video->audio = produce::AudioTrack{o->audio, {}, 0};
        }
        out.curves = o->curves;
        out.curves_format = curves_format;
        if (curves_format == produce::CurvesFormat::Arkit && !o->curves.empty()) {
            if (!arkit) arkit = arkit_shapes(face, o->arkit);
            out.arkit_shapes = arkit->made();
        }
        out.curve_columns = produce::CurveColumns::ContractionsAndLipDimensions;
        out.meshes = o->meshes;
        out.plot = o->plot;
        out.plot_title = "lip trajectory: " + fs::path(o->transcript).filename().string() + " (" +
                         o->mode + ")";
        const auto r = produce::animate_to_video(timeline, lib, face, mood, ao, out);

        nlohmann::ordered_json outputs = r.written;
        report.summary = {{"command", "animate"},
                          {"frames", r.frames},
                          {"fps", o->fps},
                          {"duration_s", static_cast<double>(r.frames) / o->fps},
                          {"transcript_s", timeline.end_s()},
                          {"phones", timeline.phones.size()},
                          {"mode", o->mode},
                          {"outputs", outputs}};
        if (r.max_bilabial_openness_mm)
            report.summary["max_bilabial_openness_mm"] = *r.max_bilabial_openness_mm;
        if (lib.rig_id != face.rig.id)
            report.lines.push_back("note: the library was made for rig '" + lib.rig_id +
                                   "', animating '" + face.rig.id + "'");
        report.lines.push_back(std::to_string(r.frames) + " frames at " + general(o->fps) +
                               " fps (" + general(timeline.end_s()) + " s, " +
                               std::to_string(timeline.phones.size()) + " phones, mode " + o->mode +
                               ")");
        for (const auto& w : r.written) report.lines.push_back("wrote " + w);
        if (arkit) report_arkit(*arkit, report, curves_format == produce::CurvesFormat::Arkit && !o->curves.empty());
    });
}

namespace {
const CommandRegistrar kAnimateRegistrar(50, add_animate_command);
}  // namespace

}  // namespace oris::cli
