// `oris build` from video to fitted library entries (author/corpus_build.h), on the bundled GRID
// clips of talker s1 (360x288, 25 fps, 3 s) with their word alignments, and the decode-only rate
// of the same clips. Items are video frames; the counters of OneClip are each stage's share of
// the wall time (capture, phone timings, key postures, pool, fit; the rest is the per-build
// set-up: the tracker mapped from the model cache, the rig's deformer).

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "author/corpus_build.h"
#include "library/viseme_library.h"
#include "rig/rig_io.h"

namespace {

namespace fs = std::filesystem;

fs::path samples() { return ORIS_SAMPLES_DIR; }

// CPU seconds (user + system) of the whole process, all threads: a figure the machine's other
// load changes far less than the wall time (counter `cpu_ms_per_frame`).
double process_cpu_s() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    return s(u.ru_utime) + s(u.ru_stime);
}

const oris::rig::RiggedFace& face() {
    static const auto f = oris::rig::load_rigged_face(samples() / "makehuman" / "rig.json");
    return f;
}

oris::author::CorpusOptions options(int jobs) {
    oris::author::CorpusOptions o;
    o.jobs = jobs;
    const auto starter = samples() / "makehuman" / "starter_library.json";
    o.build.base = oris::author::BaseLibrary{oris::library::read_library(starter), starter.string()};
    o.build.fill_uncovered = true;
    return o;
}

// The s1 clips with a transcript (the .align beside them), so no clip waits for the aligner.
std::vector<oris::author::ClipSpec> aligned_clips() {
    std::vector<oris::author::ClipSpec> out;
    for (const auto& c : oris::author::read_manifest(samples() / "grid" / "s1_clips.tsv"))
        if (c.transcript) out.push_back(c);
    return out;
}

int frames_of(const oris::author::CorpusBuild& b) {
    int n = 0;
    for (const auto& c : b.clips) n += c.record.frames;
    return n;
}

void BM_OneClip(benchmark::State& state) {
    const auto clips = aligned_clips();
    const std::vector<oris::author::ClipSpec> one{clips.front()};  // s1_bbas3a
    const auto opt = options(1);
    (void)face();
    oris::author::StageTimes sum;
    std::int64_t frames = 0;
    for (auto _ : state) {
        const auto b = oris::author::build_from_clips(face(), one, opt);
        benchmark::DoNotOptimize(b.report.library.visemes.data());
        sum.capture_s += b.times.capture_s;
        sum.timings_s += b.times.timings_s;
        sum.key_postures_s += b.times.key_postures_s;
        sum.pool_s += b.times.pool_s;
        sum.fit_s += b.times.fit_s;
        sum.total_s += b.times.total_s;
        frames += frames_of(b);
    }
    state.SetItemsProcessed(frames);
    const double t = sum.total_s > 0 ? sum.total_s : 1.0;
    state.counters["capture"] = sum.capture_s / t;
    state.counters["timings"] = sum.timings_s / t;
    state.counters["keys"] = sum.key_postures_s / t;
    state.counters["pool"] = sum.pool_s / t;
    state.counters["fit"] = sum.fit_s / t;
    state.SetLabel(fs::path(one.front().video).filename().string());
}

// Decoding the batch's clips on `threads` threads, clips handed out in turn: the ceiling.
void BM_BatchDecodeOnly(benchmark::State& state) {
    const auto clips = aligned_clips();
    const int threads = static_cast<int>(state.range(0));
    std::int64_t frames = 0;
    const double cpu0 = process_cpu_s();
    for (auto _ : state) {
        std::atomic<std::size_t> next{0};
        std::atomic<std::int64_t> n{0};
        auto worker = [&] {
            cv::Mat img;
            for (std::size_t i; (i = next++) < clips.size();) {
                cv::VideoCapture cap(clips[i].video.string(), cv::CAP_FFMPEG);
                while (cap.read(img)) {
                    benchmark::DoNotOptimize(img.data);
                    ++n;
                }
            }
        };
        std::vector<std::thread> pool;
        for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
        for (auto& th : pool) th.join();
        frames += n;
    }
    state.SetItemsProcessed(frames);
    state.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_s() - cpu0) / static_cast<double>(std::max<std::int64_t>(frames, 1));
}

// The whole batch in one process, --jobs N; with `redetect_every`, the detector confirms the
// tracked face every that many frames (BM_BatchBuild25: the former default, 25).
void batch_build(benchmark::State& state, int redetect_every) {
    const auto clips = aligned_clips();
    auto opt = options(static_cast<int>(state.range(0)));
    opt.capture.redetect_every = redetect_every;
    (void)face();
    std::int64_t frames = 0;
    double capture_s = 0, total_s = 0;
    const double cpu0 = process_cpu_s();
    for (auto _ : state) {
        const auto b = oris::author::build_from_clips(face(), clips, opt);
        benchmark::DoNotOptimize(b.report.library.visemes.data());
        frames += frames_of(b);
        capture_s += b.times.capture_s;
        total_s += b.times.total_s;
    }
    state.SetItemsProcessed(frames);
    state.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_s() - cpu0) / static_cast<double>(std::max<std::int64_t>(frames, 1));
    state.counters["capture_cpu_share"] = total_s > 0 ? capture_s / (total_s * static_cast<double>(state.range(0))) : 0;
}

void BM_BatchBuild(benchmark::State& state) { batch_build(state, oris::capture::kDefaultRedetectEvery); }
void BM_BatchBuild25(benchmark::State& state) { batch_build(state, 25); }

}  // namespace

BENCHMARK(BM_OneClip)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchDecodeOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchBuild25)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
