#pragma once
// Helpers of the fit tests: the bundled faces' lip models and seeded speech poses.

#include <array>
#include <map>
#include <random>
#include <string>

#include "fit/lip_model.h"
#include "support/faces.h"

namespace oris::fit::test {

using oris::test::face;

inline const LipModel& model(const std::string& name) {
    static std::map<std::string, LipModel> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, make_lip_model(*face(name).deformer)).first;
    return it->second;
}

//! Seeded speech contractions inside each clamp range, away from the bounds by `margin` of the
//! range; symmetric pairs when `symmetric`.
inline std::array<double, kParamCount> random_speech(const LipModel& m,
                                                     std::mt19937& rng,
                                                     bool symmetric,
                                                     double lo_frac = 0.1,
                                                     double hi_frac = 0.6) {
    std::uniform_real_distribution<double> u(lo_frac, hi_frac);
    std::array<double, kParamCount> c{};
    for (int i = 0; i < kParamCount; ++i) {
        const auto k = static_cast<std::size_t>(i);
        c[k] = m.lower[k] + u(rng) * (m.upper[k] - m.lower[k]);
    }
    if (symmetric)
        for (int i = kFirstLinearId; i < kParamCount; i += 2)
            c[static_cast<std::size_t>(i + 1)] = c[static_cast<std::size_t>(i)];
    return c;
}

}  // namespace oris::fit::test
