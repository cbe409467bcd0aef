// oris::author resynthesis (author/eval_corpus.h): the correlation helpers on known series, and
// leave-one-clip-out on the bundled clips of GRID talker s1: the built library follows the
// held-out clips' lips better than the starter library.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <initializer_list>
#include <vector>

#include "author/eval_corpus.h"
#include "rig/vocab/errors.h"
#include "author_support.h"

namespace oris::author {
namespace {

constexpr double kExact = 1e-12;

TEST(EvalCorpus, PearsonOfKnownSeries) {
    EXPECT_NEAR(*pearson({1, 2, 3, 4}, {2, 4, 6, 8}), 1.0, kExact);
    EXPECT_NEAR(*pearson({1, 2, 3, 4}, {8, 6, 4, 2}), -1.0, kExact);
    EXPECT_FALSE(pearson({1, 1, 1}, {1, 2, 3})) << "a constant series has no correlation";
    EXPECT_FALSE(pearson({1, 2}, {1, 2})) << "too short";
    // b is a shifted by two samples: the lagged r finds the shift
    std::vector<double> a, b;
    for (int i = 0; i < 40; ++i) {
        a.push_back(std::sin(0.4 * i) + 0.3 * std::sin(1.7 * i));
        b.push_back(std::sin(0.4 * (i - 2)) + 0.3 * std::sin(1.7 * (i - 2)));
    }
    int lag = 0;
    EXPECT_NEAR(*best_lagged_pearson(a, b, 2, &lag), 1.0, 1e-9);
    EXPECT_EQ(lag, 2);
    EXPECT_LT(*pearson(a, b), 0.9);
}

// Bundled clips of GRID talker s1, each with its .align.
std::vector<ClipSpec> s1_clips(std::initializer_list<const char*> names) {
    const auto grid = oris::test::samples() / "grid";
    std::vector<ClipSpec> clips;
    for (const char* c : names)
        clips.push_back({grid / (std::string(c) + ".mpg"), grid / (std::string(c) + ".align"), std::nullopt, "s1"});
    return clips;
}

// Resynthesis on two jobs, the MakeHuman starter library as the base and the filler.
ResynthOptions makehuman_options() {
    ResynthOptions o;
    o.corpus.jobs = 2;
    const auto starter = oris::test::samples() / "makehuman" / "starter_library.json";
    o.corpus.build.base = BaseLibrary{library::read_library(starter), starter.string()};
    o.corpus.build.fill_uncovered = true;
    return o;
}

TEST(EvalCorpus, WithinTalkerTheBuiltLibraryIsAheadOfTheStarter) {
    const auto clips =
        s1_clips({"s1_bbas3a", "s1_bgah3a", "s1_bwig2p", "s1_lrak7s", "s1_lwwf7s", "s1_pbwx1s", "s1_swav1a"});
    auto o = makehuman_options();
    const auto r = evaluate_resynthesis(test::rigged("makehuman"), clips, o);
    ASSERT_EQ(r.clips.size(), clips.size());
    for (const auto& c : r.clips) {
        EXPECT_EQ(c.status, "used") << c.clip;
        ASSERT_TRUE(c.built.openness_r && c.starter.openness_r) << c.clip;
        EXPECT_GE(*c.built.openness_r_lag, *c.built.openness_r) << "lag 0 is among the lags tried";
        std::printf("[ resynth ] %s built %.2f starter %.2f\n", c.clip.c_str(), *c.built.openness_r, *c.starter.openness_r);
    }
    ASSERT_TRUE(r.mean_built.openness_r && r.mean_starter.openness_r);
    std::printf("[ resynth ] mean openness r: built %.2f, starter %.2f\n", *r.mean_built.openness_r,
                *r.mean_starter.openness_r);
    EXPECT_GT(*r.mean_built.openness_r, *r.mean_starter.openness_r);
}

// --speech-only: the pauses are left out of the comparison. GRID's 3-s clips start and end in
// silence ("sil" in their .align: s1_bbas3a speaks from 0.98 s to 2.26 s), so fewer frames are
// compared: 30-35 of 75 on these three.
TEST(EvalCorpus, SpeechOnlyAndLibraryFrom) {
    const auto clips = s1_clips({"s1_bbas3a", "s1_bgah3a", "s1_bwig2p"});
    auto o = makehuman_options();
    const auto face = test::rigged("makehuman");
    const auto all = evaluate_resynthesis(face, clips, o);
    o.speech_only = true;
    const auto speech = evaluate_resynthesis(face, clips, o);
    ASSERT_EQ(all.clips.size(), speech.clips.size());
    for (std::size_t i = 0; i < all.clips.size(); ++i) {
        const auto &a = all.clips[i], &s = speech.clips[i];
        // the phones the plots draw under the series (the series are checked below)
        for (const auto* c : {&a, &s}) EXPECT_FALSE(c->phones.empty()) << c->clip;
        EXPECT_LT(s.frames, a.frames) << a.clip;
        EXPECT_GT(3 * s.frames, a.frames) << a.clip;
        ASSERT_TRUE(s.built.openness_r) << a.clip;
        EXPECT_NE(*s.built.openness_r, *a.built.openness_r) << a.clip;
        // The series are what the scores correlate: one entry a compared frame, and Pearson r of
        // them is the clip's r, for both libraries.
        for (const auto* c : {&a, &s}) {
            const auto& sr = c->series;
            const auto n = static_cast<std::size_t>(c->frames);
            ASSERT_EQ(sr.frame.size(), n) << c->clip;
            ASSERT_EQ(sr.time_s.size(), n);
            ASSERT_EQ(sr.phone.size(), n);
            ASSERT_EQ(sr.pause.size(), n);
            ASSERT_EQ(sr.real_openness_mm.size(), n);
            ASSERT_EQ(sr.built_openness_mm.size(), n);
            ASSERT_EQ(sr.starter_openness_mm.size(), n);
            EXPECT_TRUE(std::is_sorted(sr.frame.begin(), sr.frame.end()));
            EXPECT_TRUE(std::is_sorted(sr.time_s.begin(), sr.time_s.end()));
            EXPECT_EQ(pearson(sr.real_openness_mm, sr.built_openness_mm), c->built.openness_r) << c->clip;
            EXPECT_EQ(pearson(sr.real_openness_mm, sr.starter_openness_mm), c->starter.openness_r) << c->clip;
        }
        // GRID's clips start and end in silence: all frames include pauses at both ends, the
        // speech's frames start and end inside a phone that is not a pause.
        EXPECT_TRUE(a.series.pause.front() && a.series.pause.back()) << a.clip;
        EXPECT_FALSE(s.series.pause.front() || s.series.pause.back()) << a.clip;
        std::size_t first_speech = 0;
        while (first_speech < a.series.pause.size() && a.series.pause[first_speech]) ++first_speech;
        ASSERT_LT(first_speech, a.series.frame.size()) << a.clip;
        EXPECT_EQ(s.series.frame.front(), a.series.frame[first_speech]) << a.clip;
    }
    // --library-from own: each clip's library from its own key postures alone (the diagnostic):
    // another library than leave-one-out's, the same starter beside it.
    o.speech_only = false;
    o.library = ResynthLibrary::Own;
    const auto own = evaluate_resynthesis(face, clips, o);
    ASSERT_EQ(own.clips.size(), all.clips.size());
    for (std::size_t i = 0; i < all.clips.size(); ++i) {
        ASSERT_TRUE(own.clips[i].built.openness_r && all.clips[i].built.openness_r);
        EXPECT_NE(*own.clips[i].built.openness_r, *all.clips[i].built.openness_r) << all.clips[i].clip;
        EXPECT_EQ(*own.clips[i].starter.openness_r, *all.clips[i].starter.openness_r) << all.clips[i].clip;
    }
    EXPECT_EQ(parse_resynth_library("own"), ResynthLibrary::Own);
    EXPECT_EQ(parse_resynth_library("others"), ResynthLibrary::Others);
    EXPECT_EQ(parse_resynth_library("all"), ResynthLibrary::All);
    EXPECT_THROW(parse_resynth_library("mine"), oris::InvalidInput);
}

TEST(EvalCorpus, NearestCentroidSkipsEmptyClassesAndScalesBySpread) {
    const std::vector<std::vector<double>> c{{0.0, 0.0}, {}, {1.0, 10.0}};
    EXPECT_EQ(nearest_centroid(c, {1.0, 1.0}, {0.6, 4.0}), 0);
    EXPECT_EQ(nearest_centroid(c, {1.0, 100.0}, {0.6, 4.0}), 2) << "the second feature is worth little";
    EXPECT_EQ(nearest_centroid({{}, {}}, {1.0}, {0.0}), -1);
}

// The identification test on three s1 clips (geometry only, to stay quick; `ctest -L eval` runs
// the whole test with the cavity): the report is self-consistent, i.e. every answer is the
// nearest of the reported centroids to the reported features, the rates are the answers' shares,
// and a stimulus is "observed" exactly when the clips hold key postures of its viseme.
TEST(EvalCorpus, IdentificationReportRoundTrips) {
    const auto clips = s1_clips({"s1_bbas3a", "s1_bgah3a", "s1_bwig2p"});
    const auto face = test::rigged("makehuman");
    const auto o = makehuman_options();
    const auto built = build_from_clips(face, clips, o.corpus);
    IdentifyOptions io;
    io.appearance = false;
    const auto r = evaluate_identification(face, built.report.library, built, io);
    constexpr std::size_t kClasses = 8;
    ASSERT_EQ(r.classes.size(), kClasses);
    ASSERT_EQ(r.features.size(), 3u);
    ASSERT_EQ(r.centroids.size(), kClasses);
    EXPECT_EQ(r.classes[0], "m p b");
    int samples = 0;
    for (std::size_t k = 0; k < kClasses; ++k) {
        EXPECT_EQ(r.centroids[k].empty(), r.real_samples[k] == 0) << r.classes[k];
        samples += r.real_samples[k];
    }
    EXPECT_EQ(static_cast<std::size_t>(samples), r.real.size());
    std::set<std::string> observed_labels;
    for (const auto& s : r.real) {
        observed_labels.insert(s.label);
        ASSERT_EQ(s.features.size(), r.features.size());
        EXPECT_EQ(s.features[1], s.dims[LipDim::Openness].value_or(-1.0)) << "the features are the track's";
    }
    ASSERT_EQ(r.answers.size(), 16u) << "the 16 visemes of Table 2";
    std::vector<int> presented(kClasses, 0), hits(kClasses, 0);
    for (const auto& a : r.answers) {
        EXPECT_EQ(a.answered, nearest_centroid(r.centroids, r.spread, a.features)) << a.code;
        EXPECT_EQ(a.observed, observed_labels.count(a.code) > 0) << a.code;
        ++presented[static_cast<std::size_t>(a.presented)];
        hits[static_cast<std::size_t>(a.presented)] += a.answered == a.presented ? 1 : 0;
    }
    double mean = 0;
    for (std::size_t k = 0; k < kClasses; ++k) {
        EXPECT_EQ(presented[k], r.stimuli[k]);
        EXPECT_NEAR(r.correct[k], static_cast<double>(hits[k]) / presented[k], kExact) << r.classes[k];
        double row = 0;
        for (double v : r.rates[k]) row += v;
        EXPECT_NEAR(row, 1.0, kExact) << r.classes[k];
        mean += r.correct[k] / kClasses;
    }
    EXPECT_NEAR(r.mean_correct, mean, kExact);
    // /m/ is in no GRID sentence: its stimulus is a filled entry, never an observation.
    const auto m = std::find_if(r.answers.begin(), r.answers.end(), [](const auto& a) { return a.code == "m"; });
    ASSERT_NE(m, r.answers.end());
    EXPECT_FALSE(m->observed);
    // Every class's centroid, presented as a stimulus, is answered as its own class.
    for (std::size_t k = 0; k < kClasses; ++k)
        if (!r.centroids[k].empty()) {
            EXPECT_EQ(nearest_centroid(r.centroids, r.spread, r.centroids[k]), static_cast<int>(k)) << r.classes[k];
        }
    std::printf("[ identify ] 3 clips, geometry: mean %.0f %%, observed stimuli %.0f %%\n", 100 * r.mean_correct,
                100 * r.mean_correct_observed);
}

}  // namespace
}  // namespace oris::author
