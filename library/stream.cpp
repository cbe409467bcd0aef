#include "library/stream.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "library/detail/passes.h"
#include "library/eyes.h"
#include "library/tongue.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "speech/phonemes.h"

namespace oris::library {
namespace {

using detail::kKeyMergeS;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Coarticulation reads the keys within W of the nearest key to t: a key farther than that has a
// dominance below kNeglectedDominance of the strongest (docs/model.md 11.2), under 1e-9 on any
// contraction however many such keys there are.
constexpr double kNeglectedDominance = 1e-12;

std::string at_time(double t) { return "t = " + general(t, 9) + " s"; }

void check_time(double t, const char* what) {
    if (!std::isfinite(t) || t < 0)
        throw InvalidInput(std::string(what) + ": time " + general(t) + " is not a time >= 0 s");
}

// Blink starts are generated in chunks of at least this many seconds ahead of the pull.
constexpr double kBlinkChunkS = 60.0;
// The phones the tongue and lip-tuck tracks read about t (StreamAnimator::channels).
constexpr std::size_t kChannelPhonesBefore = 16, kChannelPhonesAfter = 6;

// Half-width beyond the nearest key within which coarticulation must read every key.
double coarticulation_window(const DominanceTable& dom) {
    double theta = kInf, amax = 0, amin = kInf;
    for (int v = 0; v < kVisemeCount; ++v) {
        const auto vi = static_cast<std::size_t>(v);
        theta = std::min({theta, dom.theta_anticipation_per_s[vi], dom.theta_carryover_per_s[vi]});
        for (double a : dom.alpha[vi])
            if (a > 0) {
                amax = std::max(amax, a);
                amin = std::min(amin, a);
            }
    }
    if (!(theta > 0) || amax == 0) return kInf;
    return (std::log(amax / amin) - std::log(kNeglectedDominance)) / theta;
}

}  // namespace

struct StreamAnimator::State {
    VisemeLibrary lib;
    AnimateOptions opt;
    double plateau = 0;         // closure plateau: half a frame period, as animate_at
    double coart_window = 0;    // coarticulation_window(opt.dominance)

    speech::PhonemeTimeline timeline;       // closed phones, gaps filled
    std::optional<speech::TimedPhone> open;  // a phone whose end is not known yet
    double phones_end = 0;                   // end of the last closed phone
    double horizon = 0;
    bool finished = false;
    bool any_event = false;

    // keys of the closed phones; those before restart_key never change (they end before a
    // silence, where the hx look-ahead stops and no key merges across)
    std::vector<Key> keys;
    std::vector<double> times;  // keys[k].time_s
    std::vector<int> entry;     // the library viseme each key's target is
    std::size_t restart_phone = 0, restart_key = 0;
    std::size_t final_keys = 0;  // keys [0, final_keys) no later event changes
    std::vector<Key> rest;       // key_visemes of nothing: rest, before any phone

    // monotone cubic: tangents of the final keys as they become final
    std::array<detail::MonotoneTangents, kActuatorCount> builders{};
    std::size_t pushed = 0;
    std::vector<Activations> tangents;
    std::vector<Activations> scratch_tangents;

    // dynamics on the frame grid n / fps
    struct Dynamics {
        detail::DynamicsState s;
        std::array<double, kVisemeCount> wx{}, wv{};
        long long frame = 0;
    };
    std::optional<Dynamics> committed;

    // weight frames
    struct WeightFrame {
        double t;
        Activations target;
        std::array<double, kVisemeCount> entries;
    };
    std::vector<WeightFrame> frames;

    EmotionTrack mood;

    // scratch
    std::vector<Key> closure_keys;
    std::vector<double> w;

    State(VisemeLibrary l, AnimateOptions o) : lib(std::move(l)), opt(std::move(o)) {
        opt.validate();
        plateau = 0.5 / opt.fps;
        coart_window = coarticulation_window(opt.dominance);
        rest = key_visemes({}, lib);
    }

    const std::vector<Key>& active_keys() const { return keys.empty() ? rest : keys; }

    int entry_of(const Key& k) const {
        const auto same = [&](int v) {
            return lib.visemes[static_cast<std::size_t>(v)].contractions.c == k.target.c;
        };
        if (same(k.code)) return k.code;
        for (int v = 0; v < kVisemeCount; ++v)
            if (same(v)) return v;
        return k.code;
    }

