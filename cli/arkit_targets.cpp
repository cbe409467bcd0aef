// The named morph targets with the ARKit shapes (cli/arkit_targets.h).

#include "cli/arkit_targets.h"

#include "rig/vocab/format.h"

namespace oris::cli {

void add_arkit_options(CLI::App* cmd, ArkitArgs& a) {
    cmd->add_option("--arkit-rig", a.rig, "ARKit names: the rig of the scans (default: samples/ict/rig.json)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--arkit-shapes", a.shapes,
                    "ARKit names: folder of ARKit-named scans of that rig's mesh (default: samples/ict/shapes)")
        ->check(CLI::ExistingDirectory);
    cmd->add_option("--arkit-tolerance-mm", a.tolerance_mm,
                    "ARKit names: a residual always allowed (mm)")
        ->capture_default_str()
        ->check(CLI::Range(0.01, 100.0));
    cmd->add_option("--arkit-relative-tolerance", a.relative_tolerance,
                    "ARKit names: the share of a scan's largest motion allowed as residual (a shape further off is left out)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 0.99));
}

author::ArkitShapes arkit_shapes(const rig::RiggedFace& face, const ArkitArgs& a) {
    const auto rig = a.rig.empty() ? samples_dir() / "ict" / "rig.json" : std::filesystem::path(a.rig);
    const auto shapes = a.shapes.empty() ? samples_dir() / "ict" / "shapes" : std::filesystem::path(a.shapes);
    const auto source = author::read_arkit_source(rig, shapes);
    author::ArkitOptions o;
    o.tolerance_mm = a.tolerance_mm;
    o.relative_tolerance = a.relative_tolerance;
    return author::make_arkit_shapes(face, source, o);
}

NamedTargets named_targets(library::NameSet set,
                           const library::VisemeLibrary& lib,
                           const rig::RiggedFace& face,
                           const ArkitArgs& a) {
    NamedTargets out;
    if (set != library::NameSet::Arkit) out.entries = library::named_entries(set, lib, face.rig);
    if (set == library::NameSet::Arkit || set == library::NameSet::All) {
        out.arkit = arkit_shapes(face, a);
        for (auto& e : out.arkit->made()) out.entries.push_back(std::move(e));
    }
    return out;
}

void report_arkit(const author::ArkitShapes& shapes, Report& report, bool curves) {
    report.summary["arkit"] = nlohmann::ordered_json::parse(shapes.json());
    const auto made = shapes.made();
    std::string names;
    for (const auto& m : made) names += (names.empty() ? "" : ", ") + m.name;
    report.lines.push_back("ARKit shapes made (every lip, brow and nose dimension within " +
                           fixed(shapes.tolerance_mm, 2) + " mm or " + fixed(100 * shapes.relative_tolerance, 0) +
                           "% of the scan's motion): " + std::to_string(made.size()) + " of " + std::to_string(shapes.shapes.size()) +
                           (names.empty() ? "" : ": " + names));
    for (const auto* s : shapes.left_out()) report.lines.push_back("  left out " + s->name + ": " + s->reason);
    if (curves)
        report.lines.push_back("ARKit curves: the " + std::to_string(shapes.left_out().size()) +
                               " names left out are written as 0 columns");
}

}  // namespace oris::cli
