#include "library/animate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "library/detail/passes.h"
#include "library/tongue.h"
#include "speech/phone_table.h"
#include "speech/phonemes.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/limits.h"
#include "rig/vocab/text.h"

namespace oris::library {
namespace {

using detail::kKeyMergeS;
using detail::kPauseReachS;

int code_of(std::string_view c) { return viseme_index(c); }

// Strong codes dominate their neighbours; weak ones borrow their lip shape (docs/model.md 11.2).
bool is_rounded(int code) {
    using speech::LipClass;
    switch (speech::lip_class(code)) {
        case LipClass::Protruded:
        case LipClass::Rounded:
        case LipClass::RoundedClosing:
        case LipClass::RoundedOpen:
        case LipClass::RoundedCompound:
            return true;
        default:
            return false;
    }
}

bool is_weak(int code) {
    using speech::LipClass;
    const LipClass c = speech::lip_class(code);
    return c == LipClass::Schwa || c == LipClass::Lateral || c == LipClass::Tongue;
}

// Fritsch-Carlson monotone cubic tangents through (x_k, y_k).
std::vector<double> fritsch_carlson_tangents(const std::vector<double>& x,
                                             const std::vector<double>& y) {
    std::vector<double> m;
    m.reserve(x.size());
    detail::MonotoneTangents builder;
    double out[2];
    for (std::size_t k = 0; k < x.size(); ++k)
        if (builder.push(x[k], y[k], out) == 1) m.push_back(out[0]);
    const int rest = builder.finish(out);
    for (int i = 0; i < rest; ++i) m.push_back(out[i]);
    return m;
}

std::vector<Activations> interpolate(const std::vector<Key>& keys,
                                     const std::vector<double>& times,
                                     Interpolation how) {
    std::vector<Activations> out(times.size());
    const std::size_t n = keys.size();
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = keys[k].time_s;
    for (int p = 0; p < kActuatorCount; ++p) {
        std::vector<double> y(n);
        for (std::size_t k = 0; k < n; ++k) y[k] = keys[k].target[p];
        const auto m = how == Interpolation::MonotoneCubic ? fritsch_carlson_tangents(x, y)
                                                           : std::vector<double>{};
        for (std::size_t i = 0; i < times.size(); ++i) {
            const double t = times[i];
            double v;
            if (t <= x.front()) {
                v = y.front();
            } else if (t >= x.back()) {
                v = y.back();
            } else {
                const std::size_t k =
                    static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin()) -
                    1;
                if (how == Interpolation::Linear)
                    v = detail::lerp(x[k], x[k + 1], y[k], y[k + 1], t);
                else
                    v = detail::hermite(x[k], x[k + 1], y[k], y[k + 1], m[k], m[k + 1], t);
            }
            out[i][p] = v;
        }
    }
    return out;
}

std::vector<Activations> coarticulate(const std::vector<Key>& keys,
                                      const std::vector<double>& times,
                                      const DominanceTable& dom) {
    std::vector<Activations> out(times.size());
    std::vector<double> w(keys.size());
    for (std::size_t i = 0; i < times.size(); ++i)
        for (int p = 0; p < kActuatorCount; ++p)
            out[i][p] = detail::coarticulate_at(keys, times[i], p, dom, w.data());
    return out;
}

std::vector<Activations> dynamics(const std::vector<Key>& keys,
                                  const std::vector<double>& times,
                                  double omega,
                                  double lead) {
    std::vector<Activations> out(times.size());
    // the target is the segment's key target, switched on `lead` seconds early
    detail::DynamicsState s;
    s.x = keys.front().target;
    for (std::size_t i = 0; i < times.size(); ++i) {
        ORIS_CHECK(i == 0 || times[i] >= times[i - 1], "dynamics: times must be increasing");
        detail::advance_dynamics(s, keys, times[i], omega, lead, [](double, std::size_t) {});
        out[i] = s.x;
    }
    return out;
}

}  // namespace

std::array<double, kEmotionCount> EmotionTrack::weights_at(double t) const {
    std::array<double, kEmotionCount> w{};
    for (int e = 0; e < kEmotionCount; ++e) {
        const EmotionKey* before = nullptr;
        const EmotionKey* after = nullptr;
        for (const auto& k : keys) {
            if (k.emotion != e) continue;
            if (k.time_s <= t)
                before = &k;
            else if (!after)
                after = &k;
        }
        const auto ei = static_cast<std::size_t>(e);
        if (before && after) {
            const double s = (t - before->time_s) / (after->time_s - before->time_s);
            w[ei] = before->weight + s * (after->weight - before->weight);
        } else if (before) {
            w[ei] = before->weight;
        } else if (after) {
            w[ei] = after->weight;
        }
    }
    return w;
}