    void append_keys(std::size_t first_phone, std::size_t end_phone) {
        speech::PhonemeTimeline part;
        part.phones.assign(timeline.phones.begin() + static_cast<std::ptrdiff_t>(first_phone),
                           timeline.phones.begin() + static_cast<std::ptrdiff_t>(end_phone));
        for (auto& k : key_visemes(part, lib)) {
            times.push_back(k.time_s);
            entry.push_back(entry_of(k));
            keys.push_back(std::move(k));
        }
    }

    void truncate_keys(std::size_t n) {
        keys.resize(n);
        times.resize(n);
        entry.resize(n);
    }

    void rebuild() {
        const auto& ph = timeline.phones;
        // a silence that cannot merge with the key before it becomes the restart point
        for (std::size_t i = ph.size(); i-- > restart_phone + 1;) {
            if (ph[i].code == 0 && ph[i].end_s - ph[i].start_s > 4 * kKeyMergeS) {
                truncate_keys(restart_key);
                append_keys(restart_phone, i);
                restart_key = keys.size();
                restart_phone = i;
                break;
            }
        }
        truncate_keys(restart_key);
        if (restart_phone < ph.size()) append_keys(restart_phone, ph.size());
        update_final();
    }

    void update_final() {
        const std::size_t n = keys.size();
        std::size_t f = n;
        if (!finished) {
            if (n > 0 && !(horizon > keys[n - 1].time_s + kKeyMergeS)) f = n - 1;  // may merge
            // an hx with no vowel or silence after it yet takes a coming vowel's target
            const auto& ph = timeline.phones;
            const int hx = viseme_index("hx");
            std::size_t unanswered = 0;  // phones from here on have no vowel or silence after them
            for (std::size_t i = ph.size(); i-- > 0;)
                if (ph[i].code == 0 || speech::is_vowel(ph[i].code)) {
                    unanswered = i + 1;
                    break;
                }
            for (std::size_t i = unanswered; i < ph.size(); ++i)
                if (ph[i].code == hx) {
                    const double mid = (ph[i].start_s + ph[i].end_s) / 2;
                    const auto before = static_cast<std::size_t>(
                        std::lower_bound(times.begin(), times.end(), mid - 2 * kKeyMergeS) -
                        times.begin());
                    f = std::min(f, before);
                    break;
                }
        }
        final_keys = std::max(f, final_keys);
        if (opt.mode == TransitionMode::Interpolate &&
            opt.interpolation == Interpolation::MonotoneCubic)
            update_tangents();
    }

    // tangents of the keys that became final; all of them once the stream has finished
    void update_tangents() {
        double out[2];
        for (; pushed < final_keys; ++pushed) {
            Activations m;
            int emitted = 0;
            for (int p = 0; p < kActuatorCount; ++p) {
                emitted = builders[static_cast<std::size_t>(p)].push(keys[pushed].time_s,
                                                                     keys[pushed].target[p], out);
                m[p] = out[0];
            }
            if (emitted == 1) tangents.push_back(m);
        }
        if (finished && tangents.size() < keys.size()) finish_tangents(builders, tangents);
    }

    static void finish_tangents(const std::array<detail::MonotoneTangents, kActuatorCount>& b,
                                std::vector<Activations>& out_tangents) {
        double out[2];
        Activations first, second;
        int count = 0;
        for (int p = 0; p < kActuatorCount; ++p) {
            count = b[static_cast<std::size_t>(p)].finish(out);
            first[p] = out[0];
            second[p] = count == 2 ? out[1] : 0.0;
        }
        if (count >= 1) out_tangents.push_back(first);
        if (count == 2) out_tangents.push_back(second);
    }

    // Tangents of the keys after the final ones (index tangents.size() on), as the keys so far
    // give them: the final builders' state continued over the rest, then finished.
    void tail_tangents() {
        const auto& k = active_keys();
        scratch_tangents.clear();
        if (tangents.size() == k.size()) return;
        auto b = builders;
        std::size_t from = pushed;
        if (keys.empty()) {  // rest only
            b = {};
            from = 0;
        }
        double out[2];
        for (std::size_t i = from; i < k.size(); ++i) {
            Activations m;
            int emitted = 0;
            for (int p = 0; p < kActuatorCount; ++p) {
                emitted = b[static_cast<std::size_t>(p)].push(k[i].time_s, k[i].target[p], out);
                m[p] = out[0];
            }
            if (emitted == 1) scratch_tangents.push_back(m);
        }
        finish_tangents(b, scratch_tangents);
    }
    const Activations& tangent(std::size_t i) const {
        return i < tangents.size() ? tangents[i] : scratch_tangents[i - tangents.size()];
    }

