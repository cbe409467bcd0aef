// Capture speed on the bundled GRID clips (360x288, 25 fps, 75 frames), next to the rate at
// which the same clips merely decode. Reported as items (frames) per second.

#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "capture/capture.h"

namespace {

const std::string kClips[] = {"swwp2s", "pwij3p", "lbax4n", "bbaf2n"};

std::string clip_path(int i) {
    return (std::filesystem::path(ORIS_TEST_DATA_DIR) / "capture" / (kClips[i] + ".mpg")).string();
}

void BM_DecodeOnly(benchmark::State& state) {
    const auto path = clip_path(static_cast<int>(state.range(0)));
    std::int64_t frames = 0;
    for (auto _ : state) {
        cv::VideoCapture cap(path, cv::CAP_FFMPEG);
        cv::Mat img;
        while (cap.read(img)) {
            benchmark::DoNotOptimize(img.data);
            ++frames;
        }
    }
    state.SetItemsProcessed(frames);
    state.SetLabel(kClips[state.range(0)]);
}

void BM_Capture(benchmark::State& state) {
    static std::unique_ptr<oris::capture::Capturer> capturer;  // the model loads once
    if (!capturer) capturer = std::make_unique<oris::capture::Capturer>(oris::capture::CaptureOptions{});
    const auto path = clip_path(static_cast<int>(state.range(0)));
    std::int64_t frames = 0;
    int valid = 0, detections = 0;
    for (auto _ : state) {
        oris::capture::CaptureStats stats;
        const auto track = capturer->capture(path, &stats);
        benchmark::DoNotOptimize(track.frames.data());
        frames += stats.frames;
        valid = stats.valid;
        detections = stats.detector_runs;
    }
    state.SetItemsProcessed(frames);
    state.counters["valid"] = valid;
    state.counters["detector_runs"] = detections;
    state.SetLabel(kClips[state.range(0)]);
}

}  // namespace

BENCHMARK(BM_DecodeOnly)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Capture)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
    cv::setNumThreads(1);  // one core: no OpenCV worker threads (pin the process with taskset)
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
