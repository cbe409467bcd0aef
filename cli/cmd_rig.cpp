// oris rig place: build a complete rig for any mesh from its 68 landmarks.

#include <iostream>

#include "cli/common.h"
#include "cli/registry.h"
#include "rig/landmarks.h"
#include "rig/place.h"

namespace oris::cli {

void add_rig_command(CLI::App& app, Report& report) {
    auto* rig_cmd = &subcommand_group(app, "rig", "build and inspect muscle rigs");
    auto* place = rig_cmd->add_subcommand("place", "place the 25 muscles and the jaw on a mesh from its landmarks");
    struct Opts {
        std::string mesh, landmarks, out, unit = "cm", lip_line, id;
        double jaw_deg = rig::PlaceOptions{}.jaw_max_angle_deg;
    };
    auto o = std::make_shared<Opts>();
    place->add_option("--mesh", o->mesh, "face mesh (OBJ, PLY, OFF, STL)")->required()->check(CLI::ExistingFile);
    place->add_option("--landmarks", o->landmarks, "landmark file (JSON, ibug68)")->required()->check(CLI::ExistingFile);
    place->add_option("-o,--output", o->out, "rig file to write (JSON)")->required();
    place->add_option("--unit", o->unit, "length unit of the mesh file: mm, cm, dm, m, in")->capture_default_str();
    place->add_option("--lip-line", o->lip_line, "file naming the closed vertex loop of the lip contact (0-based ids)")
        ->check(CLI::ExistingFile);
    place->add_option("--id", o->id, "rig id (default: the mesh file's stem)")->check(utf8_text());
    place->add_option("--jaw-max-deg", o->jaw_deg, "jaw angle at full contraction, degrees")
        ->capture_default_str()->check(CLI::Range(1.0, 45.0));
    place->callback([o, &report] {
        const auto unit = rig::parse_unit(o->unit);
        const auto mesh = rig::read_mesh(o->mesh, unit);
        const auto lm = rig::read_landmarks(o->landmarks, mesh.vertex_count());
        rig::PlaceOptions po;
        // a stem that is not UTF-8 gives an id with \xNN for each such byte (the rig file then
        // refuses the mesh path itself, naming mesh.path)
        po.id = o->id;
        if (po.id.empty()) {
            po.id = std::filesystem::path(o->mesh).stem().string();
            if (!is_utf8(po.id)) po.id = show_bytes(po.id);
        }
        // Store the mesh path relative to the rig file so the pair can move together.
        const auto out_dir = std::filesystem::absolute(o->out).parent_path();
        po.mesh_path = std::filesystem::relative(std::filesystem::absolute(o->mesh), out_dir).string();
        po.jaw_max_angle_deg = o->jaw_deg;
        po.landmarks_name = o->landmarks;
        if (!o->lip_line.empty()) po.lip_line = rig::read_vertex_loop(o->lip_line);
        const auto placed = rig::place_rig(mesh, lm, po);
        rig::write_rig(o->out, placed.rig);
        report.summary = {{"command", "rig place"},
                          {"rig", o->out},
                          {"id", placed.rig.id},
                          {"vertices", placed.mesh.vertex_count()},
                          {"added_vertices", placed.rig.lip_cut.size()},
                          {"face_scale_mm", placed.rig.face_scale_mm},
                          {"notes", placed.notes}};
        report.lines.push_back("wrote " + o->out + " (" + placed.rig.id + ", " +
                               std::to_string(placed.mesh.vertex_count()) + " vertices, face scale " +
                               std::to_string(placed.rig.face_scale_mm) + " mm)");
        for (const auto& n : placed.notes) report.lines.push_back("  " + n);
    });
}

namespace {
const CommandRegistrar kRigRegistrar(10, add_rig_command);
}  // namespace

}  // namespace oris::cli