    // ---- evaluation -------------------------------------------------------------------------

    // index of the segment [x_k, x_k+1] holding t (as animate's interpolation finds it)
    static std::size_t segment(const std::vector<double>& x, double t) {
        return static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
    }

    // the keys coarticulation reads at t: within W of the nearest key
    std::span<const Key> coarticulation_keys(double t) const {
        const auto& k = active_keys();
        if (!std::isfinite(coart_window) || k.size() == 1) return k;
        const std::vector<double> rest_time{0.0};
        const auto& x = keys.empty() ? rest_time : times;
        const auto hi = std::upper_bound(x.begin(), x.end(), t);
        double near = kInf;
        if (hi != x.end()) near = *hi - t;
        if (hi != x.begin()) near = std::min(near, t - *(hi - 1));
        const double reach = near + coart_window;
        const auto first = std::lower_bound(x.begin(), x.end(), t - reach) - x.begin();
        const auto last = std::upper_bound(x.begin(), x.end(), t + reach) - x.begin();
        return std::span<const Key>(k).subspan(static_cast<std::size_t>(first),
                                               static_cast<std::size_t>(last - first));
    }

    // the closure keys whose window may reach t (in key order, as enforce_closures visits them)
    void collect_closure_keys(double t) {
        closure_keys.clear();
        const auto& k = active_keys();
        if (keys.empty()) return;
        const double reach = 2 * plateau;
        // keys' times, starts and ends never decrease: scan out from t's segment
        const auto hi = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) -
                                                 times.begin());
        std::size_t lo = hi;
        while (lo > 0 && std::max(k[lo - 1].end_s, k[lo - 1].time_s + reach) >= t) --lo;
        std::size_t end = hi;
        while (end < k.size() && std::min(k[end].start_s, k[end].time_s - reach) <= t) ++end;
        for (std::size_t i = lo; i < end; ++i)
            if (is_closure_code(k[i].code)) closure_keys.push_back(k[i]);
    }

    void start_dynamics(Dynamics& d) const {
        const auto& k = active_keys();
        d = Dynamics{};
        d.s.x = k.front().target;
        d.wx[static_cast<std::size_t>(keys.empty() ? 0 : entry.front())] = 1;
    }

    void advance(Dynamics& d, double to) const {
        const auto& k = active_keys();
        const double omega = opt.dynamics_omega_per_s;
        detail::advance_dynamics(d.s, k, to, omega, opt.dynamics_lead_s,
                                 [&](double dt, std::size_t target) {
                                     const int e = keys.empty() ? 0 : entry[target];
                                     for (int v = 0; v < kVisemeCount; ++v) {
                                         const auto vi = static_cast<std::size_t>(v);
                                         detail::spring_step(d.wx[vi], d.wv[vi], v == e ? 1.0 : 0.0,
                                                             dt, omega);
                                     }
                                 });
    }

    // the dynamics at t: committed on the frame grid while final, then from there to t
    Dynamics dynamics_at(double t) {
        const double until = final_until();
        if (committed && committed->s.t > t) committed.reset();  // an earlier t: start again
        if (!committed && final_keys > 0) {
            committed = Dynamics{};  // (not emplace(): clang 14 sees Dynamics as not default-constructible here)
            start_dynamics(*committed);
        }
        if (committed) {
            const double limit = std::min(t, until);
            for (;;) {
                const double next = static_cast<double>(committed->frame + 1) / opt.fps;
                if (next > limit) break;
                advance(*committed, next);
                ++committed->frame;
            }
        }
        Dynamics d;
        if (committed)
            d = *committed;
        else
            start_dynamics(d);
        advance(d, t);
        return d;
    }

    double final_until() const {
        if (finished) return kInf;
        if (!frames.empty()) return frames.back().t;
        if (final_keys == 0) return -kInf;
        const std::size_t lf = final_keys - 1;
        double bound = -kInf;
        switch (opt.mode) {
            case TransitionMode::Interpolate:
                if (opt.interpolation == Interpolation::Linear)
                    bound = times[lf];
                else
                    bound = tangents.empty() ? times[0] : times[tangents.size() - 1];
                break;
            case TransitionMode::Coarticulate: {
                if (!std::isfinite(coart_window)) return -kInf;
                const double next = final_keys < keys.size() ? times[final_keys] : horizon;
                const double reach = next - coart_window;
                const auto hi = std::upper_bound(times.begin(), times.end(), reach);
                if (hi == times.begin()) return -kInf;
                bound = (reach + *(hi - 1)) / 2;  // t + (distance to the nearest key) <= reach
                break;
            }
            case TransitionMode::Dynamics:
                bound = keys[lf].end_s - opt.dynamics_lead_s;
                break;
        }
        // a closure of a later key reaches back at most to its start or 2 plateaus before it
        double closures = horizon - 2 * plateau;
        if (final_keys < keys.size())
            closures = std::min({closures, keys[final_keys].start_s,
                                 keys[final_keys].time_s - 2 * plateau});
        return std::min(bound, closures);
    }

    // speech contractions (before closures and emotion) and the viseme weights at t
    void speech_at(double t, Activations& a, std::array<double, kVisemeCount>* ws) {
        const auto& k = active_keys();
        if (!frames.empty()) {
            const auto& f = frames;
            if (t <= f.front().t || f.size() == 1) {
                a = f.front().target;
                if (ws) *ws = f.front().entries;
            } else if (t >= f.back().t) {
                a = f.back().target;
                if (ws) *ws = f.back().entries;
            } else {
                const auto i = static_cast<std::size_t>(
                                   std::upper_bound(f.begin(), f.end(), t,
                                                    [](double v, const WeightFrame& x) { return v < x.t; }) -
                                   f.begin()) - 1;
                for (int p = 0; p < kActuatorCount; ++p)
                    a[p] = detail::lerp(f[i].t, f[i + 1].t, f[i].target[p], f[i + 1].target[p], t);
                if (ws)
                    for (std::size_t v = 0; v < ws->size(); ++v)
                        (*ws)[v] = detail::lerp(f[i].t, f[i + 1].t, f[i].entries[v], f[i + 1].entries[v], t);
            }
            return;
        }
        const std::vector<double> rest_time{0.0};
        const auto& x = keys.empty() ? rest_time : times;
        auto entry_at = [&](std::size_t i) {
            return static_cast<std::size_t>(keys.empty() ? 0 : entry[i]);
        };
        switch (opt.mode) {
            case TransitionMode::Interpolate: {
                const bool cubic = opt.interpolation == Interpolation::MonotoneCubic;
                if (t <= x.front() || t >= x.back()) {
                    const std::size_t i = t <= x.front() ? 0 : x.size() - 1;
                    a = k[i].target;
                    if (ws) (*ws)[entry_at(i)] += 1;
                    break;
                }
                const std::size_t i = segment(x, t);
                if (cubic && i + 1 >= tangents.size()) tail_tangents();
                for (int p = 0; p < kActuatorCount; ++p)
                    a[p] = cubic ? detail::hermite(x[i], x[i + 1], k[i].target[p], k[i + 1].target[p],
                                                   tangent(i)[p], tangent(i + 1)[p], t)
                                 : detail::lerp(x[i], x[i + 1], k[i].target[p], k[i + 1].target[p], t);
                if (ws) {
                    const double s = (t - x[i]) / (x[i + 1] - x[i]);
                    (*ws)[entry_at(i)] += 1 - s;
                    (*ws)[entry_at(i + 1)] += s;
                }
                break;
            }
            case TransitionMode::Coarticulate: {
                const auto near = coarticulation_keys(t);
                w.resize(near.size());
                for (int p = 0; p < kActuatorCount; ++p)
                    a[p] = detail::coarticulate_at(near, t, p, opt.dominance, w.data());
                if (ws) {
                    const double den = detail::dominance(near, t, kOrbicularisOrisId, opt.dominance, w.data());
                    const auto offset = static_cast<std::size_t>(near.data() - k.data());
                    if (den > 0)
                        for (std::size_t i = 0; i < near.size(); ++i) (*ws)[entry_at(offset + i)] += w[i] / den;
                }
                break;
            }
            case TransitionMode::Dynamics: {
                const auto d = dynamics_at(t);
                a = d.s.x;
                if (ws) *ws = d.wx;
                break;
            }
        }
    }

    Activations contractions(double t) {
        std::vector<Activations> speech(1);
        speech_at(t, speech[0], nullptr);
        collect_closure_keys(t);
        const std::vector<double> at{t};
        enforce_closures(speech, closure_keys, at, opt.closure_window_fraction, plateau);
        return blend_emotion(speech, closure_keys, at, mood, lib, opt)[0];
    }

    EntryWeights entry_weights(double t) {
        Activations a;
        std::array<double, kVisemeCount> ws{};
        speech_at(t, a, &ws);
        collect_closure_keys(t);
        double kappa = 0;
        for (const auto& c : closure_keys) {
            const double k = closure_window(c, t, opt.closure_window_fraction, plateau);
            if (k <= 0) continue;
            for (double& v : ws) v *= 1 - k;
            ws[static_cast<std::size_t>(entry_of(c))] += k;
            kappa = std::max(kappa, k);
        }
        EntryWeights out{};
        const double wv = opt.speech_weight;
        for (std::size_t v = 0; v < ws.size(); ++v) out[v] = wv * ws[v];
        const auto we = mood.weights_at(t);
        for (std::size_t e = 0; e < we.size(); ++e) out[kVisemeCount + e] = we[e] * (1 - wv * kappa);
        return out;
    }

    // blink starts generated so far, up to blinks_to (blink_starts is sequential from its seed,
    // so a longer clip's starts begin with a shorter one's)
    std::vector<double> blinks;
    double blinks_to = 0;

    // The tongue and lip-tuck tracks interpolate by monotone cubic whatever the mode: final at t
    // once three phone middles after t have arrived (the linear and dynamics modes finalise the
    // muscles sooner).
    double channels_final_until() const {
        if (finished) return kInf;
        if (!frames.empty()) return final_until();
        const auto& ph = timeline.phones;
        if (ph.size() < 4) return -kInf;
        const auto& p = ph[ph.size() - 4];
        return std::min(final_until(), 0.5 * (p.start_s + p.end_s));
    }

    StreamAnimator::Channels channels(double t) {
        StreamAnimator::Channels out;
        std::vector<double> none;
        if (opt.blinks && t + 1.0 >= blinks_to) {
            blinks_to = std::max(2 * blinks_to, t + kBlinkChunkS);
            blinks = blink_starts(blinks_to, opt.blink);
        }
        out.face = eyes_at(mood, opt, opt.blinks ? blinks : none, t);
        if (!frames.empty()) {  // weight frames: the frame's visemes' own tuck and tongue
            const auto e = entry_weights(t);
            double tuck = 0;
            for (int v = 0; v < kVisemeCount; ++v) {
                const double wv = e[static_cast<std::size_t>(v)];
                if (wv == 0) continue;
                tuck += wv * lip_tuck(v);
                const auto tp = tongue_posture(v);
                for (std::size_t k = 0; k < tp.size(); ++k) out.tongue[k] += wv * tp[k];
            }
            out.face[rig::kLipTuck] = std::clamp(tuck, 0.0, 1.0);
            for (double& c : out.tongue) c = std::clamp(c, 0.0, 1.0);
            return out;
        }
        // the phones near t: kChannelPhonesBefore keys before the key after t (the monotone-cubic
        // tangents there and the limiter's reach), kChannelPhonesAfter after it, starting at a phone
        // whose key no earlier key absorbs (key_visemes merges keys within kKeyMergeS)
        const auto& ph = timeline.phones;
        auto mid = [&](std::size_t i) { return 0.5 * (ph[i].start_s + ph[i].end_s); };
        std::size_t j = static_cast<std::size_t>(
            std::partition_point(ph.begin(), ph.end(), [&](const speech::TimedPhone& p) { return 0.5 * (p.start_s + p.end_s) <= t; }) -
            ph.begin());
        std::size_t i0 = j > kChannelPhonesBefore ? j - kChannelPhonesBefore : 0;
        while (i0 > 0 && mid(i0) <= mid(i0 - 1) + kKeyMergeS) --i0;
        std::size_t i1 = std::min(ph.size(), j + kChannelPhonesAfter);
        while (i1 < ph.size() && mid(i1) <= mid(i1 - 1) + kKeyMergeS) ++i1;
        speech::PhonemeTimeline part;
        part.phones.assign(ph.begin() + static_cast<std::ptrdiff_t>(i0), ph.begin() + static_cast<std::ptrdiff_t>(i1));
        if (open && i1 == ph.size()) part.phones.push_back({open->start_s, std::max(open->start_s, horizon), open->code, open->label});
        const auto c = speech_channel_track(part, {t})[0];
        out.face[rig::kLipTuck] = rig::clamp_eye(rig::kLipTuck, opt.speech_weight * c.lip_tuck);
        out.tongue = c.tongue;
        return out;
    }
};

