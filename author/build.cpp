// A viseme library from viseme targets: choose a target per code, fit it, keep its provenance.

#include "author/build.h"

#include <array>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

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

// The neutral posture (docs/model.md 15.2). Block-coordinate descent on the summed squared
// residual of the visemes over the shift delta = dims(N) - dims(rest): with the visemes' fits held,
// the sum is n |delta - (delta + mean residual)|^2 + const per dimension, so the best posture is
// the one nearest to delta + mean residual, which one more fit finds; then the visemes are refitted
// to their shifted targets. Up to the posture's prior, no round raises the sum; it stops when the
// shift moves less than kNeutralStepMm in every dimension, or after kNeutralMaxRounds.
constexpr int kNeutralMaxRounds = 60;
// Fewer visemes than this cannot tell a shared neutral from their own residuals.
constexpr std::size_t kNeutralMinTargets = 3;
// The posture's prior toward the rest (mm of residual per unit contraction, each actuator): the
// visemes' 1e-3 would let antagonists co-contract to fine-tune the shift.
constexpr double kNeutralRegulariserMm = 1.0;
constexpr double kNeutralStepMm = 0.005;

LipDimensions shifted(const LipDimensions& mm, const LipDimensions& delta) {
    LipDimensions out = mm;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        if (out[d] && delta[d]) *out[d] += *delta[d];
    }
    return out;
}

// The posture nearest to `want`: the speech functions fitted on top of each mentalis contraction
// of a grid over its clamp range (the mentalis raises the lower lip, which no speech function
// does; the grid holds the lip model at each of its values), the best kept. Returns its
// dimensions (none when no fit was usable); `n` receives its contractions.
constexpr int kMentalisSteps = 20;

struct MentalisGrid {
    int left = -1, right = -1;
    std::vector<double> value;
    std::vector<fit::LipModel> model;
    MentalisGrid(const fit::LipModel& m, const rig::Deformer& deformer)
        : left(find_actuator("mentalis_l")->value), right(find_actuator("mentalis_r")->value) {
        const double hi = std::min(deformer.rig().clamp(left)[1], deformer.rig().clamp(right)[1]);
        for (int k = 0; k <= kMentalisSteps; ++k) {
            Activations a;
            a[left] = a[right] = hi * k / kMentalisSteps;
            value.push_back(a[left]);
            model.push_back(k == 0 ? m : fit::with_fixed_actuators(m, deformer, a));
        }
    }
};

std::optional<LipDimensions> nearest_posture(const MentalisGrid& grid, const LipDimensions& want,
                                             const fit::FitOptions& fo, Activations& n) {
    double best_cost = std::numeric_limits<double>::infinity();
    std::optional<LipDimensions> best;  // none when no fit was usable
    Activations best_a = n;
    for (std::size_t k = 0; k < grid.value.size(); ++k) {
        Activations a = n;
        const auto r = fit::fit_pose(grid.model[k], fit::FitTarget{want, std::nullopt}, fo, a);
        const double m = grid.value[k];
        const double cost = r.final_cost + fo.regulariser * fo.regulariser * m * m;  // both sides
        if (!r.usable || !(cost < best_cost)) continue;
        best_cost = cost;
        best = r.achieved_mm;
        a[grid.left] = a[grid.right] = m;
        best_a = a;
    }
    n = best_a;
    return best;
}

