// Speech animation speed (issue 4):
//   BM_AnimateToMesh: contractions to posed mesh per frame (the animator's passes plus posing),
//     target >= 1,000 frames/s on the MakeHuman head on one core;
//   BM_RenderFrame: a posed face rendered headless at 640x480, target >= 60 frames/s on one core
//     (Mesa llvmpipe rasterises in the calling thread: LP_NUM_THREADS=0 unless already set;
//     wall-clock time, since the GL driver's work is what is measured).
// Run: build/tests/bench/bench_library   (items_per_second = frames per second)

#include <benchmark/benchmark.h>

#include <cstdlib>

#include "library/animate.h"
#include "library/starter.h"
#include "render/render.h"
#include "rig/mesh.h"
#include "support/faces.h"

namespace {

using namespace oris;

// A 3 s utterance at 30 fps: 90 frames of every kind of viseme.
speech::PhonemeTimeline utterance() {
    const char* codes[] = {"_", "hx", "ax", "ll", "ow", "w",  "rr", "lx", "d",
                           "_", "m",  "aa", "p",  "uw", "f",  "ah", "v",  "iy",
                           "b", "sh", "ae", "t",  "s",  "ey", "k",  "_"};
    speech::PhonemeTimeline t;
    double at = 0;
    for (const char* c : codes) {
        const double d = c[0] == '_' ? 0.3 : 0.105;
        t.phones.push_back({at, at + d, library::viseme_index(c), c});
        at += d;
    }
    return t;
}

void BM_AnimateToMesh(benchmark::State& state,
                      const std::string& face_name,
                      library::TransitionMode mode) {
    const auto& face = test::face(face_name);
    const auto lib = library::starter_library(*face.deformer);
    library::AnimateOptions o;
    o.mode = mode;
    o.limits = library::rig_limits(face.rig());
    const auto timeline = utterance();
    const auto mood = library::parse_emotion("happiness:0.5");
    std::vector<glm::dvec3> posed;
    std::size_t frames = 0;
    for (auto _ : state) {
        const auto track = library::animate(timeline, lib, mood, o);
        for (const auto& f : track) {
            face.deformer->pose(f.contractions, posed);
            benchmark::DoNotOptimize(posed.data());
        }
        frames += track.size();
    }
    state.SetItemsProcessed(static_cast<int64_t>(frames));
    state.counters["vertices"] = static_cast<double>(face.deformer->rest().size());
}

void BM_RenderFrame(benchmark::State& state, const std::string& face_name) {
    const auto& face = test::face(face_name);
    const auto lib = library::starter_library(*face.deformer);
    render::Renderer renderer(640, 480);  // one context for all the frames of this run
    render::RenderMesh rm;
    rm.triangles = rig::triangulate(face.mesh());
    for (auto r : face.rig().labels.region) rm.regions.push_back(static_cast<render::Region>(r));
    render::RenderOptions ro;
    ro.radius = 0.9 * face.rig().face_scale_mm;
    ro.target = face.rig().orbicularis.centre + 0.5 * face.rig().face_scale_mm * face.rig().frame.y;
    const auto& aa =
        lib.visemes[static_cast<std::size_t>(library::viseme_index("aa"))].contractions;
    int n = 0;
    for (auto _ : state) {
        Activations a = aa;
        a[kJawId] *= 0.5 + 0.5 * ((n++ % 10) / 10.0);  // a moving mouth
        face.deformer->pose(a, rm.positions);
        const auto img = renderer.render(rm, ro);
        benchmark::DoNotOptimize(img.rgb.data());
    }
    state.SetItemsProcessed(state.iterations());
}

using library::TransitionMode;
BENCHMARK_CAPTURE(BM_AnimateToMesh,
                  makehuman_interpolate,
                  std::string("makehuman"),
                  TransitionMode::Interpolate)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnimateToMesh,
                  makehuman_coarticulate,
                  std::string("makehuman"),
                  TransitionMode::Coarticulate)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnimateToMesh,
                  makehuman_dynamics,
                  std::string("makehuman"),
                  TransitionMode::Dynamics)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnimateToMesh,
                  mediapipe_interpolate,
                  std::string("mediapipe"),
                  TransitionMode::Interpolate)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, mediapipe_640x480, std::string("mediapipe"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderFrame, makehuman_640x480, std::string("makehuman"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    setenv("LP_NUM_THREADS", "0", 0);  // llvmpipe rasterises in the calling thread: one core
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
