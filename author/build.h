#pragma once
//! \file A viseme library built from viseme targets (`oris fit --targets`): each DECtalk code
//! covered by a target label gets the speech contractions fitted to that target on this rig,
//! with its targets and provenance; the codes no target covers stay at rest or keep the entry of
//! a base library.

#include <optional>
#include <string>
#include <vector>

#include "fit/fit_pose.h"
#include "fit/fit_track.h"
#include "fit/viseme_targets.h"
#include "library/viseme_library.h"
#include "rig/rig_io.h"

namespace oris::author {

//! A library whose entries fill the visemes no target covers (and keep its emotions).
struct BaseLibrary {
    library::VisemeLibrary library;
    std::string name;  //!< its file, for the notes
};

struct BuildOptions {
    fit::TargetUnit unit = fit::TargetUnit::Normalised;  //!< which of the targets' values to fit
    double tolerance_mm = 0.5;  //!< a residual beyond this is reported out of reach
    std::optional<BaseLibrary> base;
    //! Fit the codes no target covers instead of leaving them at rest or at the base's entry:
    //! from the observed codes of the same lip class (the median of their targets), else from the
    //! base's entry target rescaled to the observed amplitudes (needs a base with targets: the
    //! starter library). Filled entries' provenance method starts with "filled".
    bool fill_uncovered = false;
    //! Solve the talker's neutral posture with the visemes (docs/model.md 15.2): the targets'
    //! relative values are changes from the clip's neutral frames, which need not be the rig's
    //! rest. A posture N of the speech functions is fitted so that every target, shifted by
    //! dims(N) - dims(rest), is reached as well as it can be; the entries' targets include the
    //! shift. Needs targets of at least 3 visemes (else noted, and no shift). Off: the neutral
    //! frames are taken to be the rest (shift 0).
    bool fit_neutral = false;
};

//! The neutral posture solved with fit_neutral.
struct NeutralFit {
    Activations contractions;  //!< N: speech functions only (ids 0-11)
    LipDimensions offset_mm;   //!< dims(N) - dims(rest), the dimensions the targets observe
    int iterations = 0;        //!< rounds of (fit the visemes, refit N)
    double worst_before_mm = 0;  //!< the worst viseme residual with the neutral at rest
};

//! One viseme fitted to a target.
struct FittedViseme {
    std::string code;   //!< DECtalk code
    std::string label;  //!< the target's phone label
    double max_residual_mm = 0;
    int iterations = 0;
    bool symmetric = true;
    std::vector<fit::DimensionMiss> out_of_reach;  //!< worst first
};

//! A code no target covered, filled by fitting a derived target.
struct FilledViseme {
    std::string code;
    std::string from;  //!< "class <lip class>: codes ..." or "starter rescaled"
    double max_residual_mm = 0;
};

struct BuildReport {
    library::VisemeLibrary library;    //!< for the rig; the caller writes it
    std::vector<FittedViseme> fitted;  //!< in DECtalk code order
    std::vector<std::string> uncovered;  //!< codes no target covers, in code order
    std::vector<FilledViseme> filled;    //!< of those, the ones filled (fill_uncovered)
    //! Per dimension: observed amplitude / starter amplitude (mean |normalised| over the codes
    //! both have), by which starter targets are rescaled; empty when not used.
    LipDimensions starter_scale;
    std::vector<std::string> unmapped;   //!< target labels that are no phone of the targets' set
    std::vector<std::string> notes;      //!< what was ignored or replaced, and why
    double worst_residual_mm = 0;        //!< over the fitted visemes
    std::optional<NeutralFit> neutral;   //!< with fit_neutral and targets of 3 visemes or more
};

//! Builds a library for `face` from `targets` (read from `targets_name`, which prefixes every
//! error). Labels mapping to the same code keep the best-sampled target. Normalised targets are
//! denormalised on this rig (X = X0 + s d, docs/model.md 0.3).
//! \throw oris::InvalidInput naming the file and target: an unknown phone set, a target without
//! the chosen unit's values, a target impossible on this face, a failed fit.
BuildReport build_library(const rig::RiggedFace& face,
                          const fit::VisemeTargets& targets,
                          const std::string& targets_name,
                          const BuildOptions& options);

}  // namespace oris::author
