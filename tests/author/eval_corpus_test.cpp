// oris::author resynthesis (author/eval_corpus.h): the correlation helpers on known series, and
// leave-one-clip-out on the bundled clips of GRID talker s1: the built library follows the
// held-out clips' lips better than the starter library.

#include <gtest/gtest.h>

#include <cmath>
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
        EXPECT_LT(s.frames, a.frames) << a.clip;
        EXPECT_GT(3 * s.frames, a.frames) << a.clip;
        ASSERT_TRUE(s.built.openness_r) << a.clip;
        EXPECT_NE(*s.built.openness_r, *a.built.openness_r) << a.clip;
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

}  // namespace
}  // namespace oris::author
