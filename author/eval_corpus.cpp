// Leave-one-clip-out resynthesis: build from the others, animate the held-out clip's phones,
// correlate the rig's lips with the tracked ones.

#include "author/eval_corpus.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "library/animate.h"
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
            if (j != i) {
                parts.push_back(*all.clips[j].targets);
                names.push_back(all.clips[j].record.clip);
            }
        const auto pooled = fit::pool_viseme_targets(parts, names, options.corpus.pool);
        const auto built = build_library(face, pooled, "pool without " + rc.clip, options.corpus.build);
        std::vector<double> real_open, real_width;
        for (const auto& f : c.track->frames)
            if (f.valid) {
                real_open.push_back(f.mm[LipDim::Openness].value_or(0.0));
                real_width.push_back(f.mm[LipDim::Width].value_or(0.0));
            }
        std::vector<double> open, width;
        animate_lips(face, deformer, built.library, c, open, width);
        rc.built = score(real_open, real_width, open, width, options.max_lag);
        animate_lips(face, deformer, starter, c, open, width);
        rc.starter = score(real_open, real_width, open, width, options.max_lag);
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

IdentifyReport evaluate_identification(const rig::RiggedFace& face,
                                       const library::VisemeLibrary& lib,
                                       const fit::VisemeTargets& pooled) {
    constexpr std::array<LipDim, 3> kFeatures{LipDim::Width, LipDim::Openness, LipDim::OuterHeight};
    constexpr int kClasses = 8;
    constexpr double kSilenceS = 0.4, kVisemeS = 0.2;  // the stimulus: 0.4 s, the viseme 0.2 s, 0.4 s
    IdentifyReport out;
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
    // Real centroids: the median of each class's key postures, and the within-class spread.
    const auto set = speech::parse_phone_set(pooled.phone_set);
    std::array<std::array<std::vector<double>, 3>, kClasses> real;
    for (const auto& t : pooled.targets) {
        const auto code = speech::map_phone(t.label, set);
        if (!code) continue;
        const auto k = speech::perceptual_class(*code);
        if (!k) continue;
        for (const auto& o : t.observations)
            if (std::all_of(kFeatures.begin(), kFeatures.end(), [&](LipDim d) { return o.normalised[d].has_value(); }))
                for (std::size_t f = 0; f < kFeatures.size(); ++f)
                    real[static_cast<std::size_t>(*k - 'a')][f].push_back(*o.normalised[kFeatures[f]]);
    }
    std::array<std::optional<std::array<double, 3>>, kClasses> centroid;
    std::array<std::vector<double>, 3> deviations;
    for (int k = 0; k < kClasses; ++k) {
        const auto& r = real[static_cast<std::size_t>(k)];
        out.real_samples.push_back(static_cast<int>(r[0].size()));
        if (r[0].empty()) continue;
        std::array<double, 3> c{};
        for (std::size_t f = 0; f < 3; ++f) {
            c[f] = fit::median(r[f]);
            for (double v : r[f]) deviations[f].push_back(std::abs(v - c[f]));
        }
        centroid[static_cast<std::size_t>(k)] = c;
    }
    std::array<double, 3> spread{};
    for (std::size_t f = 0; f < 3; ++f)
        spread[f] = deviations[f].empty() ? 1.0 : std::max(fit::kMadToSigma * fit::median(deviations[f]), 1e-3);
    // The stimuli, animated and measured at each viseme's key.
    const rig::Deformer deformer(face.rig, face.mesh);
    std::vector<glm::dvec3> rest, posed;
    deformer.pose(Activations{}, rest);
    library::AnimateOptions o;
    o.fps = 25;
    o.limits = library::rig_limits(face.rig);
    out.rates.assign(kClasses, std::vector<double>(kClasses, 0.0));
    out.stimuli.assign(kClasses, 0);
    for (int k = 0; k < kClasses; ++k)
        for (int code : codes[static_cast<std::size_t>(k)]) {
            speech::PhonemeTimeline t;
            t.phones = {{0.0, kSilenceS, 0, "sil"},
                        {kSilenceS, kSilenceS + kVisemeS, code, std::string(library::kVisemeCodes[static_cast<std::size_t>(code)])},
                        {kSilenceS + kVisemeS, 2 * kSilenceS + kVisemeS, 0, "sil"}};
            const auto frames = library::animate_at(t, lib, {}, o, {kSilenceS + kVisemeS / 2});
            deformer.pose(frames.front().contractions, posed);
            const auto m = rig::measure_lips_full(face.rig, posed, rest);
            int best = -1;
            double best_d = 0;
            for (int j = 0; j < kClasses; ++j) {
                const auto& c = centroid[static_cast<std::size_t>(j)];
                if (!c) continue;
                double d = 0;
                for (std::size_t f = 0; f < 3; ++f) {
                    const double z = (m.normalised[kFeatures[f]].value_or(0.0) - (*c)[f]) / spread[f];
                    d += z * z;
                }
                if (best < 0 || d < best_d) {
                    best = j;
                    best_d = d;
                }
            }
            out.answers.push_back({std::string(library::kVisemeCodes[static_cast<std::size_t>(code)]), k, best});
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
    return out;
}

}  // namespace oris::author
