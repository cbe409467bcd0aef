#pragma once
// Shared by author's sources: whether a set of lip dimensions holds any observed value.

#include <algorithm>

#include "rig/vocab/lip_dimensions.h"

namespace oris::author::detail {

inline bool any_observed(const LipDimensions& d) {
    return std::any_of(d.mm.begin(), d.mm.end(), [](const auto& v) { return v.has_value(); });
}

}  // namespace oris::author::detail