StreamAnimator::StreamAnimator(VisemeLibrary lib, AnimateOptions options)
    : s_(std::make_unique<State>(std::move(lib), std::move(options))) {}
StreamAnimator::~StreamAnimator() = default;
StreamAnimator::StreamAnimator(StreamAnimator&&) noexcept = default;
StreamAnimator& StreamAnimator::operator=(StreamAnimator&&) noexcept = default;

void StreamAnimator::push_phone(double start_s, double end_s, int code) {
    auto& s = *s_;
    check_time(start_s, "phone");
    check_time(end_s, "phone end");
    if (s.finished) throw InvalidInput("phone at " + at_time(start_s) + ": the stream has ended");
    if (!s.frames.empty())
        throw InvalidInput("phone at " + at_time(start_s) + ": this stream takes weight frames, not phones");
    if (!(code >= 0 && code < kVisemeCount))
        throw InvalidInput("phone at " + at_time(start_s) + ": code " + std::to_string(code) +
                           " is not a DECtalk code (0-55)");
    if (end_s < start_s)
        throw InvalidInput("phone at " + at_time(start_s) + ": ends before it starts (" + at_time(end_s) + ")");
    if (s.open) {
        if (start_s < s.open->start_s)
            throw InvalidInput("phone at " + at_time(start_s) + ": starts before the open phone (" +
                               at_time(s.open->start_s) + ")");
        auto p = *s.open;
        s.open.reset();
        p.end_s = start_s;
        s.timeline.phones.push_back(p);
        s.phones_end = start_s;
    }
    if (start_s < s.phones_end - speech::kGapFillS)
        throw InvalidInput("phone at " + at_time(start_s) + ": overlaps the previous phone, which ends at " +
                           at_time(s.phones_end));
    if (start_s > s.phones_end + speech::kGapFillS) s.timeline.phones.push_back({s.phones_end, start_s, 0, ""});
    s.timeline.phones.push_back({start_s, end_s, code, std::string(kVisemeCodes[static_cast<std::size_t>(code)])});
    s.phones_end = std::max(s.phones_end, end_s);
    s.horizon = std::max(s.horizon, end_s);
    s.any_event = true;
    s.rebuild();
}