EmotionTrack parse_emotion(std::string_view spec) {
    EmotionTrack track;
    std::string s(spec);
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) continue;
        const auto colon = item.find(':');
        const std::string name = to_lower_ascii(item.substr(0, colon));
        const int e = emotion_index(name);
        if (e < 0)
            throw InvalidInput(
                "--emotion: '" + name +
                "' is not an emotion (sadness, fear, contempt, surprise, happiness, anger)");
        double w = 1.0;
        if (colon != std::string::npos) {
            const std::string ws = item.substr(colon + 1);
            try {
                std::size_t used = 0;
                w = std::stod(ws, &used);
                if (used != ws.size()) throw std::invalid_argument("trailing");
            } catch (const std::exception&) {
                throw InvalidInput("--emotion: " + name + ": weight '" + ws + "' is not a number");
            }
        }
        if (!(w >= 0 && w <= 1))
            throw InvalidInput("--emotion: " + name + ": weight " + std::to_string(w) +
                               " outside [0, 1]");
        track.keys.push_back({0.0, e, w});
    }
    return track;
}

EmotionTrack read_emotion_track(const std::filesystem::path& path) {
    EmotionTrack track;
    for_each_line(path, "cannot open the emotion track", [&](const std::string& line, int n) {
        std::istringstream ls(line);
        std::string t, name, w;
        ls >> t;
        if (t.empty() || t[0] == '#') return;
        ls >> name >> w;
        const std::string at = path.string() + ":" + std::to_string(n);
        if (w.empty()) throw InvalidInput(at + ": expected 'time_s emotion weight'");
        EmotionKey k;
        try {
            k.time_s = std::stod(t);
            k.weight = std::stod(w);
        } catch (const std::exception&) {
            throw InvalidInput(at + ": time and weight must be numbers");
        }
        k.emotion = emotion_index(to_lower_ascii(name));
        if (k.emotion < 0) throw InvalidInput(at + ": '" + name + "' is not an emotion");
        if (!std::isfinite(k.time_s) || k.time_s < 0) throw InvalidInput(at + ": bad time " + t);
        if (!(k.weight >= 0 && k.weight <= 1))
            throw InvalidInput(at + ": weight " + w + " outside [0, 1]");
        track.keys.push_back(k);
    });
    std::stable_sort(track.keys.begin(),
                     track.keys.end(),
                     [](const EmotionKey& a, const EmotionKey& b) { return a.time_s < b.time_s; });
    return track;
}

TransitionMode parse_transition_mode(std::string_view name) {
    const std::string l = to_lower_ascii(name);
    if (l == "interpolate") return TransitionMode::Interpolate;
    if (l == "coarticulate") return TransitionMode::Coarticulate;
    if (l == "dynamics") return TransitionMode::Dynamics;
    throw InvalidInput("--mode: '" + std::string(name) +
                       "': expected interpolate, coarticulate or dynamics");
}

Interpolation parse_interpolation(std::string_view name) {
    const std::string l = to_lower_ascii(name);
    if (l == "linear") return Interpolation::Linear;
    if (l == "cubic" || l == "monotone-cubic") return Interpolation::MonotoneCubic;
    throw InvalidInput("--interpolation: '" + std::string(name) + "': expected linear or cubic");
}

DominanceTable default_dominance() {
    DominanceTable d;
    for (int v = 0; v < kVisemeCount; ++v) {
        const bool strong = is_closure_code(v) || is_rounded(v);
        double a = 0.6;
        if (v == 0)
            a = 0.5;
        else if (strong)
            a = 1.0;
        else if (is_weak(v))
            a = 0.2;
        auto& row = d.alpha[static_cast<std::size_t>(v)];
        row.fill(a);
        // strong codes dominate on the speech functions only (ids 1-11); the jaw keeps 0.6
        if (strong) row[kJawId] = 0.6;
        if (strong && is_closure_code(v)) row[kJawId] = 1.0;
        d.theta_anticipation_per_s[static_cast<std::size_t>(v)] = 35.0;
        d.theta_carryover_per_s[static_cast<std::size_t>(v)] = 35.0;
    }
    return d;
}

