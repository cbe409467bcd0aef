#pragma once
// Fixtures of the author tests: the bundled faces as rigged faces, viseme targets made by posing
// known speech contractions on them, and the library built from those targets.

#include <array>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "author/build.h"
#include "fit/fit_support.h"
#include "fit/lip_model.h"
#include "fit/viseme_targets.h"
#include "rig/measure.h"
#include "rig/rig_io.h"

namespace oris::author::test {

//! A residual the fit of a reachable target stays within (mm).
inline constexpr double kFitToleranceMm = 0.25;

//! The visemes the test targets cover; every other code is left uncovered.
inline const std::vector<std::string>& covered_codes() {
    static const std::vector<std::string> codes = {"iy", "aa", "uw", "m", "f", "ow", "eh", "w"};
    return codes;
}

inline const rig::RiggedFace& rigged(const std::string& name) {
    static std::map<std::string, rig::RiggedFace> cache;
    auto it = cache.find(name);
    if (it == cache.end()) {
        const auto& f = oris::test::face(name);
        it = cache.emplace(name, rig::RiggedFace{f.rig(), f.mesh()}).first;
    }
    return it->second;
}

//! The seeded speech contractions the targets of `name` are made from, one per covered code.
inline std::map<std::string, Activations> known_contractions(const std::string& name) {
    const auto& model = fit::test::model(name);
    std::mt19937 rng(11);
    std::map<std::string, Activations> out;
    for (const auto& code : covered_codes()) {
        std::array<double, fit::kParamCount> c{};
        do c = fit::test::random_speech(model, rng, true, 0.05, 0.45);
        while (*fit::lip_dimensions(model, c)[LipDim::Openness] < 0);  // lips apart
        out[code] = fit::to_activations(c);
    }
    return out;
}

//! Viseme targets (DECtalk labels) measured on `name` posed with known_contractions().
inline fit::VisemeTargets posed_targets(const std::string& name) {
    const auto& f = oris::test::face(name);
    fit::VisemeTargets t;
    t.source = "posed " + name;
    t.phone_set = "dectalk";
    int frame = 0;
    for (const auto& [code, a] : known_contractions(name)) {
        const auto m = rig::measure_lips_full(f.rig(), f.deformer->pose(a), f.mesh().positions);
        fit::VisemeTarget target;
        target.label = code;
        target.mm = m.mm;
        target.normalised = m.normalised;
        target.samples = 1;
        target.frames = {frame++};
        t.targets.push_back(target);
    }
    return t;
}

//! The library built from posed_targets(name), built once per test binary.
inline const BuildReport& built(const std::string& name) {
    static std::map<std::string, BuildReport> cache;
    auto it = cache.find(name);
    if (it == cache.end())
        it = cache.emplace(name, build_library(rigged(name), posed_targets(name), "posed.json", {}))
                 .first;
    return it->second;
}

//! The author tests run on each bundled face (instantiated once, in build_test.cpp).
class AuthorTest : public ::testing::TestWithParam<std::string> {};

inline std::string face_param_name(const ::testing::TestParamInfo<std::string>& info) {
    return info.param;
}

}  // namespace oris::author::test