void StreamAnimator::push_phone(double start_s, int code) {
    auto& s = *s_;
    check_time(start_s, "phone");
    if (s.open) {
        const auto p = *s.open;
        s.open.reset();
        push_phone(p.start_s, start_s, p.code);  // closes it (validated there)
    } else if (s.finished) {
        throw InvalidInput("phone at " + at_time(start_s) + ": the stream has ended");
    }
    if (!(code >= 0 && code < kVisemeCount))
        throw InvalidInput("phone at " + at_time(start_s) + ": code " + std::to_string(code) +
                           " is not a DECtalk code (0-55)");
    if (start_s < s.phones_end - speech::kGapFillS)
        throw InvalidInput("phone at " + at_time(start_s) + ": overlaps the previous phone, which ends at " +
                           at_time(s.phones_end));
    if (!s.frames.empty())
        throw InvalidInput("phone at " + at_time(start_s) + ": this stream takes weight frames, not phones");
    s.open = speech::TimedPhone{start_s, start_s, code, std::string(kVisemeCodes[static_cast<std::size_t>(code)])};
    s.horizon = std::max(s.horizon, start_s);
    s.any_event = true;
    s.update_final();
}

void StreamAnimator::push_emotion(double t, int emotion, double weight) {
    auto& s = *s_;
    check_time(t, "emotion");
    if (s.finished) throw InvalidInput("emotion at " + at_time(t) + ": the stream has ended");
    if (!(emotion >= 0 && emotion < kEmotionCount))
        throw InvalidInput("emotion at " + at_time(t) + ": index " + std::to_string(emotion) +
                           " is not an emotion (0-5)");
    if (!(weight >= 0 && weight <= 1))
        throw InvalidInput("emotion at " + at_time(t) + ": weight " + general(weight) + " outside [0, 1]");
    auto& k = s.mood.keys;
    const auto at = std::upper_bound(k.begin(), k.end(), t,
                                     [](double v, const EmotionKey& x) { return v < x.time_s; });
    k.insert(at, EmotionKey{t, emotion, weight});
}

