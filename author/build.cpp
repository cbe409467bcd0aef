// A viseme library from viseme targets: choose a target per code, fit it, keep its provenance.

#include "author/build.h"

#include <algorithm>
#include <map>

#include "author/detail/face_entries.h"
#include "rig/vocab/errors.h"
#include "speech/phonemes.h"

namespace oris::author {

BuildReport build_library(const rig::RiggedFace& face,
                          const fit::VisemeTargets& targets,
                          const std::string& targets_name,
                          const BuildOptions& options) {
    const detail::FaceModel here(face);
    const auto& model = here.model;
    speech::PhoneSet set;
    try {
        set = speech::parse_phone_set(targets.phone_set);
    } catch (const InvalidInput& e) {
        throw InvalidInput(targets_name + ": phone_set: " + e.what());
    }
    BuildReport report;
    library::VisemeLibrary& lib = report.library;
    if (options.base) {
        lib = options.base->library;
        if (lib.rig_id != face.rig.id)
            report.notes.push_back("base library " + options.base->name + " was made for rig '" +
                                   lib.rig_id + "', not '" + face.rig.id +
                                   "': carried-over contractions may look different here");
    }
    lib.rig_id = face.rig.id;
    lib.face_scale_mm = face.rig.face_scale_mm;
    // One target per DECtalk code: labels that map to the same code keep the best sampled one.
    std::map<int, const fit::VisemeTarget*> by_code;
    for (const auto& t : targets.targets) {
        const auto code = speech::map_phone(t.label, set);
        if (!code) {
            report.unmapped.push_back(t.label);
            report.notes.push_back("label '" + t.label + "' is not a " + targets.phone_set +
                                   " phone: ignored");
            continue;
        }
        auto& slot = by_code[*code];
        if (slot)
            report.notes.push_back(
                "labels '" + slot->label + "' and '" + t.label + "' are both viseme '" +
                std::string(library::kVisemeCodes[static_cast<std::size_t>(*code)]) +
                "': kept the one with more samples");
        if (!slot || t.samples > slot->samples) slot = &t;
    }
    fit::FitOptions fo;
    fo.reach_tolerance_mm = options.tolerance_mm;
    for (int v = 0; v < library::kVisemeCount; ++v) {
        const std::string code(library::kVisemeCodes[static_cast<std::size_t>(v)]);
        auto& entry = lib.visemes[static_cast<std::size_t>(v)];
        const auto it = by_code.find(v);
        if (it == by_code.end()) {
            report.uncovered.push_back(code);
            if (!options.base) entry = library::LibraryEntry{};  // left at rest
            continue;
        }
        const fit::VisemeTarget& t = *it->second;
        const std::string where = targets_name + ": targets." + t.label;
        fit::FitTarget ft;
        if (options.unit == fit::TargetUnit::Normalised) {
            if (!detail::any_observed(t.normalised))
                throw InvalidInput(where +
                                   ".normalised: no dimension observed (use --unit mm for a "
                                   "capture of this face)");
            ft.mm = fit::denormalise(t.normalised, model);
        } else {
            if (!detail::any_observed(t.mm))
                throw InvalidInput(where + ".mm: no dimension observed");
            ft.mm = t.mm;
        }
        try {
            fit::check_target(ft.mm, where + " on rig " + face.rig.id);
        } catch (const InvalidInput& e) {
            throw InvalidInput(std::string(e.what()) + " (the target is impossible on this face)");
        }
        Activations a;
        const auto r = fit::fit_pose(model, ft, fo, a);
        if (!r.usable) throw InvalidInput(where + ": the fit failed: " + r.message);
        library::LibraryEntry e;
        e.contractions = a;
        e.target_mm = ft.mm;
        e.target_normalised = fit::normalise(ft.mm, model);
        library::Provenance p;
        p.source = targets.source;
        p.frames = t.frames;
        p.samples = t.samples;
        p.spread_mm = t.spread_mm;
        p.fit_residual_mm = r.max_residual_mm();
        p.method = "fit";
        e.provenance = p;
        entry = e;
        report.worst_residual_mm = std::max(report.worst_residual_mm, r.max_residual_mm());
        report.fitted.push_back(
            {code, t.label, r.max_residual_mm(), r.iterations, r.symmetric, r.out_of_reach});
    }
    if (!options.base)
        for (auto& e : lib.emotions) e = library::LibraryEntry{};
    return report;
}

}  // namespace oris::author
