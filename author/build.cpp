// A viseme library from viseme targets: choose a target per code, fit it, keep its provenance.

#include "author/build.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "author/detail/face_entries.h"
#include "fit/viseme_pool.h"
#include "rig/vocab/errors.h"
#include "speech/phonemes.h"

namespace oris::author {
namespace {

// The observed normalised target of a code (the one its chosen label carries).
using ByCode = std::map<int, const fit::VisemeTarget*>;

// Fills the uncovered codes (silence stays as it is): from the observed codes of the same lip
// class, else from the base's targets rescaled per dimension to the observed amplitudes.
// A starter dimension whose summed |amplitude| over the observed codes is below this (face
// scales) gives no rescaling factor; factors are held to kStarterScaleRange.
constexpr double kMinStarterAmplitude = 1e-3;
constexpr std::pair<double, double> kStarterScaleRange{0.25, 4.0};

template <class FitEntry>
void fill(BuildReport& report, const ByCode& by_code, const fit::LipModel& model, FitEntry&& fit_entry,
          const BuildOptions& options) {
    library::VisemeLibrary& lib = report.library;
    const library::VisemeLibrary* base = options.base ? &options.base->library : nullptr;
    // Amplitude of the observed against the starter, per dimension.
    if (base) {
        for (int d = 0; d < kLipDimCount; ++d) {
            const auto dim = static_cast<LipDim>(d);
            double obs = 0, ref = 0;
            for (const auto& [code, t] : by_code) {
                const auto& be = base->visemes[static_cast<std::size_t>(code)];
                if (!t->normalised[dim] || !be.target_normalised || !(*be.target_normalised)[dim]) continue;
                obs += std::abs(*t->normalised[dim]);
                ref += std::abs(*(*be.target_normalised)[dim]);
            }
            if (ref > kMinStarterAmplitude)
                report.starter_scale[dim] = std::clamp(obs / ref, kStarterScaleRange.first, kStarterScaleRange.second);
        }
    }
    for (int v = 1; v < library::kVisemeCount; ++v) {  // 0 is silence: rest or the base's
        if (by_code.count(v)) continue;
        const std::string code(library::kVisemeCodes[static_cast<std::size_t>(v)]);
        const auto cls = speech::lip_class(v);
        std::vector<const fit::VisemeTarget*> same;
        std::string codes;
        for (const auto& [c, t] : by_code)
            if (c != 0 && speech::lip_class(c) == cls) {
                same.push_back(t);
                if (!codes.empty()) codes += ' ';
                codes += library::kVisemeCodes[static_cast<std::size_t>(c)];
            }
        LipDimensions norm;
        std::string from;
        if (!same.empty()) {
            for (int d = 0; d < kLipDimCount; ++d) {
                const auto dim = static_cast<LipDim>(d);
                std::vector<double> vals;
                for (const auto* t : same)
                    if (t->normalised[dim]) vals.push_back(*t->normalised[dim]);
                if (!vals.empty()) norm[dim] = fit::median(vals);
            }
            from = "lip class of " + codes;
        } else if (base && base->visemes[static_cast<std::size_t>(v)].target_normalised) {
            const auto& bt = *base->visemes[static_cast<std::size_t>(v)].target_normalised;
            for (int d = 0; d < kLipDimCount; ++d) {
                const auto dim = static_cast<LipDim>(d);
                if (bt[dim]) norm[dim] = *bt[dim] * report.starter_scale[dim].value_or(1.0);
            }
            from = "starter rescaled";
        } else {
            continue;  // keeps the base's entry (or rest)
        }
        if (!detail::any_observed(norm)) continue;
        library::LibraryEntry e;
        const auto r = fit_entry(fit::denormalise(norm, model), "filled viseme " + code, e);
        library::Provenance p;
        p.source = from;
        p.samples = 0;
        p.fit_residual_mm = r.max_residual_mm();
        p.method = same.empty() ? "filled: starter rescaled" : "filled: lip class";
        e.provenance = p;
        lib.visemes[static_cast<std::size_t>(v)] = e;
        report.filled.push_back({code, from, r.max_residual_mm()});
    }
}

}  // namespace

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
    // Fits normalised-or-mm dims `mm` (on this rig) into an entry; `where` names it in errors.
    auto fit_entry = [&](const LipDimensions& mm, const std::string& where, library::LibraryEntry& e) {
        try {
            fit::check_target(mm, where + " on rig " + face.rig.id);
        } catch (const InvalidInput& err) {
            throw InvalidInput(std::string(err.what()) + " (the target is impossible on this face)");
        }
        Activations a;
        auto r = fit::fit_pose(model, fit::FitTarget{mm, std::nullopt}, fo, a);
        if (!r.usable) throw InvalidInput(where + ": the fit failed: " + r.message);
        e.contractions = a;
        e.target_mm = mm;
        e.target_normalised = fit::normalise(mm, model);
        return r;
    };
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
        LipDimensions mm;
        if (options.unit == fit::TargetUnit::Normalised) {
            if (!detail::any_observed(t.normalised))
                throw InvalidInput(where +
                                   ".normalised: no dimension observed (use --unit mm for a "
                                   "capture of this face)");
            mm = fit::denormalise(t.normalised, model);
        } else {
            if (!detail::any_observed(t.mm))
                throw InvalidInput(where + ".mm: no dimension observed");
            mm = t.mm;
        }
        library::LibraryEntry e;
        const auto r = fit_entry(mm, where, e);
        library::Provenance p;
        p.source = targets.source;
        p.frames = t.frames;
        p.samples = t.samples;
        p.spread_mm = t.spread_mm;
        p.fit_residual_mm = r.max_residual_mm();
        p.method = "fit";
        if (!t.observations.empty() && targets.sources.size() > 1) {
            p.method = "fit of the pooled median";
            for (const auto& o : t.observations) p.clips.push_back(o.clip);
        }
        e.provenance = p;
        entry = e;
        report.worst_residual_mm = std::max(report.worst_residual_mm, r.max_residual_mm());
        report.fitted.push_back(
            {code, t.label, r.max_residual_mm(), r.iterations, r.symmetric, r.out_of_reach});
    }
    if (options.fill_uncovered && options.unit == fit::TargetUnit::Normalised) fill(report, by_code, model, fit_entry, options);
    if (!options.base)
        for (auto& e : lib.emotions) e = library::LibraryEntry{};
    return report;
}

}  // namespace oris::author