NeutralFit solve_neutral(const fit::LipModel& model, const rig::Deformer& deformer,
                         const std::vector<LipDimensions>& targets, const fit::FitOptions& fo) {
    NeutralFit nf;
    LipDimensions delta;  // zero on every dimension some target observes
    for (const auto& t : targets)
        for (int i = 0; i < kLipDimCount; ++i)
            if (t.mm[static_cast<std::size_t>(i)]) delta.mm[static_cast<std::size_t>(i)] = 0.0;
    std::vector<Activations> warm(targets.size());
    Activations n;
    const MentalisGrid grid(model, deformer);
    for (int round = 0; round < kNeutralMaxRounds; ++round) {
        std::array<double, kLipDimCount> sum{};
        std::array<int, kLipDimCount> count{};
        double worst = 0;
        for (std::size_t v = 0; v < targets.size(); ++v) {
            const auto r = fit::fit_pose(model, fit::FitTarget{shifted(targets[v], delta), std::nullopt}, fo, warm[v]);
            worst = std::max(worst, r.max_residual_mm());
            for (int i = 0; i < kLipDimCount; ++i)
                if (const auto& x = r.residual_mm.mm[static_cast<std::size_t>(i)]) {
                    sum[static_cast<std::size_t>(i)] += *x;
                    ++count[static_cast<std::size_t>(i)];
                }
        }
        if (round == 0) nf.worst_before_mm = worst;
        LipDimensions want;  // the rest plus the unconstrained best shift
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (!delta.mm[k] || count[k] == 0) continue;
            want.mm[k] = model.neutral.mm[k].value_or(0.0) + *delta.mm[k] + sum[k] / count[k];
        }
        // The neutral frames are the clip's closed mouth (capture picks the least-open run), and
        // the rest is the rig's: the posture keeps the rest's openness.
        if (want[LipDim::Openness]) want[LipDim::Openness] = model.neutral[LipDim::Openness];
        fit::FitOptions prior = fo;
        prior.regulariser = kNeutralRegulariserMm;
        const auto achieved = nearest_posture(grid, want, prior, n);
        nf.iterations = round + 1;
        if (!achieved) break;  // keep the last shift
        double step = 0;
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (!delta.mm[k]) continue;
            const double next = achieved->mm[k].value_or(0.0) - model.neutral.mm[k].value_or(0.0);
            step = std::max(step, std::abs(next - *delta.mm[k]));
            delta.mm[k] = next;
        }
        if (step < kNeutralStepMm) break;
    }
    nf.contractions = n;
    nf.offset_mm = delta;
    return nf;
}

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
    // The targets of the covered codes on this rig, in code order (errors name file and target).
    auto target_of = [&](const fit::VisemeTarget& t, const std::string& where) {
        if (options.unit == fit::TargetUnit::Normalised) {
            if (!detail::any_observed(t.normalised))
                throw InvalidInput(where +
                                   ".normalised: no dimension observed (use --unit mm for a "
                                   "capture of this face)");
            return fit::denormalise(t.normalised, model);
        }
        if (!detail::any_observed(t.mm)) throw InvalidInput(where + ".mm: no dimension observed");
        return t.mm;
    };
    LipDimensions delta;  // the neutral posture's shift (fit_neutral), else nothing
    if (options.fit_neutral && by_code.size() < kNeutralMinTargets)
        report.notes.push_back("--fit-neutral needs targets of at least " + std::to_string(kNeutralMinTargets) +
                               " visemes (a shift shared by fewer would absorb their own residuals): the "
                               "neutral is taken to be the rest");
    if (options.fit_neutral && by_code.size() >= kNeutralMinTargets) {
        std::vector<LipDimensions> all;
        for (const auto& [code, t] : by_code) {
            const std::string where = targets_name + ": targets." + t->label;
            auto mm = target_of(*t, where);
            try {
                fit::check_target(mm, where + " on rig " + face.rig.id);
            } catch (const InvalidInput& err) {
                throw InvalidInput(std::string(err.what()) + " (the target is impossible on this face)");
            }
            all.push_back(std::move(mm));
        }
        report.neutral = solve_neutral(model, here.deformer, all, fo);
        delta = report.neutral->offset_mm;
    }
    // Fits normalised-or-mm dims `mm` (on this rig, before the neutral's shift) into an entry;
    // `where` names it in errors.
    auto fit_entry = [&](const LipDimensions& unshifted, const std::string& where, library::LibraryEntry& e) {
        try {
            fit::check_target(unshifted, where + " on rig " + face.rig.id);
        } catch (const InvalidInput& err) {
            throw InvalidInput(std::string(err.what()) + " (the target is impossible on this face)");
        }
        const LipDimensions mm = shifted(unshifted, delta);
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
        const LipDimensions mm = target_of(t, where);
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
