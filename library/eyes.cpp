#include "library/eyes.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "rig/vocab/errors.h"
#include "rig/vocab/math.h"

namespace oris::library {
namespace {

// splitmix64 (Steele, Lea & Flood 2014): a small, portable generator, so a seed gives the same
// blinks on every platform and standard library.
struct SplitMix {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
    double normal() {  // Box-Muller
        const double u = uniform(), v = uniform();
        return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
    }
    // Marsaglia & Tsang (2000), shape k >= 1, scale 1.
    double gamma(double k) {
        const double d = k - 1.0 / 3.0, c = 1 / std::sqrt(9 * d);
        for (;;) {
            double x = normal(), v = 1 + c * x;
            if (v <= 0) continue;
            v = v * v * v;
            const double u = uniform();
            if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v;
        }
    }
};

}  // namespace

rig::EyeActivations emotion_eyes(int emotion) {
    ORIS_CHECK(emotion >= 0 && emotion < kEmotionCount, "emotion index out of range");
    const std::string_view e = kEmotionNames[static_cast<std::size_t>(emotion)];
    auto eyes = [](double blink, double cheek) { return rig::EyeActivations{blink, blink, cheek, cheek}; };
    if (e == "happiness") return eyes(0.0, 0.8);   // AU 6
    if (e == "surprise") return eyes(-0.25, 0.0);  // AU 5B
    if (e == "fear") return eyes(-0.3, 0.0);       // AU 5
    if (e == "anger") return eyes(-0.1, 0.4);      // AU 5 + 7
    if (e == "sadness") return eyes(0.15, 0.0);    // drooping upper lids
    return eyes(0.0, 0.0);                         // contempt
}

rig::EyeActivations mixed_eyes(const std::array<double, kEmotionCount>& weights) {
    rig::EyeActivations out{};
    for (int e = 0; e < kEmotionCount; ++e) {
        const double w = weights[static_cast<std::size_t>(e)];
        if (w == 0) continue;
        const auto a = emotion_eyes(e);
        for (int c = 0; c < rig::kEyeActuatorCount; ++c) out[static_cast<std::size_t>(c)] += w * a[static_cast<std::size_t>(c)];
    }
    for (int c = 0; c < rig::kEyeActuatorCount; ++c) out[static_cast<std::size_t>(c)] = rig::clamp_eye(c, out[static_cast<std::size_t>(c)]);
    return out;
}

void BlinkOptions::validate() const {
    auto positive = [](double v, const char* name) {
        if (!(v > 0) || !std::isfinite(v)) throw InvalidInput(std::string("blinks: ") + name + " must be > 0");
    };
    positive(mean_interval_s, "mean interval");
    positive(min_interval_s, "minimum interval");
    positive(closing_s, "closing time");
    positive(closed_s, "closed time");
    positive(opening_s, "opening time");
    if (!(first_after_s >= 0)) throw InvalidInput("blinks: the first blink's delay must be >= 0");
    if (!(interval_shape >= 1) || !std::isfinite(interval_shape)) throw InvalidInput("blinks: the interval shape must be >= 1");
    if (min_interval_s < closing_s + closed_s + opening_s)
        throw InvalidInput("blinks: the minimum interval is shorter than a blink");
}

std::vector<double> blink_starts(double duration_s, const BlinkOptions& o) {
    o.validate();
    SplitMix rng{o.seed};
    std::vector<double> out;
    const double scale = o.mean_interval_s / o.interval_shape;
    // The first blink comes a random part of an interval after first_after_s.
    double t = o.first_after_s + rng.uniform() * o.mean_interval_s;
    while (t < duration_s) {
        out.push_back(t);
        t += std::max(o.min_interval_s, scale * rng.gamma(o.interval_shape));
    }
    return out;
}

double blink_closure(const std::vector<double>& starts, double t, const BlinkOptions& o) {
    const double length = o.closing_s + o.closed_s + o.opening_s;
    // the last blink starting at or before t
    auto it = std::upper_bound(starts.begin(), starts.end(), t);
    if (it == starts.begin()) return 0.0;
    const double u = t - *std::prev(it);
    if (u >= length) return 0.0;
    if (u < o.closing_s) return smoothstep(0.0, o.closing_s, u);
    if (u < o.closing_s + o.closed_s) return 1.0;
    return 1.0 - smoothstep(o.closing_s + o.closed_s, length, u);
}

}  // namespace oris::library
