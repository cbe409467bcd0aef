// Validation: pose each library entry and compare its lips with its targets.

#include "author/validate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "author/detail/face_entries.h"
#include "fit/fit_pose.h"
#include "rig/measure.h"

namespace oris::author {

Validation validate_library(const library::VisemeLibrary& lib,
                            const rig::RiggedFace& face,
                            double tolerance_mm) {
    const detail::FaceModel here(face);
    Validation out;
    out.tolerance_mm = tolerance_mm;
    std::vector<glm::dvec3> posed;
    auto check = [&](const library::LibraryEntry& e, const std::string& name, bool viseme) {
        Verdict v;
        v.name = name;
        v.viseme = viseme;
        v.contractions = e.contractions;
        std::optional<LipDimensions> target;
        if (e.target_normalised && detail::any_observed(*e.target_normalised))
            target = fit::denormalise(*e.target_normalised, here.model);
        else if (e.target_mm && detail::any_observed(*e.target_mm) && lib.rig_id == face.rig.id)
            target = e.target_mm;
        if (!target) {
            v.why = e.target_mm
                        ? "targets in mm for rig '" + lib.rig_id + "' only: no normalised targets"
                        : "no targets";
            out.verdicts.push_back(v);
            return;
        }
        here.deformer.pose(e.contractions, posed);
        v.achieved = rig::measure_lips(face.rig, posed, face.mesh.positions);
        v.target = *target;
        v.checked = true;
        v.pass = true;
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto d = static_cast<LipDim>(i);
            if (!v.target[d]) continue;
            const double r = *v.achieved[d] - *v.target[d];
            v.residual[d] = r;
            if (std::abs(r) > v.worst_mm || (v.worst_mm == 0 && i == 0)) {
                v.worst_mm = std::abs(r);
                v.worst_dim = d;
            }
            if (!(std::abs(r) <= tolerance_mm)) v.pass = false;
        }
        out.verdicts.push_back(v);
    };
    detail::for_each_entry(lib, check);
    // Worst first; unchecked entries last.
    std::stable_sort(
        out.verdicts.begin(), out.verdicts.end(), [](const Verdict& a, const Verdict& b) {
            if (a.checked != b.checked) return a.checked;
            return a.worst_mm > b.worst_mm;
        });
    for (const auto& v : out.verdicts) {
        if (!v.checked) continue;
        ++out.checked;
        (v.pass ? out.passed : out.failed) += 1;
    }
    out.unchecked = static_cast<int>(out.verdicts.size()) - out.checked;
    return out;
}

}  // namespace oris::author
