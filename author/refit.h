#pragma once
//! \file A library refitted onto another rig (`oris refit`): every entry with normalised targets
//! (or whose targets the library's own rig gives by posing it) gets its speech contractions
//! fitted to them here (X = X0 + s d, docs/model.md 0.3); emotions keep their expression muscles
//! and refit the speech ones on top; entries without targets are carried over by contractions.

#include <optional>
#include <string>
#include <vector>

#include "fit/fit_pose.h"
#include "library/viseme_library.h"
#include "rig/rig_io.h"

namespace oris::author {

struct RefitOptions {
    //! A refitted dimension further than this is listed out of reach; unset: 1 mm or 5 % of the
    //! rig's mouth width, whichever is larger.
    std::optional<double> tolerance_mm;
    //! The library's own rig: entries without normalised targets get them by posing it.
    const rig::RiggedFace* source = nullptr;
};

//! An entry whose refit left dimensions out of reach.
struct RefitMiss {
    std::string entry;                         //!< viseme code or emotion name
    std::vector<fit::DimensionMiss> dims;      //!< worst first
};

struct RefitReport {
    int refitted = 0;
    std::vector<std::string> carried;  //!< entries carried over by contractions (no targets)
    std::vector<RefitMiss> out_of_reach;  //!< visemes first, each in library order
    double tolerance_mm = 0;              //!< as applied
    double worst_residual_mm = 0;
    double fit_time_ms = 0;  //!< summed over the refits
    library::VisemeLibrary library;  //!< for the rig; the caller writes it
};

//! Refits `lib` (read from `library_name`, which names it in errors and in the provenance of a
//! library without a rig id) onto `face`.
//! \throw oris::InvalidInput naming the library and entry when a refit is not usable.
RefitReport refit_library(const library::VisemeLibrary& lib,
                          const std::string& library_name,
                          const rig::RiggedFace& face,
                          const RefitOptions& options);

}  // namespace oris::author
