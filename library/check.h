#pragma once
//! \file `oris library check`: every viseme of a library posed on a face, its lips measured and
//! checked against what its phoneme needs (library/lip_checks.h, docs/model.md 8.3).

#include <string_view>
#include <vector>

#include "library/lip_checks.h"
#include "library/viseme_library.h"
#include "rig/rig_io.h"

namespace oris::library {

//! "none", "closed", "teeth tuck", "rounded", "rounded and protruded" or "open".
std::string_view requirement_name(LipRequirement requirement);

//! One viseme's row: its requirement, the check's outcome and the posed lip dimensions (mm).
struct VisemeCheck {
    int code = 0;  //!< kVisemeCodes index
    LipRequirement requirement = LipRequirement::None;
    LipCheck check;
    LipDimensions mm;
};

struct LibraryCheck {
    std::vector<VisemeCheck> visemes;  //!< all kVisemeCount, in code order
    int failures = 0;
};

//! Poses every viseme of `lib` on `face` and checks its lips against the rest lips.
LibraryCheck check_library(const VisemeLibrary& lib, const rig::RiggedFace& face);

}  // namespace oris::library
