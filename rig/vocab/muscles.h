#pragma once
//! \file The 26 actuators of the oris face (docs/model.md section 6.1): jaw, orbicularis oris and
//! twelve left/right pairs of linear muscles. Ids are stable; names are the rig file's names.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace oris {

template <class Tag>
struct Id {
    int value = -1;
    bool valid() const { return value >= 0; }
    friend bool operator==(Id, Id) = default;
};
using MuscleId = Id<struct MuscleTag>;

inline constexpr int kActuatorCount = 26;
inline constexpr int kSpeechActuatorCount = 12;  //!< ids 0-11: the speech functions of Table 1
inline constexpr int kJawId = 0;
inline constexpr int kOrbicularisOrisId = 1;
inline constexpr int kFirstLinearId = 2;

//! Names by id; pairs are (_l, _r), L and R being the subject's own sides.
inline constexpr std::array<std::string_view, kActuatorCount> kActuatorNames = {
    "jaw",
    "orbicularis_oris",
    "risorius_l",
    "risorius_r",
    "depressor_labii_l",
    "depressor_labii_r",
    "levator_labii_superioris_l",
    "levator_labii_superioris_r",
    "zygomatic_major_l",
    "zygomatic_major_r",
    "triangularis_l",
    "triangularis_r",
    "levator_labii_alaeque_nasi_l",
    "levator_labii_alaeque_nasi_r",
    "frontalis_inner_l",
    "frontalis_inner_r",
    "frontalis_middle_l",
    "frontalis_middle_r",
    "frontalis_outer_l",
    "frontalis_outer_r",
    "corrugator_l",
    "corrugator_r",
    "secondary_frontalis_l",
    "secondary_frontalis_r",
    "mentalis_l",
    "mentalis_r",
};

inline std::optional<MuscleId> find_actuator(std::string_view name) {
    for (int i = 0; i < kActuatorCount; ++i)
        if (kActuatorNames[i] == name) return MuscleId{i};
    return std::nullopt;
}

//! The mirror partner of an actuator (jaw and orbicularis oris are their own).
inline constexpr int mirror_actuator(int id) {
    if (id < kFirstLinearId) return id;
    return ((id - kFirstLinearId) % 2 == 0) ? id + 1 : id - 1;
}

//! Contractions of the 26 actuators, indexed by id. Units: muscles 0..hi (hi = 1 by default),
//! the jaw 0..1 of its maximum angle.
struct Activations {
    std::array<double, kActuatorCount> c{};
    double& operator[](int i) { return c[static_cast<std::size_t>(i)]; }
    double operator[](int i) const { return c[static_cast<std::size_t>(i)]; }
};

}  // namespace oris
