// Places a rig on a face mesh from its landmarks, poses a viseme from a viseme library (with the
// animator's closure protection and the rig's clamps) and prints the lip dimensions.
// usage: consumer MESH UNIT LANDMARKS LIBRARY [VISEME (DECtalk code, default aa)]
#include <cstdio>
#include <exception>

#include "library/posture.h"
#include "rig/deform.h"
#include "rig/measure.h"
#include "rig/place.h"

int main(int argc, char** argv) try {
    if (argc < 5) return std::fprintf(stderr, "usage: consumer MESH UNIT LANDMARKS LIBRARY [VISEME]\n"), 2;
    const auto mesh = oris::rig::read_mesh(argv[1], oris::rig::parse_unit(argv[2]));
    const auto landmarks = oris::rig::read_landmarks(argv[3], mesh.vertex_count());
    const auto placed = oris::rig::place_rig(mesh, landmarks, {});
    const auto lib = oris::library::read_library(argv[4]);
    const int code = oris::library::viseme_index(argc > 5 ? argv[5] : "aa");
    if (code < 0) return std::fprintf(stderr, "consumer: not a DECtalk code\n"), 1;
    const oris::rig::Deformer deformer(placed.rig, placed.mesh);
    const auto a = oris::library::posture(lib, placed.rig, code, {}, 1.0);
    const auto lips = oris::rig::measure_lips(placed.rig, deformer.pose(a), deformer.rest());
    std::printf("%s:", oris::library::kVisemeCodes[code].data());
    for (int i = 0; i < oris::kLipDimCount; ++i)
        std::printf(" %s %.2f", oris::kLipDimNames[i].data(), lips.mm[i].value_or(0.0));
    std::printf(" mm\n");
} catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
}
