// Fit speed, one core (issue 3 targets): single-viseme fits per second on the MediaPipe face
// (>= 2,000/s), a 3-s 75-frame track (< 100 ms), a 56-viseme refit on the MakeHuman head
// (< 200 ms). The track is synthetic, made from posed rig measurements
// (tests/fit/synthetic_track.h). Run: build/tests/bench/bench_fit

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "fit/fit_pose.h"
#include "fit/fit_track.h"
#include "fit_support.h"
#include "rig/track_io.h"
#include "synthetic_track.h"

namespace {

using namespace oris::fit;
using oris::Activations;
using oris::LipDim;
using oris::LipDimensions;

//! Seeded symmetric speech poses' lip dimensions on `m`, lips not interpenetrating.
std::vector<LipDimensions> poses(const LipModel& m, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<LipDimensions> out;
    while (static_cast<int>(out.size()) < n) {
        const auto c = oris::fit::test::random_speech(m, rng, true);
        const auto d = lip_dimensions(m, c);
        if (*d[LipDim::Openness] >= 0) out.push_back(d);
    }
    return out;
}

void BM_SingleVisemeFit(benchmark::State& state, const char* face) {
    const auto& m = oris::fit::test::model(face);
    const auto targets = poses(m, 64, 1);
    std::size_t k = 0;
    double worst = 0;
    for (auto _ : state) {
        FitTarget t;
        t.mm = targets[k++ % targets.size()];
        Activations a;  // cold start from rest, as a library fit
        const auto report = fit_pose(m, t, FitOptions{}, a);
        worst = std::max(worst, report.max_residual_mm());
        benchmark::DoNotOptimize(a);
    }
    state.counters["fits_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["max_residual_mm"] = worst;
}
BENCHMARK_CAPTURE(BM_SingleVisemeFit, mediapipe, "mediapipe")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SingleVisemeFit, makehuman, "makehuman")->Unit(benchmark::kMicrosecond);

void BM_TrackFit(benchmark::State& state, const char* face, bool contour) {
    const auto& m = oris::fit::test::model(face);
    const auto s = oris::fit::test::synthetic_track(m, 75, 2);  // 3 s at 25 fps
    TrackFitOptions o;
    o.use_contour = contour;
    double worst = 0;
    for (auto _ : state) {
        const auto fit = fit_track(m, s.track, o);
        worst = std::max(worst, fit.max_residual_mm);
        benchmark::DoNotOptimize(fit.frames.data());
    }
    state.counters["frames_per_s"] = benchmark::Counter(
        75.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["max_residual_mm"] = worst;
}
BENCHMARK_CAPTURE(BM_TrackFit, mediapipe_dims, "mediapipe", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackFit, mediapipe_contour, "mediapipe", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackFit, makehuman_contour, "makehuman", true)->Unit(benchmark::kMillisecond);

// The real 3-s GRID track (swwp2s, measured by oris capture; tests/data/fit/README.md).
void BM_GridTrackFit(benchmark::State& state, const char* face) {
    const auto& m = oris::fit::test::model(face);
    const auto track =
        oris::read_lip_track(std::string(ORIS_TEST_DATA_DIR) + "/fit/grid_swwp2s_track.json");
    double worst = 0;
    int out_of_reach = 0;
    for (auto _ : state) {
        const auto fit = fit_track(m, track, TrackFitOptions{});
        worst = fit.max_residual_mm;
        out_of_reach = fit.out_of_reach_frames;
        benchmark::DoNotOptimize(fit.frames.data());
    }
    state.counters["frames_per_s"] = benchmark::Counter(
        static_cast<double>(track.frames.size() * state.iterations()), benchmark::Counter::kIsRate);
    state.counters["max_residual_mm"] = worst;
    state.counters["out_of_reach_frames"] = out_of_reach;
}
BENCHMARK_CAPTURE(BM_GridTrackFit, mediapipe, "mediapipe")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridTrackFit, makehuman, "makehuman")->Unit(benchmark::kMillisecond);

// 56 visemes made on the MediaPipe face, transferred by their normalised dimensions.
void BM_Refit56(benchmark::State& state) {
    const auto& from = oris::fit::test::model("mediapipe");
    const auto& to = oris::fit::test::model("makehuman");
    std::vector<LipDimensions> normalised;
    for (const auto& d : poses(from, 56, 3)) normalised.push_back(normalise(d, from));
    FitOptions o;
    o.reach_tolerance_mm = 1.0;
    int unreached = 0;
    for (auto _ : state) {
        unreached = 0;
        for (const auto& n : normalised) {
            Activations a;
            const auto report = transfer_pose(to, n, o, a);
            unreached += report.reached ? 0 : 1;
            benchmark::DoNotOptimize(a);
        }
    }
    state.counters["visemes"] = 56;
    state.counters["out_of_reach_1mm"] = unreached;
}
BENCHMARK(BM_Refit56)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
