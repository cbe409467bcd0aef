#pragma once
//! \file The reduce of a corpus build (`oris pool`): viseme targets of many clips pooled per phone
//! label, robustly. Every key posture (observation) is kept, so pooling pools equals pooling the
//! clips (associative and commutative: the result depends only on the set of observations).
//!
//! Per label and dimension: the median of the observations (normalised: each clip by its own
//! neutral and face scale, docs/model.md 0.3; and mm), the spread as 1.4826 x the median absolute
//! deviation (the standard deviation for normally distributed samples), the count, and the
//! outliers: observations further than `outlier_k` spreads (at least `spread_floor` face scales)
//! from the median in any normalised dimension, named "clip@frame". They stay in the pool (the
//! median is already robust to them); they are named so a user can look at them.

#include <string>
#include <vector>

#include "fit/viseme_targets.h"

namespace oris::fit {

//! 1.4826 x MAD estimates the standard deviation of a normal distribution.
inline constexpr double kMadToSigma = 1.4826;

struct PoolOptions {
    double outlier_k = 3.0;      //!< outlier beyond this many robust spreads from the median
    double spread_floor = 0.02;  //!< smallest spread used for outliers, face scales (~1.8 mm)
};

//! The median of `v` (the mean of the two middle values for an even count). \pre !v.empty()
double median(std::vector<double> v);

//! Pools targets files (`names[i]` names parts[i] in errors). A part without observations
//! (an older targets file) contributes each target's mean `samples` times, at its frames; a part
//! without sources is one source, its `source` (or its name).
//! \throw oris::InvalidInput naming the files: no parts, different phone sets, a clip in two parts.
VisemeTargets pool_viseme_targets(const std::vector<VisemeTargets>& parts,
                                  const std::vector<std::string>& names,
                                  const PoolOptions& options = {});

}  // namespace oris::fit
