// Leave-one-clip-out resynthesis: build from the others, animate the held-out clip's phones,
// correlate the rig's lips with the tracked ones.

#include "author/eval_corpus.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "author/mouth_appearance.h"
#include "capture/mouth_crops.h"
#include "library/animate.h"
#include "media/face_image.h"
#include "render/render.h"
#include "library/starter.h"
#include "rig/deform.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "speech/phonemes.h"

namespace oris::author {
namespace {

// The held-out clip's phone timings as the animator's timeline (ARPAbet labels; pauses silence).
speech::PhonemeTimeline timeline_of(const std::vector<speech::TimedLabel>& phones) {
    speech::PhonemeTimeline t;
    for (const auto& p : phones) {
        const auto code = speech::map_phone(p.label, speech::PhoneSet::Arpabet);
        t.phones.push_back({p.start_s, p.end_s, code.value_or(0), p.label});
    }
    return t;
}

// The rig's openness and width (mm) at each valid frame of the clip, animated with `lib`.
void animate_lips(const rig::RiggedFace& face, const rig::Deformer& deformer, const library::VisemeLibrary& lib,
                  const ClipResult& clip, std::vector<double>& openness, std::vector<double>& width) {
    library::AnimateOptions o;
    o.fps = clip.track->fps;
    o.limits = library::rig_limits(face.rig);
    std::vector<double> times;
    for (const auto& f : clip.track->frames)
        if (f.valid) times.push_back(f.time_s);
    const auto frames = library::animate_at(timeline_of(clip.phones), lib, {}, o, times);
    std::vector<glm::dvec3> rest, posed;
    deformer.pose(Activations{}, rest);
    openness.clear();
    width.clear();
    for (const auto& f : frames) {
        deformer.pose(f.contractions, posed);
        const auto d = rig::measure_lips(face.rig, posed, rest);
        openness.push_back(d[LipDim::Openness].value_or(0.0));
        width.push_back(d[LipDim::Width].value_or(0.0));
    }
}

ResynthScore score(const std::vector<double>& real_open, const std::vector<double>& real_width,
                   const std::vector<double>& open, const std::vector<double>& width, int max_lag) {
    ResynthScore s;
    s.openness_r = pearson(real_open, open);
    s.width_r = pearson(real_width, width);
    s.openness_r_lag = best_lagged_pearson(real_open, open, max_lag, &s.openness_lag);
    s.width_r_lag = best_lagged_pearson(real_width, width, max_lag, &s.width_lag);
    return s;
}

void mean_into(ResynthScore& m, const std::vector<const ResynthScore*>& all) {
    auto mean = [&](std::optional<double> ResynthScore::*field) -> std::optional<double> {
        double sum = 0;
        int n = 0;
        for (const auto* s : all)
            if (s->*field) {
                sum += *(s->*field);
                ++n;
            }
        return n ? std::optional<double>(sum / n) : std::nullopt;
    };
    m.openness_r = mean(&ResynthScore::openness_r);
    m.openness_r_lag = mean(&ResynthScore::openness_r_lag);
    m.width_r = mean(&ResynthScore::width_r);
    m.width_r_lag = mean(&ResynthScore::width_r_lag);
}

}  // namespace

std::optional<double> pearson(const std::vector<double>& a, const std::vector<double>& b) {
    const std::size_t n = std::min(a.size(), b.size());
    if (n < 3) return std::nullopt;
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= static_cast<double>(n);
    mb /= static_cast<double>(n);
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    if (saa <= 0 || sbb <= 0) return std::nullopt;
    return sab / std::sqrt(saa * sbb);
}

std::optional<double> best_lagged_pearson(const std::vector<double>& a, const std::vector<double>& b, int max_lag,
                                          int* lag) {
    std::optional<double> best;
    const int n = static_cast<int>(std::min(a.size(), b.size()));
    for (int L = -max_lag; L <= max_lag; ++L) {
        std::vector<double> x, y;
        for (int i = 0; i < n; ++i)
            if (i + L >= 0 && i + L < n) {
                x.push_back(a[static_cast<std::size_t>(i)]);
                y.push_back(b[static_cast<std::size_t>(i + L)]);
            }
        const auto r = pearson(x, y);
        if (r && (!best || *r > *best)) {
            best = r;
            if (lag) *lag = L;
        }
    }
    return best;
}

ResynthLibrary parse_resynth_library(const std::string& text) {
    if (text == "others") return ResynthLibrary::Others;
    if (text == "all") return ResynthLibrary::All;
    if (text == "own") return ResynthLibrary::Own;
    throw InvalidInput("--library-from: '" + text + "': expected others, all or own");
}

ResynthReport evaluate_resynthesis(const rig::RiggedFace& face,
                                   const std::vector<ClipSpec>& clips,
                                   const ResynthOptions& options) {
    if (!options.corpus.build.base) throw InvalidInput("eval resynth: needs the starter library");
    // The map once: a build of all clips keeps every clip's targets, track and phones.
    const CorpusBuild all = build_from_clips(face, clips, options.corpus);
    std::vector<std::size_t> usable;
    for (std::size_t i = 0; i < all.clips.size(); ++i)
        if (all.clips[i].targets) usable.push_back(i);
    if (usable.size() < 2) throw InvalidInput("eval resynth: needs at least 2 usable clips");
    const rig::Deformer deformer(face.rig, face.mesh);
    const auto& starter = options.corpus.build.base->library;
    ResynthReport out;
    std::vector<const ResynthScore*> built_scores, starter_scores;
    out.clips.reserve(all.clips.size());
    for (std::size_t i = 0; i < all.clips.size(); ++i) {
        const auto& c = all.clips[i];
        ResynthClip rc;
        rc.clip = c.record.clip;
        if (!c.targets) {
            rc.status = c.record.status;
            out.clips.push_back(rc);
            continue;
        }
        std::vector<fit::VisemeTargets> parts;
        std::vector<std::string> names;
        for (std::size_t j : usable)
            if (options.library == ResynthLibrary::All || (j == i) == (options.library == ResynthLibrary::Own)) {
                parts.push_back(*all.clips[j].targets);
                names.push_back(all.clips[j].record.clip);
            }
        const auto pooled = fit::pool_viseme_targets(parts, names, options.corpus.pool);
        const auto built = build_library(face, pooled, "pool without " + rc.clip, options.corpus.build);
        // The frames compared, of the valid ones (what animate_lips animates): all, or the speech's.
        double speech_from = -1e300, speech_to = 1e300;
        if (options.speech_only) {
            speech_from = 1e300;
            speech_to = -1e300;
            for (const auto& p : c.phones)
                if (!speech::is_pause_label(p.label)) {
                    speech_from = std::min(speech_from, p.start_s);
                    speech_to = std::max(speech_to, p.end_s);
                }
        }
        std::vector<bool> keep;
        std::vector<double>& real_open = rc.series.real_openness_mm;
        std::vector<double> real_width;
        for (const auto& f : c.track->frames)
            if (f.valid) {
                keep.push_back(f.time_s >= speech_from && f.time_s < speech_to);
                if (!keep.back()) continue;
                real_open.push_back(f.mm[LipDim::Openness].value_or(0.0));
                real_width.push_back(f.mm[LipDim::Width].value_or(0.0));
                rc.series.frame.push_back(f.index);
                rc.series.time_s.push_back(f.time_s);
                const auto in = std::find_if(c.phones.begin(), c.phones.end(), [&](const speech::TimedLabel& p) {
                    return f.time_s >= p.start_s && f.time_s < p.end_s;
                });
                rc.series.phone.push_back(in == c.phones.end() ? std::string() : in->label);
                rc.series.pause.push_back(in == c.phones.end() || speech::is_pause_label(in->label));
            }
        auto kept = [&](std::vector<double>& v) {
            std::size_t n = 0;
            for (std::size_t k = 0; k < v.size() && k < keep.size(); ++k)
                if (keep[k]) v[n++] = v[k];
            v.resize(n);
        };
        std::vector<double> open, width;
        animate_lips(face, deformer, built.library, c, open, width);
        kept(open);
        kept(width);
        rc.built = score(real_open, real_width, open, width, options.max_lag);
        rc.series.built_openness_mm = open;
        animate_lips(face, deformer, starter, c, open, width);
        kept(open);
        kept(width);
        rc.starter = score(real_open, real_width, open, width, options.max_lag);
        rc.series.starter_openness_mm = open;
        rc.phones = c.phones;
        rc.frames = static_cast<int>(real_open.size());
        rc.status = "used";
        out.clips.push_back(rc);
    }
    for (const auto& c : out.clips)
        if (c.status == "used") {
            built_scores.push_back(&c.built);
            starter_scores.push_back(&c.starter);
        }
    mean_into(out.mean_built, built_scores);
    mean_into(out.mean_starter, starter_scores);
    return out;
}

namespace {

constexpr int kClasses = 8;
constexpr std::array<LipDim, 3> kLipFeatures{LipDim::Width, LipDim::Openness, LipDim::OuterHeight};
// The stimulus of docs/model.md 12.2: 300 ms of silence, the viseme for 200 ms, 300 ms of silence.
constexpr double kSilenceS = 0.3, kVisemeS = 0.2;

std::string observation_key(const std::string& clip, int frame) { return clip + "@" + std::to_string(frame); }

// Frames whose median appearance is a clip's closed neutral mouth: its least open valid frames.
constexpr int kNeutralLookFrames = 5;

// The appearance of every real key posture the pool holds, by "clip@frame", from the clips'
// videos, as the change from the clip's closed neutral mouth (the median of its
// kNeutralLookFrames least open frames), as the rig's stimuli are from its rest.
std::map<std::string, MouthAppearance> real_appearance(const CorpusBuild& corpus, int size) {
    std::map<std::string, std::vector<int>> wanted;
    for (const auto& t : corpus.pooled.targets)
        for (const auto& o : t.observations) wanted[o.clip].push_back(o.frame);
    std::map<std::string, MouthAppearance> out;
    for (const auto& c : corpus.clips) {
        if (!c.track) continue;
        const auto w = wanted.find(c.record.clip);
        if (w == wanted.end()) continue;
        std::vector<int> closed;
        for (const auto& f : c.track->frames)
            if (f.valid && f.mm[LipDim::Openness]) closed.push_back(f.index);
        std::sort(closed.begin(), closed.end(), [&](int a, int b) {
            const auto& fr = c.track->frames;
            return std::pair(*fr[static_cast<std::size_t>(a)].mm[LipDim::Openness], a) <
                   std::pair(*fr[static_cast<std::size_t>(b)].mm[LipDim::Openness], b);
        });
        closed.resize(std::min<std::size_t>(closed.size(), kNeutralLookFrames));
        std::vector<int> frames = w->second;
        frames.insert(frames.end(), closed.begin(), closed.end());
        const auto crops = capture::mouth_crops(c.spec.video, *c.track, frames, size);
        auto look = [&](int frame) {
            const auto& crop = crops.at(frame);
            return mouth_appearance(crop.width, crop.height, crop.rgb, crop.mouth_px, crop.face_scale_px);
        };
        std::vector<double> cavity, teeth;
        for (int f : closed)
            if (crops.count(f)) {
                cavity.push_back(look(f).cavity);
                teeth.push_back(look(f).teeth);
            }
        if (cavity.empty()) continue;
        const MouthAppearance neutral{fit::median(cavity), fit::median(teeth)};
        for (int f : w->second)
            if (crops.count(f)) {
                const auto a = look(f);
                out[observation_key(c.record.clip, f)] = {a.cavity - neutral.cavity, a.teeth - neutral.teeth};
            }
    }
    return out;
}

double distance2(const std::vector<double>& x, const std::vector<double>& c, const std::vector<double>& spread) {
    double d = 0;
    for (std::size_t f = 0; f < x.size(); ++f) {
        const double z = (x[f] - c[f]) / spread[f];
        d += z * z;
    }
    return d;
}

struct Observer {
    std::vector<std::optional<std::vector<double>>> centroid;  // per class
    std::vector<double> spread;                                  // per feature