void AnimateOptions::validate() const {
    if (blinks) blink.validate();
    if (!(fps > 0 && fps <= 1000))
        throw InvalidInput("fps: " + std::to_string(fps) + " outside (0, 1000]");
    if (!(speech_weight >= 0 && speech_weight <= 1))
        throw InvalidInput("speech weight: " + std::to_string(speech_weight) + " outside [0, 1]");
    if (!(dynamics_omega_per_s > 0 && std::isfinite(dynamics_omega_per_s)))
        throw InvalidInput("dynamics omega: expected > 0");
    if (!(dynamics_lead_s >= 0 && dynamics_lead_s < 1))
        throw InvalidInput("dynamics lead: expected [0, 1) s");
    if (!(closure_window_fraction >= 0 && closure_window_fraction <= 1))
        throw InvalidInput("closure window fraction: expected [0, 1]");
    for (int v = 0; v < kVisemeCount; ++v) {
        const auto vi = static_cast<std::size_t>(v);
        for (double a : dominance.alpha[vi])
            if (!(a >= 0 && std::isfinite(a)))
                throw InvalidInput("dominance alpha of " + std::string(kVisemeCodes[vi]) +
                                   ": expected >= 0");
        if (!(dominance.theta_anticipation_per_s[vi] >= 0) ||
            !(dominance.theta_carryover_per_s[vi] >= 0))
            throw InvalidInput("dominance theta of " + std::string(kVisemeCodes[vi]) +
                               ": expected >= 0");
    }
    for (int i = 0; i < kActuatorCount; ++i) {
        const auto& r = limits.range[static_cast<std::size_t>(i)];
        if (!(r[0] <= r[1]))
            throw InvalidInput("limits of " +
                               std::string(kActuatorNames[static_cast<std::size_t>(i)]));
    }
}

std::vector<Key> key_visemes(const speech::PhonemeTimeline& timeline, const VisemeLibrary& lib) {
    std::vector<Key> keys;
    const auto& ph = timeline.phones;
    const int hx = code_of("hx"), q = code_of("q");
    for (std::size_t i = 0; i < ph.size(); ++i) {
        Key k;
        k.start_s = ph[i].start_s;
        k.end_s = ph[i].end_s;
        k.time_s = (k.start_s + k.end_s) / 2;
        k.code = ph[i].code;
        ORIS_CHECK(k.code >= 0 && k.code < kVisemeCount, "phone code out of range");
        k.target = lib.visemes[static_cast<std::size_t>(k.code)].contractions;
        if (k.code == hx) {  // "next V": the lips already take the coming vowel's shape
            for (std::size_t j = i + 1; j < ph.size() && ph[j].code != 0; ++j)
                if (speech::is_vowel(ph[j].code)) {
                    k.target = lib.visemes[static_cast<std::size_t>(ph[j].code)].contractions;
                    break;
                }
        } else if (k.code == q && !keys.empty()) {  // glottal stop: hold the previous posture
            k.target = keys.back().target;
        }
        if (!keys.empty() && k.time_s <= keys.back().time_s + kKeyMergeS) {
            keys.back().end_s = std::max(keys.back().end_s, k.end_s);
            continue;
        }
        // a long pause: the rest is reached kPauseReachS into it and held until kPauseReachS
        // before its end, instead of one key at its middle that the lips glide to for half of it
        if (k.code == 0 && k.end_s - k.start_s > 2 * kPauseReachS) {
            Key first = k, last = k;
            first.time_s = k.start_s + kPauseReachS;
            last.time_s = k.end_s - kPauseReachS;
            keys.push_back(first);
            keys.push_back(last);
            continue;
        }
        keys.push_back(k);
    }
    if (keys.empty()) {  // an empty transcript: rest
        Key k;
        k.target = lib.visemes[0].contractions;
        keys.push_back(k);
    }
    return keys;
}

bool is_closure_code(int code) {
    const auto c = speech::lip_class(code);
    return c == speech::LipClass::Bilabial || c == speech::LipClass::Labiodental;
}

std::vector<int> closure_actuators(int code) {
    if (!is_closure_code(code)) return {};
    // /f v/: the jaw and depressor labii take the lower lip off the teeth
    if (speech::lip_class(code) == speech::LipClass::Labiodental) return {kJawId, 4, 5};
    // /p b m/: also the upper-lip raisers (levator labii superioris, LLSAN), which part the lips
    return {kJawId, 4, 5, 6, 7, 12, 13};
}

