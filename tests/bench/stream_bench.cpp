// Live animation speed (issue 14), on the MakeHuman head, one core:
//   BM_StreamWeights/<mode>: one streamed frame, the Oculus morph weights at t, target < 20 us;
//   BM_StreamPosed/<mode>:   one streamed frame as posed vertices, target < 50 us;
//   BM_StreamSession/<mode>[_lookahead_L|_no_channels]: `oris stream`'s work per frame (JSON
//     events parsed, weights and (unless _no_channels) the channels written as a JSON line; 60 fps needs 16.7 ms a frame, so the headroom is 16.7 ms /
//     us_per_frame), with the latency of a live feed (each phone arriving at its end): how far
//     the events were ahead of each frame when it was written, and with a look-ahead how far the
//     frames written early were from their final weights.
// The stream holds the GRID sentence swwp2s repeated for 10 minutes, pulled at 60 fps in time
// order (a live player's pattern), with an emotion. Run:
//   taskset -c 0 build/tests/bench/bench_stream

#include <benchmark/benchmark.h>

#include "library/starter.h"
#include "library/stream_session.h"
#include "rig/vocab/format.h"
#include "speech/transcript.h"
#include "support/faces.h"

namespace {

using namespace oris;

constexpr double kPullFps = 60;

speech::PhonemeTimeline long_speech() {
    const auto one = speech::read_transcript(test::test_data() / "capture" / "swwp2s.align");
    speech::PhonemeTimeline t;
    for (double offset = 0; offset < 600; offset += one.end_s())
        for (auto p : one.phones) {
            p.start_s += offset;
            p.end_s += offset;
            t.phones.push_back(p);
        }
    return t;
}

library::StreamAnimator full_stream(library::TransitionMode mode) {
    const auto& face = test::face("makehuman");
    const auto lib = library::read_library(test::samples() / "makehuman" / "starter_library.json");
    library::AnimateOptions o;
    o.mode = mode;
    o.fps = kPullFps;
    o.limits = library::rig_limits(face.rig());
    library::StreamAnimator st(lib, o);
    st.push_emotion(0, library::emotion_index("happiness"), 0.5);
    for (const auto& p : long_speech().phones) st.push_phone(p.start_s, p.end_s, p.code);
    st.finish();
    return st;
}

void BM_StreamWeights(benchmark::State& state, library::TransitionMode mode) {
    auto st = full_stream(mode);
    const auto table = library::oculus_morphs();
    std::vector<double> w;
    long long frame = 0;
    for (auto _ : state) {
        st.morph_weights(static_cast<double>(frame++) / kPullFps, table, w);
        benchmark::DoNotOptimize(w.data());
    }
    state.SetItemsProcessed(state.iterations());
}

void BM_StreamPosed(benchmark::State& state, library::TransitionMode mode) {
    auto st = full_stream(mode);
    const auto& face = test::face("makehuman");
    std::vector<glm::dvec3> posed;
    long long frame = 0;
    for (auto _ : state) {
        st.pose(static_cast<double>(frame++) / kPullFps, *face.deformer, posed);
        benchmark::DoNotOptimize(posed.data());
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["vertices"] = static_cast<double>(posed.size());
}

// A live feed: each phone arrives when it ends, with its start and end, as from a recogniser
// reporting each phone once it is over; frames are written when final, or with a look-ahead.
void BM_StreamSession(benchmark::State& state, library::TransitionMode mode, double look_ahead_s, bool channels = true) {
    const auto& face = test::face("makehuman");
    const auto lib = library::read_library(test::samples() / "makehuman" / "starter_library.json");
    std::vector<std::string> lines;
    for (const auto& p : long_speech().phones)
        lines.push_back("{\"t\": " + general(p.start_s, 10) + ", \"phone\": \"" +
                        std::string(library::kVisemeCodes[static_cast<std::size_t>(p.code)]) +
                        "\", \"end\": " + general(p.end_s, 10) + "}");
    library::AnimateOptions o;
    o.mode = mode;
    o.fps = kPullFps;
    o.limits = library::rig_limits(face.rig());
    long long frames = 0;
    std::size_t bytes = 0;
    library::StreamSummary last;
    for (auto _ : state) {
        library::StreamSessionOptions so;
        so.phone_set = speech::PhoneSet::Dectalk;
        if (look_ahead_s >= 0) so.look_ahead_s = look_ahead_s;
        so.channels = channels;
        library::StreamSession session(lib, o, so);
        const library::StreamSession::Emit emit = [&](const std::string& l) { bytes += l.size(); };
        int n = 0;
        for (const auto& l : lines) session.line(l, ++n, "bench", emit);
        session.end(emit);
        last = session.summary();
        frames += last.frames;
    }
    state.SetItemsProcessed(frames);
    state.counters["us_per_frame"] = benchmark::Counter(static_cast<double>(frames) * 1e-6,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["mean_latency_ms"] = 1000 * last.mean_latency_s;
    state.counters["max_latency_ms"] = 1000 * last.max_latency_s;
    state.counters["provisional"] = static_cast<double>(last.provisional_frames);
    state.counters["max_provisional_error"] = last.max_provisional_error;
}

}  // namespace

BENCHMARK_CAPTURE(BM_StreamWeights, interpolate, oris::library::TransitionMode::Interpolate)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StreamWeights, coarticulate, oris::library::TransitionMode::Coarticulate)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StreamWeights, dynamics, oris::library::TransitionMode::Dynamics)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StreamPosed, interpolate, oris::library::TransitionMode::Interpolate)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StreamPosed, coarticulate, oris::library::TransitionMode::Coarticulate)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StreamPosed, dynamics, oris::library::TransitionMode::Dynamics)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StreamSession, interpolate, oris::library::TransitionMode::Interpolate, -1.0)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, coarticulate, oris::library::TransitionMode::Coarticulate, -1.0)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, dynamics, oris::library::TransitionMode::Dynamics, -1.0)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, interpolate_no_channels, oris::library::TransitionMode::Interpolate, -1.0, false)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, interpolate_lookahead_0, oris::library::TransitionMode::Interpolate, 0.0)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, interpolate_lookahead_100ms, oris::library::TransitionMode::Interpolate, 0.1)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, coarticulate_lookahead_200ms, oris::library::TransitionMode::Coarticulate, 0.2)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_StreamSession, dynamics_lookahead_0, oris::library::TransitionMode::Dynamics, 0.0)->Unit(benchmark::kMillisecond)->Iterations(2);

BENCHMARK_MAIN();
