// Posing speed: all 25 muscles and the jaw active, on both bundled faces and on the MediaPipe
// face subdivided to about 100,000 vertices; and placing the mouth parts (teeth, gums, tongue,
// eyes: rig/mouth_parts.h) on each bundled face, what every command drawing them pays once.
// Run: build/tests/bench/bench_pose

#include <benchmark/benchmark.h>

#include <memory>

#include "rig/deform.h"
#include "rig/landmarks.h"
#include "rig/mouth_parts.h"
#include "rig/place.h"

namespace {

using namespace oris;

struct Bench {
    rig::Placement placed;
    std::unique_ptr<rig::Deformer> deformer;
};

std::unique_ptr<Bench> make(const std::string& face, const std::string& file, const std::string& unit,
                            const std::string& lip_line, int subdivisions) {
    const std::string dir = std::string(ORIS_SAMPLES_DIR) + "/" + face + "/";
    auto mesh = rig::read_mesh(dir + file, rig::parse_unit(unit));
    const auto lm = rig::read_landmarks(dir + "landmarks.json", mesh.vertex_count());
    // Subdivision appends vertices, so the landmark (original) ids stay valid.
    for (int i = 0; i < subdivisions; ++i) mesh = rig::subdivide_midpoint(mesh);
    rig::PlaceOptions po;
    if (!lip_line.empty()) {
        po.lip_line = rig::read_vertex_loop(dir + lip_line);
        if (subdivisions > 0) po.lip_line.reset();  // the loop's edges were split: trace it again
    }
    auto b = std::make_unique<Bench>();
    b->placed = rig::place_rig(mesh, lm, po);
    b->deformer = std::make_unique<rig::Deformer>(b->placed.rig, b->placed.mesh);
    return b;
}

void run(benchmark::State& state, const Bench& b) {
    Activations a;
    for (int i = 0; i < kActuatorCount; ++i) a[i] = 0.6;
    std::vector<glm::dvec3> out;
    for (auto _ : state) {
        b.deformer->pose(a, out);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    std::size_t support = 0;
    for (int id = 1; id < kActuatorCount; ++id) support += b.deformer->basis(id).vertex.size();
    state.counters["vertices"] = static_cast<double>(out.size());
    state.counters["basis_entries"] = static_cast<double>(support + b.placed.rig.jaw.weight_vertices.size());
    state.SetItemsProcessed(state.iterations());
}

// Each bundled face placed once per run, shared by its posing and its mouth-parts benchmark.
const Bench& mediapipe() {
    static const auto b = make("mediapipe", "canonical_face_model_open_mouth.obj", "cm", "", 0);
    return *b;
}
const Bench& makehuman() {
    static const auto b = make("makehuman", "makehuman_head_y5.9.obj", "dm", "lip_contact_ring_vertices_head.txt", 0);
    return *b;
}
const Bench& ict() {
    static const auto b = make("ict", "ict_face_only.obj", "cm", "", 0);
    return *b;
}

void BM_PoseMediaPipe(benchmark::State& state) { run(state, mediapipe()); }
void BM_PoseMakeHuman(benchmark::State& state) { run(state, makehuman()); }
void BM_PoseSubdivided100k(benchmark::State& state) {
    // The MediaPipe face split 1-to-4 four times: 225,280 triangles, 113,000 vertices.
    static auto b = make("mediapipe", "canonical_face_model_open_mouth.obj", "cm", "", 4);
    run(state, *b);
}

void place_parts(benchmark::State& state, const Bench& b) {
    static const auto asset = rig::read_parts_asset(
        rig::bundled_parts_asset(ORIS_SAMPLES_DIR), rig::parse_unit("cm"));
    for (auto _ : state) {
        auto parts = rig::place_mouth_parts(b.placed.rig, b.placed.mesh, asset);
        benchmark::DoNotOptimize(parts.rest.data());
    }
    state.counters["face_vertices"] = static_cast<double>(b.placed.mesh.vertex_count());
    state.counters["part_triangles"] = static_cast<double>(asset.triangles.size());
}
void BM_PlaceMouthPartsMediaPipe(benchmark::State& state) { place_parts(state, mediapipe()); }
void BM_PlaceMouthPartsMakeHuman(benchmark::State& state) { place_parts(state, makehuman()); }
void BM_PlaceMouthPartsIct(benchmark::State& state) { place_parts(state, ict()); }

BENCHMARK(BM_PoseMediaPipe)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PoseMakeHuman)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PoseSubdivided100k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlaceMouthPartsMediaPipe)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaceMouthPartsMakeHuman)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaceMouthPartsIct)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
