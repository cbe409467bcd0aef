#include "produce/demo.h"

#include "library/starter.h"
#include "media/face_image.h"
#include "rig/deform.h"
#include "rig/landmarks.h"
#include "rig/place.h"
#include "rig/rig_io.h"

namespace oris::produce {
namespace {

namespace fs = std::filesystem;

struct BundledFace {
    const char* name;
    const char* mesh;
    const char* unit;
    const char* lip_line;  // relative to the face folder, or nullptr
};
const BundledFace kFaces[] = {
    {"mediapipe", "canonical_face_model_open_mouth.obj", "cm", nullptr},
    {"makehuman", "makehuman_head_y5.9.obj", "dm", "lip_contact_ring_vertices_head.txt"},
};

DemoFace demo_face(const BundledFace& f,
                   const fs::path& samples,
                   const fs::path& out,
                   render::Renderer& renderer) {
    const fs::path dir = samples / f.name;
    const fs::path fout = out / f.name;
    fs::create_directories(fout);
    DemoFace report;
    report.name = f.name;
    // 1. Place the rig from the bundled landmarks.
    const auto mesh = rig::read_mesh(dir / f.mesh, rig::parse_unit(f.unit));
    const auto lm = rig::read_landmarks(dir / "landmarks.json", mesh.vertex_count());
    rig::PlaceOptions po;
    po.id = f.name;
    po.landmarks_name = (dir / "landmarks.json").string();
    po.mesh_path = fs::relative(fs::absolute(dir / f.mesh), fs::absolute(fout)).string();
    if (f.lip_line) po.lip_line = rig::read_vertex_loop((dir / f.lip_line).string());
    const auto placed = rig::place_rig(mesh, lm, po);
    report.rig = fout / "rig.json";
    rig::write_rig(report.rig, placed.rig);
    report.notes = placed.notes;
    const auto face = rig::load_rigged_face(report.rig);
    const rig::Deformer deformer(face.rig, face.mesh);
    std::size_t written = 1;
    // 2. Neutral from three views, with the muscles drawn.
    for (auto [view, name] : {std::pair{render::View::Front, "front"},
                              std::pair{render::View::Profile, "profile"},
                              std::pair{render::View::ThreeQuarter, "three-quarter"}}) {
        render::write_png(fout / (std::string("neutral_") + name + ".png"),
                          media::render_face(renderer,
                                             face,
                                             face.mesh.positions,
                                             view,
                                             view == render::View::Front));
        ++written;
    }
    // 3. Every actuator alone at full contraction, and a contact sheet of them.
    std::vector<render::Image> tiles;
    for (int id = 0; id < kActuatorCount; ++id) {
        Activations a;
        a[id] = face.rig.clamp(id)[1];
        const auto posed = deformer.pose(a);
        auto img = media::render_face(renderer, face, posed, render::View::Front, false);
        const std::string actuator(kActuatorNames[static_cast<std::size_t>(id)]);
        render::write_png(fout / ("muscle_" + actuator + ".png"), img);
        tiles.push_back(std::move(img));
        report.lips_at_full_contraction.emplace_back(
            actuator, rig::measure_lips_full(face.rig, posed, face.mesh.positions));
    }
    report.sheet = fout / "muscles_contact_sheet.png";
    render::write_png(report.sheet, media::contact_sheet(tiles, 7));
    ++written;
    // 4. The six emotions of the face's hand-authored starter library (issue 4).
    std::vector<render::Image> emotion_tiles;
    const auto starter = library::starter_library(deformer);
    for (const auto& e : starter.emotions)
        emotion_tiles.push_back(media::render_face(
            renderer, face, deformer.pose(e.contractions), render::View::Front, false));
    // rows: sadness fear contempt / surprise happiness anger
    render::write_png(fout / "emotions_contact_sheet.png", media::contact_sheet(emotion_tiles, 3));
    ++written;
    report.outputs = written + tiles.size();
    return report;
}

}  // namespace

DemoReport run_demo(const fs::path& samples, const fs::path& out, int size) {
    fs::create_directories(out);
    render::Renderer renderer(size, size);
    DemoReport report;
    for (const auto& f : kFaces) report.faces.push_back(demo_face(f, samples, out, renderer));
    return report;
}

}  // namespace oris::produce
