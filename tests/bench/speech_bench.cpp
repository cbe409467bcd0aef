// Forced alignment speed: the real-time factor of speech::align_samples (model loading,
// dictionary reading and decoding, i.e. one `oris align` minus audio decoding) on the GRID clip
// swwp2s ("set white with p two soon", 3 s), and of the decode of the audio track by FFmpeg.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "speech/align.h"

namespace {

const std::filesystem::path kClip =
    std::filesystem::path(ORIS_TEST_DATA_DIR) / "capture" / "swwp2s.mpg";

void BM_AlignGrid(benchmark::State& state) {
    const auto samples = oris::speech::read_audio_16k(kClip);
    const double audio_s = static_cast<double>(samples.size()) / oris::speech::kAlignSampleRate;
    for (auto _ : state) {
        auto a = oris::speech::align_samples(samples, std::string("set white with p two soon"));
        benchmark::DoNotOptimize(a);
    }
    state.counters["audio_s"] = audio_s;
    // audio seconds aligned per second of wall time: the real-time factor
    state.counters["realtime_x"] =
        benchmark::Counter(audio_s * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AlignGrid)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadAudioGrid(benchmark::State& state) {
    for (auto _ : state) {
        auto s = oris::speech::read_audio_16k(kClip);
        benchmark::DoNotOptimize(s);
    }
}
BENCHMARK(BM_ReadAudioGrid)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