double closure_window(const Key& key, double t, double fraction, double plateau_s) {
    const double p = std::max(plateau_s, kKeyMergeS);
    const double h = std::max(fraction * (key.end_s - key.start_s) / 2, 2 * p);
    const double d = std::abs(t - key.time_s);
    if (d <= p) return 1.0;
    if (d >= h) return 0.0;
    return 0.5 * (1 + std::cos(std::numbers::pi * (d - p) / (h - p)));
}

void enforce_closures(std::vector<Activations>& speech,
                      const std::vector<Key>& keys,
                      const std::vector<double>& times,
                      double fraction,
                      double plateau_s) {
    for (const auto& k : keys) {
        if (!is_closure_code(k.code)) continue;
        const auto channels = closure_actuators(k.code);
        for (std::size_t i = 0; i < times.size(); ++i) {
            const double w = closure_window(k, times[i], fraction, plateau_s);
            if (w <= 0) continue;
            for (int p : channels) speech[i][p] += w * (k.target[p] - speech[i][p]);
        }
    }
}

std::vector<Activations> speech_trajectory(const std::vector<Key>& keys,
                                           const std::vector<double>& times,
                                           const AnimateOptions& o) {
    ORIS_CHECK(!keys.empty(), "speech_trajectory: no keys");
    switch (o.mode) {
        case TransitionMode::Interpolate:
            return interpolate(keys, times, o.interpolation);
        case TransitionMode::Coarticulate:
            return coarticulate(keys, times, o.dominance);
        case TransitionMode::Dynamics:
            return dynamics(keys, times, o.dynamics_omega_per_s, o.dynamics_lead_s);
    }
    return {};
}

std::vector<Activations> blend_emotion(const std::vector<Activations>& speech,
                                       const std::vector<Key>& keys,
                                       const std::vector<double>& times,
                                       const EmotionTrack& mood,
                                       const VisemeLibrary& lib,
                                       const AnimateOptions& o) {
    std::vector<Activations> out(speech.size());
    const double wv = o.speech_weight;
    for (std::size_t i = 0; i < speech.size(); ++i) {
        const double t = times[i];
        std::array<double, kActuatorCount> kappa{};
        for (const auto& k : keys) {
            if (!is_closure_code(k.code)) continue;
            const double w = closure_window(k, t, o.closure_window_fraction, 0.5 / o.fps);
            if (w <= 0) continue;
            for (int p : closure_actuators(k.code))
                kappa[static_cast<std::size_t>(p)] =
                    std::max(kappa[static_cast<std::size_t>(p)], w);
        }
        const auto we = mood.weights_at(t);
        for (int p = 0; p < kActuatorCount; ++p) {
            const auto pi = static_cast<std::size_t>(p);
            double m = wv * speech[i][p];
            for (int e = 0; e < kEmotionCount; ++e) {
                const auto ei = static_cast<std::size_t>(e);
                if (we[ei] == 0) continue;
                m += we[ei] * (1 - wv * kappa[pi]) * lib.emotions[ei].contractions[p];
            }
            const auto& r = o.limits.range[pi];
            out[i][p] = std::clamp(m, r[0], r[1]);
        }
    }
    return out;
}

