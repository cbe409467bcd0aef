// Refitting a library onto another rig by its normalised targets.

#include "author/refit.h"

#include <algorithm>
#include <memory>

#include "author/detail/face_entries.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"

namespace oris::author {

RefitReport refit_library(const library::VisemeLibrary& lib,
                          const std::string& library_name,
                          const rig::RiggedFace& face,
                          const RefitOptions& options) {
    std::unique_ptr<rig::Deformer> source_deformer;  // poses entries without targets
    if (options.source)
        source_deformer =
            std::make_unique<rig::Deformer>(options.source->rig, options.source->mesh);
    const detail::FaceModel here(face);
    const auto& model = here.model;
    RefitReport report;
    report.tolerance_mm =
        options.tolerance_mm ? *options.tolerance_mm
                             : std::max(1.0, 0.05 * model.neutral[LipDim::Width].value_or(0));
    fit::FitOptions fo;
    fo.reach_tolerance_mm = report.tolerance_mm;
    library::VisemeLibrary& out = report.library;
    out = lib;
    out.rig_id = face.rig.id;
    out.face_scale_mm = face.rig.face_scale_mm;
    auto refit_entry = [&](library::LibraryEntry& e, const std::string& name, bool viseme) {
        std::optional<LipDimensions> normalised = e.target_normalised;
        if (normalised && !detail::any_observed(*normalised)) normalised.reset();
        if (!normalised && source_deformer) {
            const auto m = rig::measure_lips_full(options.source->rig,
                                                  source_deformer->pose(e.contractions),
                                                  options.source->mesh.positions);
            normalised = m.normalised;
        }
        if (!normalised) {
            report.carried.push_back(name);
            if (e.provenance) e.provenance->method = "carried over by contractions (no targets)";
            return;
        }
        // Emotions keep their expression muscles (ids 12-25) and refit the speech ones on top.
        const auto m =
            viseme ? model : fit::with_fixed_actuators(model, here.deformer, e.contractions);
        Activations a = e.contractions;  // warm start from the source contractions
        const auto r = fit::transfer_pose(m, *normalised, fo, a);
        if (!r.usable)
            throw InvalidInput(library_name + ": " + name + ": refit failed: " + r.message);
        report.fit_time_ms += r.time_ms;
        if (viseme)
            for (int i = fit::kParamCount; i < kActuatorCount; ++i) a[i] = 0;  // visemes: ids 0-11
        e.contractions = a;
        e.target_normalised = *normalised;
        e.target_mm = fit::denormalise(*normalised, model);
        library::Provenance p = e.provenance.value_or(library::Provenance{});
        p.source =
            "refit of " + (lib.rig_id.empty() ? library_name : lib.rig_id) + " (" + p.source + ")";
        p.fit_residual_mm = r.max_residual_mm();
        p.method = "refit";
        e.provenance = p;
        ++report.refitted;
        report.worst_residual_mm = std::max(report.worst_residual_mm, r.max_residual_mm());
        if (!r.out_of_reach.empty()) report.out_of_reach.push_back({name, r.out_of_reach});
    };
    detail::for_each_entry(out, refit_entry);
    return report;
}

}  // namespace oris::author
