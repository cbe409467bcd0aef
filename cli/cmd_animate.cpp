// oris animate: a timed transcript (+ emotion) through the viseme library to contraction curves,
// meshes, a rendered H.264 MP4 with the audio muxed in, and a lip-trajectory plot.

#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli/common.h"
#include "media/plot.h"
#include "cli/registry.h"
#include "media/video_encoder.h"
#include "library/animate.h"
#include "library/starter.h"
#include "speech/transcript.h"
#include "library/viseme_library.h"
#include "rig/measure.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"

namespace oris::cli {
void add_animate_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "animate",
        "animate a timed transcript with a viseme library: MP4, curves, meshes, lip plot");
    struct Opts {
        std::string library, rig, transcript, format, phone_set, audio, emotion, emotion_track, out,
            curves, meshes, plot, mode = "interpolate", interpolation = "cubic", view = "front",
                                  dictionary;
        double fps = 30, speech_weight = 1.0;
        int width = 640, height = 480;
        bool words = false;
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
    cmd->add_option("-o,--output", o->out, "MP4 to write (H.264)");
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

        const auto lib = library::read_library(o->library);
        const auto face = rig::load_rigged_face(o->rig);
        const auto timeline = speech::read_transcript(o->transcript, to);
        ao.limits = library::rig_limits(face.rig);
        const auto frames = library::animate(timeline, lib, mood, ao);
        const rig::Deformer deformer(face.rig, face.mesh);

        std::vector<std::string> written;
        std::vector<glm::dvec3> posed;
        std::vector<LipDimensions> dims(frames.size());
        std::unique_ptr<render::Renderer> renderer;
        std::unique_ptr<media::VideoEncoder> video;
        fs::path video_tmp;
        if (!o->out.empty()) {
            video_tmp = fs::path(o->out);
            video_tmp.replace_extension(".tmp" + fs::path(o->out).extension().string());
            renderer =
                std::make_unique<render::Renderer>(o->width, o->height);  // one for all frames
            std::optional<fs::path> audio;
            if (!o->audio.empty()) audio = o->audio;
            video = std::make_unique<media::VideoEncoder>(video_tmp, o->width, o->height, o->fps, audio);
        }
        if (!o->meshes.empty()) fs::create_directories(o->meshes);
        try {
            for (std::size_t i = 0; i < frames.size(); ++i) {
                deformer.pose(frames[i].contractions, posed);
                dims[i] = rig::measure_lips(face.rig, posed, face.mesh.positions);
                if (video) video->add(media::render_face(*renderer, face, posed, view, false));
                if (!o->meshes.empty()) {
                    char name[32];
                    std::snprintf(name, sizeof name, "frame_%05zu.obj", i);
                    rig::write_mesh(fs::path(o->meshes) / name, face.mesh, posed);
                }
            }
            if (video) {
                video->finish();
                video.reset();
                std::error_code ec;
                fs::rename(video_tmp, o->out, ec);
                if (ec) throw IoError(o->out + ": cannot rename temporary file: " + ec.message());
                written.push_back(o->out);
            }
        } catch (...) {
            video.reset();
            std::error_code ignored;
            if (!video_tmp.empty()) fs::remove(video_tmp, ignored);
            throw;
        }
        if (!o->meshes.empty()) written.push_back(o->meshes);

        if (!o->curves.empty()) {
            write_file_atomically(o->curves, [&](std::ostream& out) {
                out << "time_s";
                for (auto n : kActuatorNames) out << ',' << n;
                for (auto n : kLipDimNames) out << ',' << n << "_mm";
                out << '\n';
                for (std::size_t i = 0; i < frames.size(); ++i) {
                    out << general(frames[i].time_s);
                    for (int p = 0; p < kActuatorCount; ++p)
                        out << ',' << general(frames[i].contractions[p]);
                    for (int d = 0; d < kLipDimCount; ++d) {
                        const auto& v = dims[i].mm[static_cast<std::size_t>(d)];
                        out << ',';
                        if (v && std::isfinite(*v)) out << general(*v);
                    }
                    out << '\n';
                }
            });
            written.push_back(o->curves);
        }
        if (!o->plot.empty()) {
            std::vector<double> times;
            media::PlotSeries w{"width mm", {40, 90, 200}, {}}, h{"openness mm", {210, 50, 40}, {}};
            for (std::size_t i = 0; i < frames.size(); ++i) {
                times.push_back(frames[i].time_s);
                w.values.push_back(dims[i][LipDim::Width].value_or(NAN));
                h.values.push_back(dims[i][LipDim::Openness].value_or(NAN));
            }
            std::vector<media::PlotLabel> labels;
            for (const auto& p : timeline.phones)
                labels.push_back(
                    {p.start_s,
                     p.end_s,
                     p.code == 0
                         ? std::string("_")
                         : std::string(library::kVisemeCodes[static_cast<std::size_t>(p.code)])});
            const std::string title =
                "lip trajectory: " + fs::path(o->transcript).filename().string() + " (" + o->mode +
                ")";
            const auto img = media::plot_lips(times, {w, h}, labels, title);
            render::write_png(o->plot, img);
            written.push_back(o->plot);
        }

        // the closures the animation made, for the report
        double worst_closure = -INFINITY;
        for (const auto& p : timeline.phones) {
            if (!library::is_closure_code(p.code) || p.code == library::viseme_index("f") ||
                p.code == library::viseme_index("v"))
                continue;
            const double t = (p.start_s + p.end_s) / 2;
            const auto i =
                std::min(frames.size() - 1, static_cast<std::size_t>(std::lround(t * o->fps)));
            worst_closure = std::max(worst_closure, dims[i][LipDim::Openness].value_or(NAN));
        }
        nlohmann::ordered_json outputs = written;
        report.summary = {{"command", "animate"},
                          {"frames", frames.size()},
                          {"fps", o->fps},
                          {"duration_s", static_cast<double>(frames.size()) / o->fps},
                          {"transcript_s", timeline.end_s()},
                          {"phones", timeline.phones.size()},
                          {"mode", o->mode},
                          {"outputs", outputs}};
        if (std::isfinite(worst_closure))
            report.summary["max_bilabial_openness_mm"] = worst_closure;
        if (lib.rig_id != face.rig.id)
            report.lines.push_back("note: the library was made for rig '" + lib.rig_id +
                                   "', animating '" + face.rig.id + "'");
        report.lines.push_back(std::to_string(frames.size()) + " frames at " + general(o->fps) +
                               " fps (" + general(timeline.end_s()) + " s, " +
                               std::to_string(timeline.phones.size()) + " phones, mode " + o->mode +
                               ")");
        for (const auto& w : written) report.lines.push_back("wrote " + w);
    });
}

namespace {
const CommandRegistrar kAnimateRegistrar(50, add_animate_command);
}  // namespace

}  // namespace oris::cli