std::vector<double> frame_times(double duration_s, double fps) {
    check_limit(Limit::VideoFrames, duration_s * fps,
                "an animation of " + fixed(duration_s, 2) + " s at " + fixed(fps, 2) + " fps: frames");
    const auto n =
        std::max<long long>(1, static_cast<long long>(std::ceil(duration_s * fps - 1e-9)));
    std::vector<double> t(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = static_cast<double>(i) / fps;
    return t;
}

std::vector<AnimationFrame> animate_at(const speech::PhonemeTimeline& timeline,
                                       const VisemeLibrary& lib,
                                       const EmotionTrack& mood,
                                       const AnimateOptions& options,
                                       const std::vector<double>& times) {
    options.validate();
    const auto keys = key_visemes(timeline, lib);
    auto speech = speech_trajectory(keys, times, options);
    enforce_closures(speech, keys, times, options.closure_window_fraction, 0.5 / options.fps);
    const auto blended = blend_emotion(speech, keys, times, mood, lib, options);
    auto eyes = eye_track(mood, options, times);
    // /f v/'s lower lip and the tongue, one key and interpolation pass (library/tongue.h)
    const auto channels = speech_channel_track(timeline, times);
    std::vector<AnimationFrame> frames(times.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
        eyes[i][rig::kLipTuck] = rig::clamp_eye(rig::kLipTuck, options.speech_weight * channels[i].lip_tuck);
        frames[i] = {times[i], blended[i], eyes[i], channels[i].tongue};
    }
    return frames;
}

std::vector<rig::EyeActivations> eye_track(const EmotionTrack& mood,
                                           const AnimateOptions& options,
                                           const std::vector<double>& times) {
    std::vector<double> starts;
    if (options.blinks && !times.empty())
        starts = blink_starts(*std::max_element(times.begin(), times.end()) + 1.0 / options.fps, options.blink);
    std::vector<rig::EyeActivations> out(times.size());
    for (std::size_t i = 0; i < times.size(); ++i) out[i] = eyes_at(mood, options, starts, times[i]);
    return out;
}

rig::EyeActivations eyes_at(const EmotionTrack& mood,
                            const AnimateOptions& options,
                            const std::vector<double>& starts,
                            double t) {
    auto e = mixed_eyes(mood.weights_at(t));
    const double closure = blink_closure(starts, t, options.blink);
    for (int c : {rig::kBlinkL, rig::kBlinkR}) {
        auto& b = e[static_cast<std::size_t>(c)];
        b = b + closure * (1 - b);
    }
    return e;
}

std::vector<AnimationFrame> animate(const speech::PhonemeTimeline& timeline,
                                    const VisemeLibrary& lib,
                                    const EmotionTrack& mood,
                                    const AnimateOptions& options) {
    options.validate();
    return animate_at(timeline, lib, mood, options, frame_times(timeline.end_s(), options.fps));
}

namespace detail {

void MonotoneTangents::limit(double d, double& mk, double& mk1) {
    if (d == 0) {
        mk = mk1 = 0;
        return;
    }
    const double a = mk / d, b = mk1 / d;
    const double r = a * a + b * b;
    if (r > 9) {
        const double tau = 3 / std::sqrt(r);
        mk = tau * a * d;
        mk1 = tau * b * d;
    }
}

int MonotoneTangents::push(double x, double y, double* out) {
    int emitted = 0;
    if (count_ >= 1) {
        const double d = (y - y_) / (x - x_);
        if (count_ == 1) {
            m_ = d;  // the first point's tangent: the first slope
        } else {
            double next = (d_ * d <= 0) ? 0.0 : (d_ + d) / 2;  // the last point's, interior
            limit(d_, m_, next);
            out[0] = m_;
            emitted = 1;
            m_ = next;
        }
        d_ = d;
    }
    x_ = x;
    y_ = y;
    ++count_;
    return emitted;
}

int MonotoneTangents::finish(double* out) const {
    if (count_ == 0) return 0;
    if (count_ == 1) {
        out[0] = 0;
        return 1;
    }
    double first = m_, last = d_;  // the last point's tangent: the last slope
    limit(d_, first, last);
    out[0] = first;
    out[1] = last;
    return 2;
}

double dominance(std::span<const Key> keys, double t, int p, const DominanceTable& dom, double* w) {
    // log-domain weights so far-away segments cannot underflow the denominator to 0
    double best = -INFINITY;
    for (std::size_t s = 0; s < keys.size(); ++s) {
        const auto c = static_cast<std::size_t>(keys[s].code);
        const double tau = keys[s].time_s - t;  // >= 0: the segment is still to come
        const double theta =
            tau >= 0 ? dom.theta_anticipation_per_s[c] : dom.theta_carryover_per_s[c];
        const double alpha = dom.alpha[c][static_cast<std::size_t>(p)];
        w[s] = alpha > 0 ? std::log(alpha) - theta * std::abs(tau) : -INFINITY;
        best = std::max(best, w[s]);
    }
    if (!std::isfinite(best)) {
        for (std::size_t s = 0; s < keys.size(); ++s) w[s] = 0;
        return 0;
    }
    double den = 0;
    for (std::size_t s = 0; s < keys.size(); ++s) {
        w[s] = std::exp(w[s] - best);
        den += w[s];
    }
    return den;
}

double coarticulate_at(std::span<const Key> keys, double t, int p, const DominanceTable& dom, double* w) {
    const double den = dominance(keys, t, p, dom, w);
    if (den == 0) return 0;
    double num = 0;
    for (std::size_t s = 0; s < keys.size(); ++s) num += w[s] * keys[s].target[p];
    return num / den;
}

}  // namespace detail

}  // namespace oris::library