void StreamAnimator::push_weights(double t, const MorphTable& table, std::span<const double> weights) {
    auto& s = *s_;
    check_time(t, "weights");
    const std::string at = "weights at " + at_time(t);
    if (s.finished) throw InvalidInput(at + ": the stream has ended");
    if (!s.timeline.phones.empty() || s.open)
        throw InvalidInput(at + ": this stream takes phones, not weight frames");
    if (weights.size() != table.names.size())
        throw InvalidInput(at + ": " + std::to_string(weights.size()) + " weights for the " +
                           std::to_string(table.names.size()) + " names of table " + table.id);
    if (!s.frames.empty() && t <= s.frames.back().t)
        throw InvalidInput(at + ": not after the previous frame (" + at_time(s.frames.back().t) + ")");
    State::WeightFrame f{t, {}, {}};
    for (std::size_t i = 0; i < weights.size(); ++i) {
        const double w = weights[i];
        if (!(w >= 0 && w <= 1))
            throw InvalidInput(at + ": " + table.names[i] + ": weight " + general(w) + " outside [0, 1]");
        if (w == 0) continue;
        const auto shape = morph_shape(table, i, s.lib);
        for (int p = 0; p < kActuatorCount; ++p) f.target[p] += w * shape[p];
        double sum = 0;
        for (int v = 0; v < kVisemeCount; ++v) sum += table.rows[i][static_cast<std::size_t>(v)];
        if (sum > 0)
            for (int v = 0; v < kVisemeCount; ++v)
                f.entries[static_cast<std::size_t>(v)] += w * table.rows[i][static_cast<std::size_t>(v)] / sum;
    }
    s.frames.push_back(f);
    s.horizon = std::max(s.horizon, t);
    s.any_event = true;
}