    // Centroids (per-feature medians) and the pooled within-class spread of `real` (class,
    // features), leaving out the samples `skip` marks (none when empty).
    Observer(const std::vector<std::pair<int, std::vector<double>>>& real, std::size_t features,
             const std::vector<bool>& skip = {})
        : centroid(kClasses), spread(features, 1.0) {
        std::vector<std::vector<double>> deviations(features);
        for (int k = 0; k < kClasses; ++k) {
            std::vector<std::vector<double>> v(features);
            for (std::size_t i = 0; i < real.size(); ++i)
                if ((skip.empty() || !skip[i]) && real[i].first == k)
                    for (std::size_t f = 0; f < features; ++f) v[f].push_back(real[i].second[f]);
            if (v.empty() || v[0].empty()) continue;
            std::vector<double> c(features);
            for (std::size_t f = 0; f < features; ++f) {
                c[f] = fit::median(v[f]);
                for (double x : v[f]) deviations[f].push_back(std::abs(x - c[f]));
            }
            centroid[static_cast<std::size_t>(k)] = std::move(c);
        }
        for (std::size_t f = 0; f < features; ++f)
            if (!deviations[f].empty()) spread[f] = std::max(fit::kMadToSigma * fit::median(deviations[f]), 1e-4);
    }

    int answer(const std::vector<double>& x) const {
        std::vector<std::vector<double>> c;
        for (const auto& k : centroid) c.push_back(k.value_or(std::vector<double>{}));
        return nearest_centroid(c, spread, x);
    }
};

}  // namespace

int nearest_centroid(const std::vector<std::vector<double>>& centroids, const std::vector<double>& spread,
                     const std::vector<double>& x) {
    int best = -1;
    double best_d = 0;
    for (std::size_t j = 0; j < centroids.size(); ++j) {
        if (centroids[j].empty()) continue;
        const double d = distance2(x, centroids[j], spread);
        if (best < 0 || d < best_d) {
            best = static_cast<int>(j);
            best_d = d;
        }
    }
    return best;
}

IdentifyReport evaluate_identification(const rig::RiggedFace& face,
                                       const library::VisemeLibrary& lib,
                                       const CorpusBuild& corpus,
                                       const IdentifyOptions& options) {
    IdentifyReport out;
    for (LipDim d : kLipFeatures) out.features.emplace_back(kLipDimNames[static_cast<std::size_t>(d)]);
    if (options.appearance) out.features.emplace_back("cavity");
    const std::size_t nf = out.features.size();
    std::array<std::vector<int>, kClasses> codes;
    for (int c = 1; c < library::kVisemeCount; ++c)
        if (const auto k = speech::perceptual_class(c)) codes[static_cast<std::size_t>(*k - 'a')].push_back(c);
    for (const auto& cs : codes) {
        std::string name;
        for (int c : cs) {
            if (!name.empty()) name += ' ';
            name += library::kVisemeCodes[static_cast<std::size_t>(c)];
        }
        out.classes.push_back(name);
    }
    // The real key postures of the eight classes, as feature vectors.
    const auto looks = options.appearance ? real_appearance(corpus, options.crop_size)
                                          : std::map<std::string, MouthAppearance>{};
    const auto set = speech::parse_phone_set(corpus.pooled.phone_set);
    std::vector<std::pair<int, std::vector<double>>> real;
    std::vector<bool> observed_code(library::kVisemeCount, false);
    for (const auto& t : corpus.pooled.targets) {
        const auto code = speech::map_phone(t.label, set);
        if (!code) continue;
        if (!t.observations.empty()) observed_code[static_cast<std::size_t>(*code)] = true;
        const auto k = speech::perceptual_class(*code);
        if (!k) continue;
        for (const auto& o : t.observations) {
            if (!std::all_of(kLipFeatures.begin(), kLipFeatures.end(), [&](LipDim d) { return o.normalised[d].has_value(); }))
                continue;
            std::vector<double> x;
            for (LipDim d : kLipFeatures) x.push_back(*o.normalised[d]);
            if (options.appearance) {
                const auto a = looks.find(observation_key(o.clip, o.frame));
                if (a == looks.end()) continue;
                x.push_back(a->second.cavity);
            }
            out.real.push_back({t.label, o.clip, o.frame, *k - 'a', x, o.normalised});
            real.emplace_back(*k - 'a', std::move(x));
        }
    }
    const Observer observer(real, nf);
    out.spread = observer.spread;
    for (int k = 0; k < kClasses; ++k) {
        out.real_samples.push_back(static_cast<int>(std::count_if(real.begin(), real.end(), [&](const auto& r) { return r.first == k; })));
        out.centroids.push_back(observer.centroid[static_cast<std::size_t>(k)].value_or(std::vector<double>{}));
    }
    // How well the observer reads the real talker, leave one clip out: each clip's key postures
    // against the centroids and spread of the other clips' (a clip's postures share its neutral
    // and face scale, so leaving out one posture alone would leak); a class no other clip shows
    // is not counted.
    {
        std::vector<int> hits(kClasses, 0), n(kClasses, 0);
        std::map<std::string, std::vector<std::size_t>> by_clip;
        for (std::size_t i = 0; i < real.size(); ++i) by_clip[out.real[i].clip].push_back(i);
        for (const auto& [clip, members] : by_clip) {
            std::vector<bool> skip(real.size(), false);
            for (std::size_t i : members) skip[i] = true;
            const Observer others(real, nf, skip);
            for (std::size_t i : members) {
                const int k = real[i].first;
                if (!others.centroid[static_cast<std::size_t>(k)]) continue;
                ++n[static_cast<std::size_t>(k)];
                if (others.answer(real[i].second) == k) ++hits[static_cast<std::size_t>(k)];
            }
        }
        int classes = 0;
        for (int k = 0; k < kClasses; ++k) {
            if (n[static_cast<std::size_t>(k)] == 0) {
                out.real_correct.emplace_back();
                continue;
            }
            const double r = static_cast<double>(hits[static_cast<std::size_t>(k)]) / n[static_cast<std::size_t>(k)];
            out.real_correct.emplace_back(r);
            out.real_mean_correct += r;
            ++classes;
        }
        if (classes) out.real_mean_correct /= classes;
    }
    // The stimuli, animated and measured at each viseme's key (its target: interpolation passes
    // through the keys), the appearance from a render framed like the video's mouth crops.
    const rig::Deformer deformer(face.rig, face.mesh);
    std::vector<glm::dvec3> rest, posed;
    deformer.pose(Activations{}, rest);
    std::optional<render::Renderer> renderer;
    auto look = [&](const Activations& a) {
        std::optional<media::ExtraParts> extra;
        if (options.parts)
            extra = media::extra_parts(*options.parts, rig::pose_mouth_parts(*options.parts, deformer, a, {}));
        const auto pic = media::render_mouth(*renderer, face, posed, extra ? &*extra : nullptr);
        return mouth_appearance(pic.image.width, pic.image.height, pic.image.rgb, pic.mouth_px, pic.face_scale_px);
    };
    MouthAppearance rest_look;
    if (options.appearance) {
        renderer.emplace(options.crop_size, options.crop_size, render::kStillSamples);
        posed = rest;
        rest_look = look(Activations{});
    }
    library::AnimateOptions o;
    o.fps = 25;
    o.limits = library::rig_limits(face.rig);
    out.rates.assign(kClasses, std::vector<double>(kClasses, 0.0));
    out.stimuli.assign(kClasses, 0);
    for (int k = 0; k < kClasses; ++k)
        for (int code : codes[static_cast<std::size_t>(k)]) {
            const std::string name(library::kVisemeCodes[static_cast<std::size_t>(code)]);
            speech::PhonemeTimeline t;
            t.phones = {{0.0, kSilenceS, 0, "sil"},
                        {kSilenceS, kSilenceS + kVisemeS, code, name},
                        {kSilenceS + kVisemeS, 2 * kSilenceS + kVisemeS, 0, "sil"}};
            const auto frames = library::animate_at(t, lib, {}, o, {kSilenceS + kVisemeS / 2});
            deformer.pose(frames.front().contractions, posed);
            const auto m = rig::measure_lips_full(face.rig, posed, rest);
            std::vector<double> x;
            for (LipDim d : kLipFeatures) x.push_back(m.normalised[d].value_or(0.0));
            if (renderer) x.push_back(look(frames.front().contractions).cavity - rest_look.cavity);
            const int best = observer.answer(x);
            out.answers.push_back({name, k, best, x, observed_code[static_cast<std::size_t>(code)], m.normalised});
            ++out.stimuli[static_cast<std::size_t>(k)];
            if (best >= 0) out.rates[static_cast<std::size_t>(k)][static_cast<std::size_t>(best)] += 1.0;
        }
    for (int k = 0; k < kClasses; ++k) {
        auto& row = out.rates[static_cast<std::size_t>(k)];
        const double n = out.stimuli[static_cast<std::size_t>(k)];
        if (n > 0)
            for (auto& v : row) v /= n;
        out.correct.push_back(row[static_cast<std::size_t>(k)]);
        out.mean_correct += row[static_cast<std::size_t>(k)] / kClasses;
    }
    int observed_classes = 0;
    for (int k = 0; k < kClasses; ++k) {
        int n = 0, hits = 0;
        for (const auto& a : out.answers)
            if (a.presented == k && a.observed) {
                ++n;
                hits += a.answered == k ? 1 : 0;
            }
        if (n == 0) {
            out.correct_observed.emplace_back();
            continue;
        }
        out.correct_observed.emplace_back(static_cast<double>(hits) / n);
        out.mean_correct_observed += *out.correct_observed.back();
        ++observed_classes;
    }
    if (observed_classes) out.mean_correct_observed /= observed_classes;
    return out;
}

}  // namespace oris::author
