// The reduce: observations of many clips pooled per label by median and MAD.

#include "fit/viseme_pool.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "rig/vocab/errors.h"

namespace oris::fit {
namespace {

// The observations of a part, made from its means when it kept none.
std::vector<TargetObservation> observations_of(const VisemeTarget& t, const std::string& clip) {
    if (!t.observations.empty()) return t.observations;
    std::vector<TargetObservation> out;
    const int n = std::max(t.samples, 1);
    for (int i = 0; i < n; ++i) {
        TargetObservation o;
        o.clip = clip;
        o.frame = i < static_cast<int>(t.frames.size()) ? t.frames[static_cast<std::size_t>(i)] : 0;
        o.mm = t.mm;
        o.normalised = t.normalised;
        out.push_back(o);
    }
    return out;
}

bool observation_less(const TargetObservation& a, const TargetObservation& b) {
    return std::tie(a.clip, a.frame) < std::tie(b.clip, b.frame);
}

}  // namespace

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

VisemeTargets pool_viseme_targets(const std::vector<VisemeTargets>& parts,
                                  const std::vector<std::string>& names,
                                  const PoolOptions& options) {
    if (parts.empty()) throw InvalidInput("pool: no targets to pool");
    auto name = [&](std::size_t i) { return i < names.size() ? names[i] : "part " + std::to_string(i + 1); };
    VisemeTargets out;
    out.phone_set = parts.front().phone_set;
    std::map<std::string, std::size_t> clip_part;  // clip -> the part it came from
    std::map<std::string, TargetSource> sources;
    std::map<std::string, std::vector<TargetObservation>> by_label;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const auto& p = parts[i];
        if (p.phone_set != out.phone_set)
            throw InvalidInput(name(i) + ": phone_set '" + p.phone_set + "' differs from " + name(0) + "'s '" +
                               out.phone_set + "'");
        const std::string fallback = p.source.empty() ? name(i) : p.source;
        std::vector<TargetSource> srcs = p.sources;
        if (srcs.empty()) srcs.push_back({fallback, "", p.face_scale_mm});
        for (const auto& s : srcs) {
            const auto [it, fresh] = clip_part.emplace(s.clip, i);
            if (!fresh)
                throw InvalidInput(name(i) + ": clip '" + s.clip + "' is pooled already (from " + name(it->second) +
                                   "): a clip may enter a pool once");
            sources[s.clip] = s;
        }
        for (const auto& t : p.targets) {
            auto obs = observations_of(t, srcs.size() == 1 ? srcs.front().clip : fallback);
            auto& all = by_label[t.label];
            all.insert(all.end(), obs.begin(), obs.end());
        }
    }
    std::vector<double> scales;
    for (const auto& [clip, s] : sources) {
        out.sources.push_back(s);
        if (s.face_scale_mm) scales.push_back(*s.face_scale_mm);
    }
    if (!scales.empty()) out.face_scale_mm = median(scales);
    out.source = out.sources.size() == 1 ? out.sources.front().clip
                                         : "pool of " + std::to_string(out.sources.size()) + " clips";
    for (auto& [label, obs] : by_label) {
        std::sort(obs.begin(), obs.end(), observation_less);
        VisemeTarget t;
        t.label = label;
        t.samples = static_cast<int>(obs.size());
        for (const auto& o : obs) t.frames.push_back(o.frame);
        std::vector<bool> outlier(obs.size(), false);
        for (int d = 0; d < kLipDimCount; ++d) {
            const auto dim = static_cast<LipDim>(d);
            for (const bool norm : {true, false}) {
                std::vector<double> v;
                for (const auto& o : obs) {
                    const auto& x = norm ? o.normalised[dim] : o.mm[dim];
                    if (x) v.push_back(*x);
                }
                if (v.empty()) continue;
                const double m = median(v);
                std::vector<double> dev;
                for (double x : v) dev.push_back(std::abs(x - m));
                const double spread = kMadToSigma * median(dev);
                if (norm) {
                    t.normalised[dim] = m;
                    t.spread_normalised[dim] = spread;
                    const double limit = options.outlier_k * std::max(spread, options.spread_floor);
                    for (std::size_t k = 0; k < obs.size(); ++k)
                        if (obs[k].normalised[dim] && std::abs(*obs[k].normalised[dim] - m) > limit) outlier[k] = true;
                } else {
                    t.mm[dim] = m;
                    t.spread_mm[dim] = spread;
                }
            }
        }
        for (std::size_t k = 0; k < obs.size(); ++k)
            if (outlier[k]) t.outliers.push_back(obs[k].clip + "@" + std::to_string(obs[k].frame));
        t.observations = std::move(obs);
        out.targets.push_back(std::move(t));
    }
    return out;
}

}  // namespace oris::fit
