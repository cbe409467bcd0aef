// oris demo: the main job on the bundled samples, as far as the pipeline exists (produce/demo.h):
// place the rigs of both bundled faces, pose every actuator, render them, write contact sheets.

#include "cli/common.h"
#include "cli/registry.h"
#include "produce/demo.h"

namespace oris::cli {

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
        const auto demo = produce::run_demo(samples, out, o->width);
        nlohmann::ordered_json faces = nlohmann::ordered_json::array();
        for (const auto& f : demo.faces) {
            nlohmann::ordered_json poses = nlohmann::ordered_json::object();
            for (const auto& [actuator, lips] : f.lips_at_full_contraction)
                poses[actuator] = lip_mm_json(lips.mm);
            faces.push_back({{"face", f.name}, {"rig", f.rig.string()}, {"sheet", f.sheet.string()},
                             {"outputs", f.outputs}, {"lips_at_full_contraction", poses}});
            report.lines.push_back(f.name + ": rig " + f.rig.string() + ", " + std::to_string(f.outputs) +
                                   " files; contact sheet " + f.sheet.string());
            for (const auto& n : f.notes) report.lines.push_back("  " + n);
        }
        report.summary = {{"command", "demo"}, {"output", out.string()}, {"faces", faces}};
        report.lines.push_back("demo outputs are in " + fs::absolute(out).string());
    });
}

namespace {
const CommandRegistrar kDemoRegistrar(0, add_demo_command);
}  // namespace

}  // namespace oris::cli
