// oris say: text -> libespeak-ng speech with its own phoneme events -> viseme-library animation
// -> MP4 with the synthesised audio. oris align: recorded speech + text -> phone timings
// (pocketsphinx, capture/align.h). oris sync: align, then animate with that audio.

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "speech/align.h"
#include "cli/arkit_targets.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "speech/synth.h"
#include "library/animate.h"
#include "library/morph_targets.h"
#include "produce/animate_to_video.h"
#include "produce/pose.h"
#include "speech/transcript.h"
#include "library/viseme_library.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"

namespace oris::cli {
namespace {

namespace fs = std::filesystem;

struct AnimateArgs {
    std::string library, rig, emotion, view = "front", curves, names = "dectalk", curves_format = "oris";
    ArkitArgs arkit;
    double fps = 30;
    int width = 640, height = 480;
    bool no_blinks = false;
};

void add_animate_options(CLI::App* cmd, AnimateArgs& a) {
    cmd->add_option("--library", a.library, "viseme library (default: the rig's starter library)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--rig", a.rig, "rig file (default: samples/makehuman/rig.json)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--emotion", a.emotion, "constant emotion, e.g. happiness:0.6");
    cmd->add_flag("--no-blinks", a.no_blinks, "no spontaneous blinks (on by default)");
    cmd->add_option("--fps", a.fps, "frames per second")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 240.0));
    cmd->add_option("--view", a.view, "front, profile or three-quarter")->capture_default_str();
    cmd->add_option("--width", a.width, "video width")
        ->capture_default_str()
        ->check(CLI::Range(16, 4096));
    cmd->add_option("--height", a.height, "video height")
        ->capture_default_str()
        ->check(CLI::Range(16, 4096));
    cmd->add_option("--curves",
                    a.curves,
                    "CSV of the animation's per-frame lip dimensions (time_s, <dimension>_mm)");
    cmd->add_option("--curves-format", a.curves_format,
                    "--curves layout: oris (lip dimensions), oculus (15 viseme weights), arkit (Live Link Face CSV), rhubarb (mouth cues .json/.tsv)")
        ->capture_default_str();
    cmd->add_option("--names", a.names, "-o .glb: named targets besides the muscles: dectalk, oculus, arkit, all")
        ->capture_default_str();
    add_arkit_options(cmd, a.arkit);
}

// The animation of `say` and `sync`: the MP4 (with `audio`) when `out` is not empty, the
// per-frame lip dimensions to a.curves when given.
produce::AnimateReport animate_to_mp4(const speech::PhonemeTimeline& timeline,
                                      const AnimateArgs& a,
                                      std::optional<produce::AudioTrack> audio,
                                      const fs::path& out,
                                      std::optional<author::ArkitShapes>& arkit) {
    const auto view = render::parse_view(a.view);
    const library::EmotionTrack mood =
        a.emotion.empty() ? library::EmotionTrack{} : library::parse_emotion(a.emotion);
    const fs::path rig_path =
        a.rig.empty() ? samples_dir() / "makehuman" / "rig.json" : fs::path(a.rig);
    const auto face = rig::load_rigged_face(rig_path);
    const auto lib = produce::library_or_starter(a.library, face);
    library::AnimateOptions ao;
    ao.fps = a.fps;
    ao.blinks = !a.no_blinks;
    produce::AnimateOutputs outputs;
    const auto curves_format = produce::parse_curves_format(a.curves_format);
    if (lower_extension(out) == ".glb") {
        outputs.glb = out;
        auto named = named_targets(library::parse_name_set(a.names), lib, face, a.arkit);
        outputs.glb_targets = std::move(named.entries);
        arkit = std::move(named.arkit);
        if (arkit) outputs.glb_mesh_extras_json = R"({"arkit": )" + arkit->json() + "}";
        outputs.audio = std::move(audio);
        outputs.glb_parts = produce::bundled_mouth_parts(face, samples_dir());
    } else if (!out.empty()) {
        outputs.video = produce::VideoRequest{out, a.width, a.height, view, std::move(audio), {}};
        outputs.video->parts = produce::bundled_mouth_parts(face, samples_dir());
    }
    outputs.curves = a.curves;
    outputs.curves_format = curves_format;
    if (curves_format == produce::CurvesFormat::Arkit && !a.curves.empty()) {
        if (!arkit) arkit = arkit_shapes(face, a.arkit);
        outputs.arkit_shapes = arkit->made();
    }
    outputs.curve_columns = produce::CurveColumns::LipDimensions;
    return produce::animate_to_video(timeline, lib, face, mood, ao, outputs);
}

