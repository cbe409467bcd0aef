// author::build_library: targets made by posing known contractions are fitted, chosen per code,
// and the rest of the library is left at rest or carried over from a base.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "author/validate.h"
#include "author_support.h"
#include "rig/vocab/errors.h"

namespace oris::author::test {
namespace {


TEST_P(AuthorTest, EveryCoveredVisemeIsFittedWithinTolerance) {
    const auto& b = built(GetParam());
    ASSERT_EQ(b.fitted.size(), covered_codes().size());
    EXPECT_EQ(b.uncovered.size(), library::kVisemeCount - covered_codes().size());
    EXPECT_TRUE(b.unmapped.empty());
    EXPECT_TRUE(b.notes.empty());
    EXPECT_EQ(b.library.rig_id, rigged(GetParam()).rig.id);
    double worst = 0;
    for (const auto& f : b.fitted) {
        EXPECT_EQ(f.code, f.label);
        EXPECT_LE(f.max_residual_mm, kFitToleranceMm) << f.code;
        EXPECT_TRUE(f.out_of_reach.empty()) << f.code;
        worst = std::max(worst, f.max_residual_mm);
        const auto& e = b.library.visemes[static_cast<std::size_t>(library::viseme_index(f.code))];
        ASSERT_TRUE(e.provenance) << f.code;
        EXPECT_EQ(e.provenance->method, "fit");
        EXPECT_EQ(e.provenance->source, "posed " + GetParam());
        EXPECT_TRUE(e.target_mm && e.target_normalised) << f.code;
    }
    EXPECT_EQ(b.worst_residual_mm, worst);
    // In code order.
    EXPECT_TRUE(std::is_sorted(b.fitted.begin(), b.fitted.end(), [](const auto& x, const auto& y) {
        return library::viseme_index(x.code) < library::viseme_index(y.code);
    }));
}

TEST_P(AuthorTest, RoundTripValidatesWithinTolerance) {
    const auto& b = built(GetParam());
    const auto v = validate_library(b.library, rigged(GetParam()), kFitToleranceMm);
    EXPECT_EQ(v.checked, static_cast<int>(covered_codes().size()));
    EXPECT_EQ(v.passed, v.checked);
    EXPECT_EQ(v.failed, 0);
    EXPECT_EQ(v.unchecked, library::kVisemeCount + library::kEmotionCount - v.checked);
    for (const auto& r : v.verdicts)
        if (r.checked) {
            EXPECT_LE(r.worst_mm, kFitToleranceMm) << r.name;
        }
}

TEST_P(AuthorTest, UncoveredVisemesAreAtRestWithoutABase) {
    const auto& b = built(GetParam());
    for (const auto& code : b.uncovered) {
        const auto& e = b.library.visemes[static_cast<std::size_t>(library::viseme_index(code))];
        EXPECT_FALSE(e.target_mm || e.target_normalised || e.provenance) << code;
        for (int i = 0; i < kActuatorCount; ++i) EXPECT_EQ(e.contractions[i], 0) << code;
    }
}

TEST_P(AuthorTest, ABaseFillsTheUncoveredVisemesAndKeepsItsEmotions) {
    library::VisemeLibrary base;
    base.rig_id = "another";
    base.visemes[static_cast<std::size_t>(library::viseme_index("p"))].contractions[1] = 0.4;
    base.emotions[0].contractions[20] = 0.7;
    BuildOptions o;
    o.base = BaseLibrary{base, "base.json"};
    const auto b = build_library(rigged(GetParam()), posed_targets(GetParam()), "posed.json", o);
    EXPECT_EQ(b.library.visemes[static_cast<std::size_t>(library::viseme_index("p"))]
                  .contractions[1],
              0.4);
    EXPECT_EQ(b.library.emotions[0].contractions[20], 0.7);
    ASSERT_EQ(b.notes.size(), 1u);
    EXPECT_NE(b.notes[0].find("base library base.json was made for rig 'another'"),
              std::string::npos);
}

TEST_P(AuthorTest, LabelsOfOneCodeKeepTheBestSampledTargetAndUnknownLabelsAreNoted) {
    auto t = posed_targets(GetParam());
    auto again = t.targets.front();  // same code, more samples, other dimensions
    again.samples = 5;
    again.label = t.targets[1].label;
    t.targets.push_back(again);
    auto unknown = t.targets.front();
    unknown.label = "not-a-phone";
    t.targets.push_back(unknown);
    const auto b = build_library(rigged(GetParam()), t, "posed.json", {});
    ASSERT_EQ(b.unmapped, std::vector<std::string>{"not-a-phone"});
    ASSERT_EQ(b.notes.size(), 2u);
    EXPECT_NE(b.notes[0].find("are both viseme"), std::string::npos);
    EXPECT_NE(b.notes[1].find("'not-a-phone' is not a dectalk phone"), std::string::npos);
    const auto& e =
        b.library.visemes[static_cast<std::size_t>(library::viseme_index(again.label))];
    ASSERT_TRUE(e.provenance);
    EXPECT_EQ(e.provenance->samples, 5);
}

TEST_P(AuthorTest, BadTargetsAreErrorsNamingTheFileAndTarget) {
    auto t = posed_targets(GetParam());
    t.phone_set = "klingon";
    EXPECT_THROW(
        {
            try {
                build_library(rigged(GetParam()), t, "posed.json", {});
            } catch (const InvalidInput& e) {
                EXPECT_EQ(std::string(e.what()).rfind("posed.json: phone_set: ", 0), 0u);
                throw;
            }
        },
        InvalidInput);
    t = posed_targets(GetParam());
    t.targets.front().normalised = LipDimensions{};
    EXPECT_THROW(
        {
            try {
                build_library(rigged(GetParam()), t, "posed.json", {});
            } catch (const InvalidInput& e) {
                EXPECT_NE(std::string(e.what()).find("posed.json: targets." +
                                                     t.targets.front().label +
                                                     ".normalised: no dimension observed"),
                          std::string::npos);
                throw;
            }
        },
        InvalidInput);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         AuthorTest,
                         ::testing::ValuesIn(oris::test::face_names()),
                         face_param_name);

}  // namespace
}  // namespace oris::author::test