void StreamAnimator::advance_to(double t) {
    auto& s = *s_;
    check_time(t, "advance");
    s.horizon = std::max(s.horizon, t);
    s.update_final();
}

void StreamAnimator::finish(std::optional<double> end_s) {
    auto& s = *s_;
    if (s.finished) return;
    if (s.open) {
        const double end = end_s.value_or(s.open->start_s);
        if (end < s.open->start_s)
            throw InvalidInput("end at " + at_time(end) + ": before the open phone's start (" +
                               at_time(s.open->start_s) + ")");
        const auto p = *s.open;
        s.open.reset();
        push_phone(p.start_s, end, p.code);
    }
    s.finished = true;
    s.update_final();
}

bool StreamAnimator::finished() const { return s_->finished; }
double StreamAnimator::final_until() const { return s_->final_until(); }
double StreamAnimator::horizon() const { return s_->horizon; }
Activations StreamAnimator::contractions(double t) { return s_->contractions(t); }
EntryWeights StreamAnimator::entry_weights(double t) { return s_->entry_weights(t); }
StreamAnimator::Channels StreamAnimator::channels(double t) { return s_->channels(t); }
double StreamAnimator::channels_final_until() const { return s_->channels_final_until(); }

void StreamAnimator::morph_weights(double t, const MorphTable& table, std::vector<double>& out) {
    table.weights(s_->entry_weights(t), out);
}

void StreamAnimator::pose(double t, const rig::Deformer& deformer, std::vector<glm::dvec3>& out) {
    deformer.pose(s_->contractions(t), out);
}

const speech::PhonemeTimeline& StreamAnimator::timeline() const { return s_->timeline; }
const EmotionTrack& StreamAnimator::mood() const { return s_->mood; }
const AnimateOptions& StreamAnimator::options() const { return s_->opt; }
const VisemeLibrary& StreamAnimator::library() const { return s_->lib; }

}  // namespace oris::library
