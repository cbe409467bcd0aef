#pragma once
//! \file Validation of a library on a rig (`oris validate`): every entry is posed and its lip
//! dimensions compared with its targets (normalised targets denormalised on this rig; targets in
//! mm only on the rig they were made for).

#include <string>
#include <vector>

#include "library/viseme_library.h"
#include "rig/rig_io.h"
#include "rig/vocab/lip_dimensions.h"
#include "rig/vocab/muscles.h"

namespace oris::author {

//! The verdict on one library entry.
struct Verdict {
    std::string name;  //!< viseme code or emotion name
    bool viseme = true;
    bool checked = false;  //!< it had targets to compare with
    bool pass = false;     //!< checked and every dimension within tolerance
    std::string why;       //!< unchecked: why
    LipDimensions target, achieved, residual;  //!< checked: mm; residual = achieved - target
    LipDim worst_dim = LipDim::Width;          //!< the largest |residual|
    double worst_mm = 0;
    Activations contractions;  //!< the entry's
};

struct Validation {
    double tolerance_mm = 0;
    //! Every entry (visemes then emotions, before sorting), worst first, unchecked ones last.
    std::vector<Verdict> verdicts;
    int checked = 0, passed = 0, failed = 0, unchecked = 0;
};

//! Poses every entry of `lib` on `face` and compares its lips with its targets: an entry passes
//! when every target dimension is within `tolerance_mm` of what it achieves.
Validation validate_library(const library::VisemeLibrary& lib,
                            const rig::RiggedFace& face,
                            double tolerance_mm);

}  // namespace oris::author
