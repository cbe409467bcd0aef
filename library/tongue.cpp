#include "library/tongue.h"

#include <algorithm>
#include <string_view>

#include "rig/vocab/errors.h"

namespace oris::library {

rig::TongueActivations tongue_posture(int code) {
    ORIS_CHECK(code >= 0 && code < kVisemeCount, "viseme code out of range");
    const std::string_view c = kVisemeCodes[static_cast<std::size_t>(code)];
    rig::TongueActivations t{};
    auto is = [&](std::initializer_list<std::string_view> codes) {
        for (auto x : codes)
            if (c == x) return true;
        return false;
    };
    if (is({"t", "d", "n", "ll", "lx", "el", "en", "dx", "tx"})) t[rig::kTongueTipUp] = 1;
    else if (is({"s", "z"})) t[rig::kTongueTipUp] = 0.6;
    else if (is({"sh", "zh", "ch", "jh", "r", "rx"})) t[rig::kTongueTipUp] = 0.5;
    else if (is({"th", "dh", "dz"})) t[rig::kTongueDental] = 1;
    else if (is({"k", "g", "nx"})) t[rig::kTongueBackUp] = 1;
    else if (is({"iy", "y", "ih", "ix"})) t[rig::kTongueBackUp] = 0.35;  // front vowels: the body high
    else if (is({"aa", "ah", "ay", "aw", "ae", "ao", "ar"})) t[rig::kTongueLow] = 0.8;
    return t;
}

std::vector<rig::TongueActivations> tongue_track(const speech::PhonemeTimeline& timeline,
                                                 const std::vector<double>& times) {
    // the muscles' key and interpolation passes, the tongue's four contractions in the first
    // four slots of the actuator vector
    VisemeLibrary none;
    auto keys = key_visemes(timeline, none);
    for (auto& k : keys) {
        k.target = Activations{};
        const auto t = tongue_posture(k.code);
        for (int i = 0; i < rig::kTongueActuatorCount; ++i) k.target[i] = t[static_cast<std::size_t>(i)];
    }
    AnimateOptions options;
    options.mode = TransitionMode::Interpolate;
    const auto track = speech_trajectory(keys, times, options);
    std::vector<rig::TongueActivations> out(track.size());
    for (std::size_t f = 0; f < track.size(); ++f)
        for (int i = 0; i < rig::kTongueActuatorCount; ++i)
            out[f][static_cast<std::size_t>(i)] = std::clamp(track[f][i], 0.0, 1.0);
    return out;
}

}  // namespace oris::library
