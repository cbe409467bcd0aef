#include "library/tongue.h"

#include <algorithm>
#include <array>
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

double lip_tuck(int code) {
    ORIS_CHECK(code >= 0 && code < kVisemeCount, "viseme code out of range");
    const std::string_view c = kVisemeCodes[static_cast<std::size_t>(code)];
    return c == "f" || c == "v" ? 1.0 : 0.0;
}

namespace {

// The muscles' key and interpolation passes over channels that are not muscles: the channels'
// targets per code in the first slots of the actuator vector, clamped to [0, 1] after.
template <std::size_t N, class Target>
std::vector<std::array<double, N>> channel_track(const speech::PhonemeTimeline& timeline,
                                                 const std::vector<double>& times,
                                                 Target target) {
    static_assert(N <= static_cast<std::size_t>(kActuatorCount));
    VisemeLibrary none;
    auto keys = key_visemes(timeline, none);
    for (auto& k : keys) {
        k.target = Activations{};
        const std::array<double, N> t = target(k.code);
        for (std::size_t i = 0; i < N; ++i) k.target.c[i] = t[i];
    }
    AnimateOptions options;
    options.mode = TransitionMode::Interpolate;
    const auto track = speech_trajectory(keys, times, options);
    std::vector<std::array<double, N>> out(track.size());
    for (std::size_t f = 0; f < track.size(); ++f)
        for (std::size_t i = 0; i < N; ++i) out[f][i] = std::clamp(track[f].c[i], 0.0, 1.0);
    return out;
}

}  // namespace

std::vector<SpeechChannels> speech_channel_track(const speech::PhonemeTimeline& timeline,
                                                 const std::vector<double>& times) {
    constexpr std::size_t n = rig::kTongueActuatorCount;
    const auto t = channel_track<n + 1>(timeline, times, [](int code) {
        std::array<double, n + 1> c{};
        const auto tp = tongue_posture(code);
        std::copy(tp.begin(), tp.end(), c.begin());
        c[n] = lip_tuck(code);
        return c;
    });
    std::vector<SpeechChannels> out(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
        std::copy(t[i].begin(), t[i].begin() + n, out[i].tongue.begin());
        out[i].lip_tuck = t[i][n];
    }
    return out;
}

}  // namespace oris::library
