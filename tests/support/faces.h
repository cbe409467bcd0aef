#pragma once
// The bundled faces, rigged in-process from samples/ (mesh + landmarks [+ lip line]), shared by
// the rig tests. Every property test runs on each of them: nothing may be tuned to one topology.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rig/deform.h"
#include "rig/landmarks.h"
#include "rig/place.h"

namespace oris::test {

struct FaceSpec {
    std::string name, mesh, unit, lip_line;
};

inline std::vector<FaceSpec> bundled_faces() {
    return {{"mediapipe", "canonical_face_model_open_mouth.obj", "cm", ""},
            {"makehuman", "makehuman_head_y5.9.obj", "dm", "lip_contact_ring_vertices_head.txt"},
            {"ict", "ict_face_only.obj", "cm", ""}};
}

inline std::filesystem::path samples() { return ORIS_SAMPLES_DIR; }
inline std::filesystem::path test_data() { return ORIS_TEST_DATA_DIR; }

struct Face {
    FaceSpec spec;
    rig::Placement placed;
    std::unique_ptr<rig::Deformer> deformer;
    const rig::Rig& rig() const { return placed.rig; }
    const rig::Mesh& mesh() const { return placed.mesh; }
};

inline rig::Placement place_bundled(const FaceSpec& f) {
    const auto dir = samples() / f.name;
    const auto mesh = rig::read_mesh(dir / f.mesh, rig::parse_unit(f.unit));
    const auto lm = rig::read_landmarks(dir / "landmarks.json", mesh.vertex_count());
    rig::PlaceOptions po;
    po.id = f.name;
    po.mesh_path = (dir / f.mesh).string();
    if (!f.lip_line.empty()) po.lip_line = rig::read_vertex_loop((dir / f.lip_line).string());
    return rig::place_rig(mesh, lm, po);
}

//! Placed once per test binary and kept.
inline const Face& face(const std::string& name) {
    static std::map<std::string, std::unique_ptr<Face>> cache;
    auto& slot = cache[name];
    if (!slot) {
        for (const auto& f : bundled_faces())
            if (f.name == name) {
                slot = std::make_unique<Face>();
                slot->spec = f;
                slot->placed = place_bundled(f);
                slot->deformer = std::make_unique<rig::Deformer>(slot->placed.rig, slot->placed.mesh);
            }
    }
    return *slot;
}

inline std::vector<std::string> face_names() { return {"mediapipe", "makehuman"}; }
//! The rig's property tests also run on the ICT face (samples/ict, issue 11).
inline std::vector<std::string> rig_face_names() { return {"mediapipe", "makehuman", "ict"}; }

}  // namespace oris::test
