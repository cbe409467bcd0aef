#include "produce/demo.h"

#include "library/starter.h"
#include "media/face_image.h"
#include "produce/pose.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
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
    {"ict", "ict_face_only.obj", "cm", nullptr},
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
    // teeth, gums, tongue and eyes from the bundled asset, placed from the landmarks
    std::string why;
    const auto placed_parts = bundled_mouth_parts(face, samples, &why);
    if (!placed_parts) throw InvalidInput(f.name + std::string(": mouth parts: ") + why);
    const auto& parts = *placed_parts;
    std::size_t written = 1;
    // 2. Neutral from three views, with the muscles drawn.
    for (auto [view, name] : {std::pair{render::View::Front, "front"},
                              std::pair{render::View::Profile, "profile"},
                              std::pair{render::View::ThreeQuarter, "three-quarter"}}) {
        const auto extra = media::extra_parts(parts, parts.rest);
        render::write_png(fout / (std::string("neutral_") + name + ".png"),
                          media::render_face(renderer,
                                             face,
                                             face.mesh.positions,
                                             view,
                                             view == render::View::Front,
                                             &extra));
        ++written;
    }
    // 3. Every actuator alone at full contraction, and a contact sheet of them.
    std::vector<media::SheetCell> cells;
    for (int id = 0; id < kActuatorCount; ++id) {
        Activations a;
        a[id] = face.rig.clamp(id)[1];
        const auto posed = deformer.pose(a);
        auto img = face_picture(renderer, face, deformer, a, &parts);
        const std::string actuator(kActuatorNames[static_cast<std::size_t>(id)]);
        render::write_png(fout / ("muscle_" + actuator + ".png"), img);
        cells.push_back({std::move(img), actuator, "contraction " + fixed(a[id], 2)});
        report.lips_at_full_contraction.emplace_back(
            actuator, rig::measure_lips_full(face.rig, posed, face.mesh.positions));
    }
    report.sheet = fout / "muscles_contact_sheet.png";
    render::write_png(report.sheet, media::labelled_sheet(cells, 7));
    ++written;
    // 4. The six emotions and the 56 visemes of the face's hand-authored starter library.
    const auto starter = library::starter_library(deformer);
    const int tile = renderer.width();
    // rows: sadness fear contempt / surprise happiness anger
    render::write_png(fout / "emotions_contact_sheet.png",
                      library_sheet(starter, face, SheetContent::Emotions, {}, tile, 3, &parts).image);
    render::write_png(fout / "visemes_contact_sheet.png",
                      library_sheet(starter, face, SheetContent::Visemes, {}, tile / 2, 8, &parts).image);
    written += 2;
    report.outputs = written + cells.size();
    return report;
}

}  // namespace

DemoReport run_demo(const fs::path& samples, const fs::path& out, int size) {
    fs::create_directories(out);
    render::Renderer renderer(size, size, render::kStillSamples);
    DemoReport report;
    for (const auto& f : kFaces) report.faces.push_back(demo_face(f, samples, out, renderer));
    return report;
}

}  // namespace oris::produce
