// oris export: a rigged face and its library as one glTF 2.0 binary with named morph targets.

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/arkit_targets.h"
#include "cli/common.h"
#include "cli/registry.h"
#include "gltf/glb.h"
#include "gltf/viewer.h"
#include "library/morph_targets.h"
#include "produce/animate_to_video.h"
#include "produce/pose.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"

namespace oris::cli {

void add_export_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("export", "write a face and its library as glTF 2.0 (.glb) with named morph targets");
    struct Opts {
        std::string rig, library, out, names = "dectalk";
        bool muscles = false, no_parts = false;
        ArkitArgs arkit;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--rig", o->rig, "rig file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--library", o->library, "viseme library (default: the rig's starter library)")
        ->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->out, "glTF binary to write (.glb)")->required();
    cmd->add_option("--names", o->names, "targets: dectalk (56 visemes + 6 emotions), oculus (15 visemes), arkit (the ARKit shapes the muscles make), all")
        ->capture_default_str();
    cmd->add_flag("--muscles", o->muscles, "also one target per muscle at full contraction, per eyelid and cheek channel and per tongue posture, and the jaw as a joint");
    cmd->add_flag("--no-parts", o->no_parts, "leave out the teeth, gums, tongue and eyes");
    add_arkit_options(cmd, o->arkit);
    cmd->callback([o, &report] {
        if (lower_extension(o->out) != ".glb") throw InvalidInput("-o: '" + o->out + "': expected a .glb file");
        const auto set = library::parse_name_set(o->names);
        const auto face = rig::load_rigged_face(o->rig);
        const auto lib = produce::library_or_starter(o->library, face);
        gltf::GlbRequest request;
        auto named = named_targets(set, lib, face, o->arkit);
        request.targets = std::move(named.entries);
        if (named.arkit) request.mesh_extras_json = R"({"arkit": )" + named.arkit->json() + "}";
        if (o->muscles) {
            for (auto& e : library::muscle_entries(face.rig)) request.targets.push_back(std::move(e));
            for (auto& e : library::channel_entries()) request.targets.push_back(std::move(e));
            request.jaw_joint = true;
        }
        // teeth, gums, tongue and eyes, when the bundled asset places on this face
        const auto parts = o->no_parts ? std::nullopt : produce::bundled_mouth_parts(face, samples_dir());
        if (parts) request.parts = &*parts;
        const auto r = gltf::write_glb(o->out, face, request);
        report.summary = {{"command", "export"},
                          {"output", o->out},
                          {"names", o->names},
                          {"muscles", o->muscles},
                          {"vertices", r.vertices},
                          {"part_vertices", r.part_vertices},
                          {"triangles", r.triangles},
                          {"materials", r.primitives},
                          {"targets", r.targets},
                          {"sparse_targets", r.sparse_targets},
                          {"bytes", r.bytes}};
        report.lines.push_back("wrote " + o->out + ": " + std::to_string(r.vertices) + " vertices, " +
                               std::to_string(r.targets) + " morph targets (" + std::to_string(r.sparse_targets) +
                               " sparse), " + std::to_string(r.bytes) + " bytes");
        if (named.arkit) report_arkit(*named.arkit, report);
    });
}

void add_view_command(CLI::App& app, Report& report) {
    auto* cmd = app.add_subcommand("view", "write one self-contained HTML page that shows a .glb: sliders per morph target, its animation with audio");
    struct Opts {
        std::string glb, out;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("glb", o->glb, "glTF binary (oris export, oris animate -o speech.glb)")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->out, "HTML page to write")->required();
    cmd->callback([o, &report] {
        // three.js from the installed npm package (web/install.sh); $ORIS_WEB overrides the folder
        const char* env = std::getenv("ORIS_WEB");
        const std::filesystem::path web = env ? std::filesystem::path(env) : std::filesystem::path(ORIS_SOURCE_DIR) / "web";
        const auto r = gltf::write_viewer(o->glb, o->out, web / "node_modules" / "three");
        report.summary = {{"command", "view"},
                          {"input", o->glb},
                          {"output", o->out},
                          {"targets", r.target_names.size()},
                          {"animated", r.animated},
                          {"audio", r.audio},
                          {"bytes", r.bytes}};
        report.lines.push_back("wrote " + o->out + ": " + std::to_string(r.target_names.size()) + " sliders" +
                               (r.animated ? ", an animation" : "") + (r.audio.empty() ? "" : " with " + r.audio) +
                               ", " + std::to_string(r.bytes) + " bytes");
    });
}

namespace {
const CommandRegistrar kExportRegistrar(80, add_export_command);
const CommandRegistrar kViewRegistrar(81, add_view_command);
}  // namespace

}  // namespace oris::cli
