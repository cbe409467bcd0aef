// oris demo: the main job on the bundled samples, as far as the pipeline exists: place the rigs
// of both bundled faces, pose every actuator, render them, write contact sheets.

#include <iostream>

#include "cli/common.h"
#include "cli/registry.h"
#include "library/starter.h"
#include "rig/landmarks.h"
#include "rig/measure.h"
#include "rig/place.h"

namespace oris::cli {
namespace {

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

}  // namespace

void add_demo_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("demo", "place the rigs of the bundled faces, pose and render every muscle");
    struct Opts {
        std::string out = "oris-demo", samples;
        int width = 480, height = 480;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("-o,--output", o->out, "output folder")->capture_default_str();
    cmd->add_option("--samples", o->samples, "samples folder (default: the bundled samples/)");
    cmd->add_option("--size", o->width, "image size in pixels")->capture_default_str()->check(CLI::Range(64, 4096));
    cmd->callback([o, &report] {
        namespace fs = std::filesystem;
        const fs::path samples = o->samples.empty() ? samples_dir() : fs::path(o->samples);
        const fs::path out = o->out;
        fs::create_directories(out);
        render::Renderer renderer(o->width, o->width);
        nlohmann::ordered_json faces = nlohmann::ordered_json::array();
        for (const auto& f : kFaces) {
            const fs::path dir = samples / f.name;
            const fs::path fout = out / f.name;
            fs::create_directories(fout);
            // 1. Place the rig from the bundled landmarks.
            const auto mesh = rig::read_mesh(dir / f.mesh, rig::parse_unit(f.unit));
            const auto lm = rig::read_landmarks(dir / "landmarks.json", mesh.vertex_count());
            rig::PlaceOptions po;
            po.id = f.name;
            po.mesh_path = fs::relative(fs::absolute(dir / f.mesh), fs::absolute(fout)).string();
            if (f.lip_line) po.lip_line = rig::read_vertex_loop((dir / f.lip_line).string());
            const auto placed = rig::place_rig(mesh, lm, po);
            const fs::path rig_path = fout / "rig.json";
            rig::write_rig(rig_path, placed.rig);
            const auto face = rig::load_rigged_face(rig_path);
            const rig::Deformer deformer(face.rig, face.mesh);
            // 2. Neutral from three views, with the muscles drawn.
            std::vector<std::string> written{rig_path.string()};
            for (auto [view, name] : {std::pair{render::View::Front, "front"},
                                      std::pair{render::View::Profile, "profile"},
                                      std::pair{render::View::ThreeQuarter, "three-quarter"}}) {
                const fs::path p = fout / (std::string("neutral_") + name + ".png");
                render::write_png(p, media::render_face(renderer, face, face.mesh.positions, view, view == render::View::Front));
                written.push_back(p.string());
            }
            // 3. Every actuator alone at full contraction, and a contact sheet of them.
            std::vector<render::Image> tiles;
            nlohmann::ordered_json poses = nlohmann::ordered_json::object();
            for (int id = 0; id < kActuatorCount; ++id) {
                Activations a;
                a[id] = face.rig.clamp(id)[1];
                const auto posed = deformer.pose(a);
                auto img = media::render_face(renderer, face, posed, render::View::Front, false);
                const fs::path p = fout / ("muscle_" + std::string(kActuatorNames[static_cast<std::size_t>(id)]) + ".png");
                render::write_png(p, img);
                tiles.push_back(std::move(img));
                poses[std::string(kActuatorNames[static_cast<std::size_t>(id)])] = lip_json(face.rig, posed, face.mesh.positions)["mm"];
            }
            const fs::path sheet = fout / "muscles_contact_sheet.png";
            render::write_png(sheet, media::contact_sheet(tiles, 7));
            written.push_back(sheet.string());
            // 4. The six emotions of the face's hand-authored starter library (issue 4).
            std::vector<render::Image> emotion_tiles;
            const auto starter = library::starter_library(deformer);
            for (const auto& e : starter.emotions)
                emotion_tiles.push_back(
                    media::render_face(renderer, face, deformer.pose(e.contractions), render::View::Front, false));
            // rows: sadness fear contempt / surprise happiness anger
            const fs::path emotions = fout / "emotions_contact_sheet.png";
            render::write_png(emotions, media::contact_sheet(emotion_tiles, 3));
            written.push_back(emotions.string());
            faces.push_back({{"face", f.name}, {"rig", rig_path.string()}, {"sheet", sheet.string()},
                             {"outputs", written.size() + tiles.size()}, {"lips_at_full_contraction", poses}});
            report.lines.push_back(std::string(f.name) + ": rig " + rig_path.string() + ", " +
                                   std::to_string(written.size() + tiles.size()) + " files; contact sheet " + sheet.string());
            for (const auto& n : placed.notes) report.lines.push_back("  " + n);
        }
        report.summary = {{"command", "demo"}, {"output", out.string()}, {"faces", faces}};
        report.lines.push_back("demo outputs are in " + fs::absolute(out).string());
    });
}

namespace {
const CommandRegistrar kDemoRegistrar(0, add_demo_command);
}  // namespace

}  // namespace oris::cli
