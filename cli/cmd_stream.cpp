// oris stream: live animation through a pipe. JSON lines of events on stdin (phones, visemes,
// emotions, weight frames), one JSON line of morph weights per frame on stdout
// (library/stream_session.h has the protocol).

#include <cstdint>
#include <iostream>

#include "cli/common.h"
#include "cli/registry.h"
#include "library/starter.h"
#include "library/stream_session.h"
#include "rig/rig_io.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"

namespace oris::cli {

void add_stream_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand(
        "stream", "live animation: JSON-line events on stdin, one JSON line of morph weights per frame on stdout");
    struct Opts {
        std::string rig, library, names = "oculus", mode = "interpolate", interpolation = "cubic",
                                      phone_set = "arpabet";
        double fps = 30, speech_weight = 1.0;
        std::optional<double> look_ahead;
        bool contractions = false, stats = false, no_channels = false, no_blinks = false;
        std::uint64_t blink_seed = 1;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--rig", o->rig, "rig file: its clamp ranges bound the contractions")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--library", o->library, "viseme library (JSON)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--fps", o->fps, "frames per second written")->capture_default_str();
    cmd->add_option("--names", o->names, "weight names: oculus (viseme_sil ... viseme_U) or dectalk (codes and emotions)")
        ->capture_default_str();
    cmd->add_option("--mode", o->mode, "interpolate, coarticulate or dynamics")->capture_default_str();
    cmd->add_option("--interpolation", o->interpolation, "linear or cubic")->capture_default_str();
    cmd->add_option("--speech-weight", o->speech_weight, "viseme weight w_V")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--look-ahead", o->look_ahead,
                    "write frame t once the events reach t + this many seconds, final or not (default: when final)");
    cmd->add_option("--phones", o->phone_set, "phone set of \"phone\" events: arpabet, timit, espeak or dectalk")
        ->capture_default_str();
    cmd->add_flag("--contractions", o->contractions, "also write each frame's contractions");
    cmd->add_flag("--no-channels", o->no_channels,
                  "leave out each frame's eyelid, cheek, lip-tuck and tongue channels (\"channels\")");
    cmd->add_flag("--no-blinks", o->no_blinks, "no spontaneous blinks (on by default)");
    cmd->add_option("--blink-seed", o->blink_seed, "seed of the blink timing (the same seed, the same blinks)")
        ->capture_default_str();
    cmd->add_flag("--stats", o->stats, "print frames and latency to stderr at the end");
    cmd->callback([o, &report] {
        library::AnimateOptions ao;
        ao.fps = o->fps;
        ao.mode = library::parse_transition_mode(o->mode);
        ao.interpolation = library::parse_interpolation(o->interpolation);
        ao.speech_weight = o->speech_weight;
        ao.blinks = !o->no_blinks;
        ao.blink.seed = o->blink_seed;
        ao.limits = library::rig_limits(rig::read_rig(o->rig));
        library::StreamSessionOptions so;
        so.names = library::morph_table(o->names);
        so.look_ahead_s = o->look_ahead;
        so.contractions = o->contractions;
        so.channels = !o->no_channels;
        so.phone_set = speech::parse_phone_set(o->phone_set);
        library::StreamSession session(library::read_library(o->library), ao, so);
        const auto emit = [](const std::string& line) { std::cout << line << '\n'; };
        std::ios::sync_with_stdio(false);
        for_each_line(std::cin, "stdin", [&](const std::string& line, int number) {
            session.line(line, number, "stdin", emit);
            std::cout.flush();  // a pipe: every frame as soon as it is written
        });
        session.end(emit);
        std::cout.flush();
        const auto s = session.summary();
        report.summary = {{"command", "stream"},
                          {"events", s.events},
                          {"frames", s.frames},
                          {"end_s", s.end_s},
                          {"mean_latency_s", s.mean_latency_s},
                          {"max_latency_s", s.max_latency_s},
                          {"provisional_frames", s.provisional_frames},
                          {"max_provisional_error", s.max_provisional_error}};
        if (o->stats)
            std::cerr << "oris stream: " << s.events << " events, " << s.frames << " frames to "
                      << fixed(s.end_s, 3) << " s; latency mean " << fixed(1000 * s.mean_latency_s, 1)
                      << " ms, max " << fixed(1000 * s.max_latency_s, 1) << " ms; " << s.provisional_frames
                      << " frames written before final, off by at most " << general(s.max_provisional_error, 3)
                      << " in a weight\n";
    });
}

namespace {
const CommandRegistrar kStreamRegistrar(55, add_stream_command);
}  // namespace

}  // namespace oris::cli