nlohmann::ordered_json alignment_json(const speech::Alignment& a) {
    nlohmann::ordered_json words = nlohmann::ordered_json::array(),
                           phones = nlohmann::ordered_json::array();
    for (const auto& w : a.words)
        words.push_back({{"word", w.label}, {"start_s", w.start_s}, {"end_s", w.end_s}});
    for (const auto& p : a.phones)
        phones.push_back({{"phone", p.label}, {"start_s", p.start_s}, {"end_s", p.end_s}});
    nlohmann::ordered_json j = {{"mode", std::string(speech::alignment_mode(a))},
                                {"audio_s", a.audio_s},
                                {"low_confidence", a.low_confidence}};
    if (!a.recognised) j["short_phone_share"] = a.short_phone_share;
    if (!a.recognised) j["silenced_speech_share"] = a.silenced_speech_share;
    if (!a.recognised) j["letter_to_sound_words"] = a.letter_to_sound_words;
    j["words"] = words;
    j["phones"] = phones;
    return j;
}

void alignment_lines(const speech::Alignment& a, Report& report) {
    if (a.recognised)
        report.lines.push_back("no --text: phone recognition (not forced alignment), " +
                               std::to_string(a.phones.size()) + " phones");
    else
        report.lines.push_back(std::to_string(a.words.size()) + " words, " +
                               std::to_string(a.phones.size()) + " phones aligned in " +
                               general(a.audio_s) + " s (short-phone share " +
                               general(a.short_phone_share) + ", silenced-speech share " +
                               general(a.silenced_speech_share) + ")");
    if (!a.letter_to_sound_words.empty()) {
        std::string w;
        for (const auto& x : a.letter_to_sound_words) w += (w.empty() ? "" : ", ") + x;
        report.lines.push_back("not in the dictionary, pronounced by espeak-ng: " + w);
    }
    if (a.low_confidence)
        report.lines.push_back("warning: low-confidence alignment: the text may not match the "
                               "audio");
}

}  // namespace

void add_say_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "say", "text-to-visual-speech: espeak-ng speech animated with a viseme library to MP4");
    struct Opts {
        std::string text, out, transcript_out, wav_out;
        speech::SpeechOptions speech;
        AnimateArgs anim;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("text", o->text, "the text to say (UTF-8)")->required()->check(utf8_text());
    cmd->add_option("-o,--output", o->out, "MP4 to write (H.264 + AAC), or a glTF binary (.glb, the audio beside as .wav)");
    cmd->add_option("--voice", o->speech.voice, "espeak-ng voice")->capture_default_str();
    cmd->add_option("--rate", o->speech.rate_wpm, "speaking rate, words per minute")
        ->capture_default_str();
    cmd->add_option("--transcript-out",
                    o->transcript_out,
                    "write the phoneme timings: .lab (HTK, 100 ns) or .tsv (seconds)");
    cmd->add_option("--wav-out", o->wav_out, "write the synthesised speech as a WAV");
    add_animate_options(cmd, o->anim);
    cmd->callback([o, &report] {
        if (o->out.empty() && o->transcript_out.empty() && o->wav_out.empty() &&
            o->anim.curves.empty())
            throw InvalidInput(
                "say: nothing to write: give -o, --transcript-out, --wav-out or --curves");
        std::optional<speech::TranscriptFormat> tformat;
        if (!o->transcript_out.empty()) tformat = speech::format_from_path(o->transcript_out);
        if (!o->anim.emotion.empty()) library::parse_emotion(o->anim.emotion);  // check early
        render::parse_view(o->anim.view);

        const auto syn = speech::synthesise(o->text, o->speech);
        const auto timeline = speech::synthesis_timeline(syn);
        std::vector<std::string> written;
        if (!o->wav_out.empty()) {
            speech::write_wav(o->wav_out, syn.samples, syn.sample_rate);
            written.push_back(o->wav_out);
        }
        if (tformat) {
            speech::write_transcript(o->transcript_out, timeline, *tformat);
            written.push_back(o->transcript_out);
        }
        std::size_t frames = 0;
        std::optional<author::ArkitShapes> arkit;
        if (!o->out.empty() || !o->anim.curves.empty()) {
            std::optional<produce::AudioTrack> audio;
            if (!o->out.empty()) audio = produce::AudioTrack{{}, syn.samples, syn.sample_rate};
            const auto r = animate_to_mp4(timeline, o->anim, std::move(audio), o->out, arkit);
            frames = r.frames;
            written.insert(written.end(), r.written.begin(), r.written.end());
        }
        nlohmann::ordered_json words = nlohmann::ordered_json::array();
        for (const auto& w : syn.words) {
            nlohmann::ordered_json ph = nlohmann::ordered_json::array();
            for (auto i : w.phones)
                ph.push_back({{"name", syn.phones[i].name}, {"start_s", syn.phones[i].start_s}});
            words.push_back({{"word", w.text}, {"start_s", w.start_s}, {"phones", ph}});
        }
        nlohmann::ordered_json phones = nlohmann::ordered_json::array();
        for (const auto& p : syn.phones)
            phones.push_back({{"name", p.name}, {"start_s", p.start_s}});
        report.summary = {{"command", "say"},
                          {"voice", o->speech.voice},
                          {"rate_wpm", o->speech.rate_wpm},
                          {"sample_rate", syn.sample_rate},
                          {"audio_s", syn.duration_s()},
                          {"transcript_s", timeline.end_s()},
                          {"timeline_phones", timeline.phones.size()},
                          {"frames", frames},
                          {"words", words},
                          {"espeak_phones", phones},
                          {"outputs", written}};
        report.lines.push_back(std::to_string(syn.words.size()) + " words, " +
                               std::to_string(syn.phones.size()) + " espeak phonemes, " +
                               general(syn.duration_s()) + " s of speech");
        for (const auto& w : written) report.lines.push_back("wrote " + w);
        if (arkit) report_arkit(*arkit, report, o->anim.curves_format == "arkit" && !o->anim.curves.empty());
    });
}

