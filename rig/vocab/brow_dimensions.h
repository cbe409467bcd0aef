#pragma once
//! \file Brow and nose dimensions (docs/model.md 0.3): what the upper-face muscles do, measured on
//! landmarks like the lip dimensions, in the head-fixed frame (y up). All are changes from the
//! neutral face (their neutral value is 0), so they transfer between faces by face scale alone.

#include <array>
#include <optional>
#include <string_view>

namespace oris {

enum class BrowDim : int {
    InnerRaiseR,  //!< y.(P21 - P21 neutral), the subject's right inner brow
    InnerRaiseL,  //!< y.(P22 - P22 neutral)
    OuterRaiseR,  //!< y.(P17 - P17 neutral)
    OuterRaiseL,  //!< y.(P26 - P26 neutral)
    Squeeze,      //!< |P21 - P22| neutral - |P21 - P22|: the inner brows drawn together
    NoseRaiseR,   //!< y.(P31 - P31 neutral), the subject's right nostril wing
    NoseRaiseL,   //!< y.(P35 - P35 neutral)
};
inline constexpr int kBrowDimCount = 7;

inline constexpr std::array<std::string_view, kBrowDimCount> kBrowDimNames = {
    "brow_inner_raise_r", "brow_inner_raise_l", "brow_outer_raise_r", "brow_outer_raise_l",
    "brow_squeeze",       "nose_raise_r",       "nose_raise_l"};

//! One set of brow and nose dimensions in millimetres; empty = not observed (a landmark absent).
struct BrowDimensions {
    std::array<std::optional<double>, kBrowDimCount> mm{};
    std::optional<double>& operator[](BrowDim d) { return mm[static_cast<std::size_t>(d)]; }
    const std::optional<double>& operator[](BrowDim d) const { return mm[static_cast<std::size_t>(d)]; }
};

}  // namespace oris
