#pragma once
// The report of a solved neutral posture (`--fit-neutral` of oris fit and oris build).

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "author/build.h"
#include "cli/common.h"
#include "rig/vocab/format.h"

namespace oris::cli {

//! {"contractions": {...}, "offset_mm": {"width_mm": ..., null where no target observes it},
//!  "rounds": n, "worst_residual_at_rest_mm": x}
inline nlohmann::ordered_json neutral_json(const author::NeutralFit& n) {
    nlohmann::ordered_json offset = nlohmann::ordered_json::object();
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto& x = n.offset_mm.mm[static_cast<std::size_t>(i)];
        offset[std::string(kLipDimNames[static_cast<std::size_t>(i)]) + "_mm"] =
            x ? nlohmann::ordered_json(*x) : nlohmann::ordered_json(nullptr);
    }
    return {{"contractions", contractions_json(n.contractions)},
            {"offset_mm", offset},
            {"rounds", n.iterations},
            {"worst_residual_at_rest_mm", n.worst_before_mm}};
}

//! One line: the posture's contractions and the shift of the targets.
inline std::string neutral_line(const author::NeutralFit& n) {
    std::string shift, posture;
    for (int i = 0; i < kLipDimCount; ++i)
        if (const auto& x = n.offset_mm.mm[static_cast<std::size_t>(i)])
            shift += std::string(shift.empty() ? "" : ", ") +
                     std::string(kLipDimNames[static_cast<std::size_t>(i)]) + " " + (*x >= 0 ? "+" : "") +
                     fixed(*x, 2);
    for (int i = 0; i < kActuatorCount; ++i)
        if (std::abs(n.contractions[i]) >= 0.005)
            posture += std::string(posture.empty() ? "" : ", ") +
                       std::string(kActuatorNames[static_cast<std::size_t>(i)]) + " " + fixed(n.contractions[i], 2);
    return "  neutral posture solved in " + std::to_string(n.iterations) +
           " rounds (worst residual with the neutral at rest " + fixed(n.worst_before_mm, 3) +
           " mm): " + (posture.empty() ? "rest" : posture) + "; targets shifted by " + shift + " mm";
}

}  // namespace oris::cli