void add_align_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "align", "phone timings of recorded speech: forced alignment to --text (pocketsphinx)");
    struct Opts {
        std::string audio, text, out, dictionary;
        bool g2p = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("audio", o->audio, "speech: WAV, MP3, MP4, ... (anything FFmpeg decodes)")
        ->required();
    cmd->add_option("--text", o->text, "what is said (without it: phone recognition)")->check(utf8_text());
    cmd->add_option("-o,--output", o->out, "transcript to write: .lab (HTK, 100 ns) or .tsv (s)");
    cmd->add_option("--dictionary", o->dictionary, "CMU-format pronouncing dictionary")
        ->check(CLI::ExistingFile);
    cmd->add_flag("--g2p", o->g2p, "pronounce words missing from the dictionary with espeak-ng");
    cmd->callback([o, &report] {
        if (!o->out.empty()) {
            const auto ext = fs::path(o->out).extension();
            if (ext != ".lab" && ext != ".tsv")
                throw InvalidInput(o->out + ": expected a .lab (HTK) or .tsv transcript name");
        }
        speech::AlignOptions ao;
        if (!o->dictionary.empty()) ao.dictionary = o->dictionary;
        if (o->g2p) ao.letter_to_sound = speech::espeak_letter_to_sound();
        std::optional<std::string> text;
        if (!o->text.empty()) text = o->text;
        const auto a = speech::align_audio(o->audio, text, ao);
        if (!o->out.empty()) speech::write_alignment(o->out, a);
        report.summary = {{"command", "align"}, {"audio", o->audio}};
        const auto aj = alignment_json(a);
        for (const auto& [k, v] : aj.items()) report.summary[k] = v;
        if (!o->out.empty()) report.summary["outputs"] = {o->out};
        alignment_lines(a, report);
        if (!o->out.empty()) report.lines.push_back("wrote " + o->out);
    });
}

void add_sync_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "sync", "align recorded speech to --text, then animate it to an MP4 with that audio");
    struct Opts {
        std::string audio, text, out, transcript_out, dictionary;
        bool g2p = false;
        AnimateArgs anim;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("audio", o->audio, "speech: WAV, MP3, MP4, ... (anything FFmpeg decodes)")
        ->required();
    cmd->add_option("--text", o->text, "what is said")->required()->check(utf8_text());
    cmd->add_option("-o,--output", o->out, "MP4 to write (H.264 + AAC), or a glTF binary (.glb, the audio beside as .wav)")->required();
    cmd->add_option("--transcript-out", o->transcript_out, "also write the alignment (.lab/.tsv)");
    cmd->add_option("--dictionary", o->dictionary, "CMU-format pronouncing dictionary")
        ->check(CLI::ExistingFile);
    cmd->add_flag("--g2p", o->g2p, "pronounce words missing from the dictionary with espeak-ng");
    add_animate_options(cmd, o->anim);
    cmd->callback([o, &report] {
        if (!o->anim.emotion.empty()) library::parse_emotion(o->anim.emotion);  // check early
        render::parse_view(o->anim.view);
        speech::AlignOptions ao;
        if (!o->dictionary.empty()) ao.dictionary = o->dictionary;
        if (o->g2p) ao.letter_to_sound = speech::espeak_letter_to_sound();
        const auto a = speech::align_audio(o->audio, o->text, ao);
        std::vector<std::string> written;
        if (!o->transcript_out.empty()) {
            speech::write_alignment(o->transcript_out, a);
            written.push_back(o->transcript_out);
        }
        const auto timeline = speech::alignment_timeline(a);
        std::optional<author::ArkitShapes> arkit;
        const auto r =
            animate_to_mp4(timeline, o->anim, produce::AudioTrack{o->audio, {}, 0}, o->out, arkit);
        written.insert(written.end(), r.written.begin(), r.written.end());
        report.summary = {{"command", "sync"}, {"audio", o->audio}, {"frames", r.frames}};
        const auto aj = alignment_json(a);
        for (const auto& [k, v] : aj.items()) report.summary[k] = v;
        report.summary["outputs"] = written;
        alignment_lines(a, report);
        for (const auto& w : written) report.lines.push_back("wrote " + w);
        if (arkit) report_arkit(*arkit, report, o->anim.curves_format == "arkit" && !o->anim.curves.empty());
    });
}

namespace {
const CommandRegistrar kSayRegistrar(70, add_say_command);
const CommandRegistrar kAlignRegistrar(71, add_align_command);
const CommandRegistrar kSyncRegistrar(72, add_sync_command);
}  // namespace

}  // namespace oris::cli
