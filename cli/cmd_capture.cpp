// oris capture: reference video in, lip track (and per-phone key postures) out.

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "capture/capture.h"
#include "capture/key_postures.h"
#include "speech/labels.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "rig/track_io.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/text.h"

namespace oris::cli {
namespace {

// Work longer than this many frames gets a progress bar on stderr (10 s of 25 fps video, or 5 s
// with an overlay, which decodes the video twice): a few seconds of waiting.
constexpr int kProgressMinFrames = 250;

}  // namespace

void add_capture_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "capture", "measure the lips of a reference video frame by frame (dlib landmarks or painted lips)");
    struct Opts {
        std::string video, out, model = capture::kDefaultModelPath, profile, lip_colour, overlay;
        std::string transcript, transcript_kind = "auto", dictionary = speech::kDefaultDictionaryPath, targets;
        double mm_per_px = 0, profile_mm_per_px = 0, eye_mm = capture::kDefaultEyeCornerDistanceMm;
        double colour_tolerance = 20.0, smooth_cutoff = 0, smooth_beta = -1;
        int redetect_every = capture::kDefaultRedetectEvery, search_every = capture::kDefaultSearchEvery, neutral_frames = 5;
        bool neutral_closed = false;
        std::string neutral = capture::to_string(capture::CaptureOptions{}.neutral);
        std::string refine_lips = capture::to_string(capture::CaptureOptions{}.refine_lips);
        bool no_smooth = false, quiet = false, lip_closure = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("video", o->video, "video file (MPEG, MP4, AVI, ...), an image, or an image pattern like f%04d.png")->required();
    cmd->add_option("-o,--output", o->out, "lip track: .json (everything) or .tsv (one row a frame)")->required();
    cmd->add_option("--model", o->model, "dlib 68-point landmark model")->capture_default_str();
    cmd->add_option("--mm-per-px", o->mm_per_px, "millimetres per pixel at the lips (default: from the face scale)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--eye-distance-mm", o->eye_mm, "assumed outer-eye-corner distance for the scale, mm")
        ->capture_default_str()->check(CLI::Range(40.0, 150.0));
    cmd->add_option("--profile", o->profile, "synchronised side view against a plain background: measures protrusion");
    cmd->add_option("--profile-mm-per-px", o->profile_mm_per_px, "mm per pixel of the profile view (default: --mm-per-px)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--lip-colour", o->lip_colour, "painted-lip mode: lip paint colour (#rrggbb, r,g,b or blue, green, ...)");
    cmd->add_option("--colour-tolerance", o->colour_tolerance, "painted-lip mode: hue difference accepted as paint, degrees")
        ->capture_default_str()->check(CLI::Range(0.5, 90.0));
    cmd->add_option("--overlay", o->overlay, "also write the video with contour, landmarks and dimensions drawn (.mp4, .avi)");
    cmd->add_option("--transcript", o->transcript, "timed transcript: any format oris animate reads (GRID .align words, `start end label` TSV in seconds, "
                    "HTK .lab, TextGrid, MFA JSON)");
    cmd->add_option("--transcript-kind", o->transcript_kind, "auto, words or phones (auto: .align and words-only tiers = words; "
                    "else phones when every label is an ARPAbet phone)")
        ->capture_default_str()->check(CLI::IsMember({"auto", "words", "phones"}));
    cmd->add_option("--dictionary", o->dictionary, "CMU pronouncing dictionary for word transcripts")->capture_default_str();
    cmd->add_option("--targets", o->targets, "write per-phone key postures (targets.json; needs --transcript)");
    cmd->add_option("--redetect-every", o->redetect_every, "confirm the tracked face with the detector every N frames")
        ->capture_default_str()->check(CLI::Range(1, 100000));
    cmd->add_option("--search-every", o->search_every,
                    "while no face is found, search every N frames (the skipped ones are tracked back from a find)")
        ->capture_default_str()->check(CLI::Range(1, 100000));
    cmd->add_option("--neutral", o->neutral,
                    "neutral frames: closed (the run of frames with the lips least open) or first-frames")
        ->capture_default_str()->check(CLI::IsMember({"closed", "first-frames"}));
    cmd->add_flag("--neutral-closed", o->neutral_closed, "the same as --neutral closed (the default)");
    cmd->add_option("--refine-lips", o->refine_lips,
                    "move lip landmarks onto the lip-colour edge: off, on (= inner,corners), all, or a list of "
                    "inner, corners, outer")
        ->capture_default_str();
    cmd->add_option("--neutral-frames", o->neutral_frames, "valid frames averaged as the neutral posture")
        ->capture_default_str()->check(CLI::Range(1, 100000));
    cmd->add_option("--smooth-cutoff", o->smooth_cutoff, "One Euro filter: cut-off when still, Hz (default 4)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--smooth-beta", o->smooth_beta, "One Euro filter: cut-off rise per face scale per second (default 20)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--no-smooth", o->no_smooth, "no temporal filtering of the landmarks");
    cmd->add_flag("--lip-closure", o->lip_closure,
                  "close the inner lips (openness 0) where the picture between them shows only lip, and take "
                  "dlib's gap there off the other frames (off by default)");
    cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
    cmd->callback([o, &report] {
        const std::string ext = lower_extension(o->out);
        if (ext != ".json" && ext != ".tsv")
            throw InvalidInput("-o: '" + o->out + "': expected a .json or .tsv file");
        if (!o->targets.empty() && o->transcript.empty())
            throw InvalidInput("--targets: needs --transcript (key postures are cut by the transcript)");
        if (!o->targets.empty() && lower_extension(o->targets) != ".json")
            throw InvalidInput("--targets: '" + o->targets + "': expected a .json file");
        if (!o->overlay.empty() && lower_extension(o->overlay) != ".mp4" && lower_extension(o->overlay) != ".avi")
            throw InvalidInput("--overlay: '" + o->overlay + "': expected a .mp4 or .avi file");

        capture::CaptureOptions opt;
        opt.model = o->model;
        if (o->mm_per_px > 0) opt.mm_per_px = o->mm_per_px;
        if (o->profile_mm_per_px > 0) opt.profile_mm_per_px = o->profile_mm_per_px;
        opt.eye_corner_distance_mm = o->eye_mm;
        opt.smooth = !o->no_smooth;
        if (o->smooth_cutoff > 0) opt.smooth_min_cutoff_hz = o->smooth_cutoff;
        if (o->smooth_beta >= 0) opt.smooth_beta = o->smooth_beta;
        opt.redetect_every = o->redetect_every;
        opt.search_every = o->search_every;
        opt.neutral_frames = o->neutral_frames;
        opt.neutral = o->neutral_closed ? capture::NeutralChoice::Closed : capture::parse_neutral_choice(o->neutral);
        opt.refine_lips = capture::parse_lip_refinement(o->refine_lips);
        opt.lip_closure = o->lip_closure;
        opt.colour_tolerance_deg = o->colour_tolerance;
        if (!o->lip_colour.empty()) opt.lip_colour = capture::parse_lip_colour(o->lip_colour);
        if (!o->profile.empty()) opt.profile = o->profile;
        if (!o->overlay.empty()) opt.overlay = o->overlay;
        opt.validate();

        // The transcript is read before the video so a bad transcript fails fast.
        std::vector<speech::TimedLabel> phones;
        if (!o->transcript.empty())
            phones = speech::read_phone_segments(o->transcript,
                                                 o->transcript_kind == "words"    ? speech::LabelKind::Words
                                                 : o->transcript_kind == "phones" ? speech::LabelKind::Phones
                                                                                  : speech::LabelKind::Auto,
                                                 o->dictionary);

        int last_percent = -1;
        const bool quiet = o->quiet;
        capture::ProgressFn progress = [&last_percent, quiet](int done, int total) {
            if (quiet || total < kProgressMinFrames) return;
            const int percent = std::min(100, 100 * done / total);
            if (percent == last_percent) return;
            last_percent = percent;
            constexpr int kBar = 40;
            const int filled = percent * kBar / 100;
            std::fprintf(stderr, "\rcapture [%s%s] %3d%%", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                         std::string(static_cast<std::size_t>(kBar - filled), '.').c_str(), percent);
            if (percent == 100) std::fprintf(stderr, "\n");
            std::fflush(stderr);
        };

        capture::CaptureStats stats;
        const LipTrack track = capture::capture_video(o->video, opt, &stats, progress);
        write_lip_track(o->out, track);

        double wmin = 1e300, wmax = -1e300;
        for (const auto& f : track.frames)
            if (f.valid && f.mm[LipDim::Width]) {
                wmin = std::min(wmin, *f.mm[LipDim::Width]);
                wmax = std::max(wmax, *f.mm[LipDim::Width]);
            }
        report.summary = {{"command", "capture"},
                          {"video", o->video},
                          {"output", o->out},
                          {"frames", stats.frames},
                          {"valid", stats.valid},
                          {"valid_fraction", stats.frames ? double(stats.valid) / stats.frames : 0.0},
                          {"detector_runs", stats.detector_runs},
                          {"lost", stats.lost},
                          {"seconds", stats.seconds},
                          {"frames_per_second", stats.seconds > 0 ? stats.frames / stats.seconds : 0.0},
                          {"fps", track.fps},
                          {"mm_per_px", track.mm_per_px},
                          {"scale_source", track.scale_source},
                          {"face_scale_px", track.face_scale_px},
                          {"width_mm_range", {wmin, wmax}},
                          {"neutral_mm", jsonio::lip_dims_to_json(track.neutral_mm, "neutral_mm")},
                          {"neutral_method", track.neutral_method},
                          {"lip_refinement", track.lip_refinement},
                          {"lip_closure", track.lip_closure}};
        if (!o->overlay.empty()) report.summary["overlay"] = o->overlay;
        std::ostringstream line;
        line.setf(std::ios::fixed);
        line.precision(1);
        line << "wrote " << o->out << ": " << stats.valid << " of " << stats.frames << " frames valid, width "
             << wmin << "-" << wmax << " mm, " << (stats.seconds > 0 ? stats.frames / stats.seconds : 0.0)
             << " frames/s";
        report.lines.push_back(line.str());
        if (!o->overlay.empty()) report.lines.push_back("wrote " + o->overlay);

        if (!o->transcript.empty()) {
            const auto keys = capture::key_postures(track, phones);
            const auto targets = capture::pool_targets(track, keys);
            nlohmann::ordered_json segs = nlohmann::ordered_json::array();
            for (const auto& k : keys) {
                nlohmann::ordered_json s = {{"phone", k.segment.label}, {"start_s", k.segment.start_s},
                                            {"end_s", k.segment.end_s}};
                if (k.frame) {
                    const auto& f = track.frames[static_cast<std::size_t>(*k.frame)];
                    s["frame"] = *k.frame;
                    s["time_s"] = f.time_s;
                    s["mm"] = jsonio::lip_dims_to_json(f.mm, "mm");
                } else {
                    s["frame"] = nullptr;
                }
                segs.push_back(s);
            }
            report.summary["segments"] = segs;
            report.summary["phones"] = static_cast<int>(targets.size());
            if (!o->targets.empty()) {
                capture::write_targets(o->targets, track, targets);
                report.summary["targets"] = o->targets;
                report.lines.push_back("wrote " + o->targets + ": " + std::to_string(targets.size()) + " phones");
            }
            for (const auto& t : targets) {
                std::ostringstream s;
                s.setf(std::ios::fixed);
                s.precision(1);
                s << "  " << t.phone << ": n=" << t.samples << " width " << t.mean_mm[LipDim::Width].value_or(0)
                  << " openness " << t.mean_mm[LipDim::Openness].value_or(0) << " mm";
                report.lines.push_back(s.str());
            }
        }
    });
}

namespace {
const CommandRegistrar kCaptureRegistrar(50, add_capture_command);
}  // namespace

}  // namespace oris::cli
