#pragma once
//! \file Lip dimensions (docs/model.md section 0.3), measured in a head-fixed frame: y up, z forward.

#include <array>
#include <optional>
#include <string_view>

namespace oris {

enum class LipDim : int {
    Width,            //!< |P48 - P54|
    Openness,         //!< y.(P62 - P66): inner midline gap; <= 0 closed
    OuterHeight,      //!< y.(P51 - P57)
    UpperRaise,       //!< y.(P51 - P51 neutral)
    LowerDrop,        //!< -y.(P57 - P57 neutral)
    CornerRaiseR,     //!< y.(P48 - P48 neutral), subject's right corner; negative = lowered
    CornerRaiseL,     //!< y.(P54 - P54 neutral)
    Protrusion,       //!< z.(M - M neutral), M = (P51 + P57) / 2
    ProtrusionUpper,  //!< z.(P51 - P51 neutral)
    ProtrusionLower,  //!< z.(P57 - P57 neutral)
};
inline constexpr int kLipDimCount = 10;

inline constexpr std::array<std::string_view, kLipDimCount> kLipDimNames = {
    "width",        "openness",       "outer_height",     "upper_raise",     "lower_drop",
    "corner_raise_r", "corner_raise_l", "protrusion", "protrusion_upper", "protrusion_lower"};

//! True for the dimensions defined as a change from neutral (their neutral value is 0).
inline constexpr bool lip_dim_is_relative(LipDim d) {
    return d != LipDim::Width && d != LipDim::Openness && d != LipDim::OuterHeight;
}

inline std::optional<LipDim> find_lip_dim(std::string_view name) {
    for (int i = 0; i < kLipDimCount; ++i)
        if (kLipDimNames[i] == name) return static_cast<LipDim>(i);
    return std::nullopt;
}

//! One set of lip dimensions in millimetres. A dimension that was not observed (protrusion
//! from a frontal video) is empty, never zero.
struct LipDimensions {
    std::array<std::optional<double>, kLipDimCount> mm{};
    std::optional<double>& operator[](LipDim d) { return mm[static_cast<std::size_t>(d)]; }
    const std::optional<double>& operator[](LipDim d) const {
        return mm[static_cast<std::size_t>(d)];
    }
};

//! Normalised change from neutral: d = (X - X0) / s, s = |P36 - P45| of the neutral face.
inline LipDimensions normalise(const LipDimensions& x, const LipDimensions& neutral, double s) {
    LipDimensions out;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        if (!x[d]) continue;
        const double x0 = lip_dim_is_relative(d) ? 0.0 : neutral[d].value_or(0.0);
        out[d] = (*x[d] - x0) / s;
    }
    return out;
}

}  // namespace oris
