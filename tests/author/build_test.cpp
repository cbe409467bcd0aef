// author::build_library: targets made by posing known contractions are fitted, chosen per code,
// and the rest of the library is left at rest or carried over from a base.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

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

// --fit-neutral (docs/model.md 15.2). A shift smaller than this is no shift (mm).
constexpr double kNoShiftMm = 0.05;

TEST_P(AuthorTest, FitNeutralLeavesTargetsMeasuredFromTheRestAlone) {
    BuildOptions o;
    o.fit_neutral = true;
    const auto b = build_library(rigged(GetParam()), posed_targets(GetParam()), "posed.json", o);
    ASSERT_TRUE(b.neutral);
    for (int i = 0; i < kLipDimCount; ++i)
        if (const auto& x = b.neutral->offset_mm.mm[static_cast<std::size_t>(i)]) {
            EXPECT_LE(std::abs(*x), kNoShiftMm) << kLipDimNames[static_cast<std::size_t>(i)];
        }
    for (const auto& f : b.fitted) EXPECT_LE(f.max_residual_mm, kFitToleranceMm) << f.code;
    EXPECT_FALSE(built(GetParam()).neutral);  // off by default
}

TEST_P(AuthorTest, FitNeutralNeedsThreeVisemes) {
    auto t = posed_targets(GetParam());
    t.targets.resize(2);
    BuildOptions o;
    o.fit_neutral = true;
    const auto b = build_library(rigged(GetParam()), t, "posed.json", o);
    EXPECT_FALSE(b.neutral);
    ASSERT_EQ(b.notes.size(), 1u);
    EXPECT_NE(b.notes[0].find("--fit-neutral needs targets of at least 3 visemes"), std::string::npos);
}

// A talker whose neutral frames hold the closed lips raised (upper-lip levator, mentalis, a
// little smile): every target is then measured from that posture, not from the rest.
TEST_P(AuthorTest, FitNeutralReachesTargetsMeasuredFromAnotherNeutral) {
    const auto& f = oris::test::face(GetParam());
    Activations n0;
    for (const char* m : {"levator_labii_superioris_l", "levator_labii_superioris_r"})
        n0[find_actuator(m)->value] = 0.35;
    for (const char* m : {"mentalis_l", "mentalis_r"}) n0[find_actuator(m)->value] = 0.25;
    for (const char* m : {"zygomatic_major_l", "zygomatic_major_r"}) n0[find_actuator(m)->value] = 0.1;
    const auto rest = rig::measure_lips_full(f.rig(), f.mesh().positions, f.mesh().positions);
    const auto neutral = rig::measure_lips_full(f.rig(), f.deformer->pose(n0), f.mesh().positions);
    auto t = posed_targets(GetParam());
    LipDimensions shift;  // dims(N0) - dims(rest), which the targets lose
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto k = static_cast<std::size_t>(i);
        shift.mm[k] = *neutral.mm.mm[k] - *rest.mm.mm[k];
    }
    const double s = f.rig().face_scale_mm;
    for (auto& target : t.targets)
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (target.mm.mm[k]) *target.mm.mm[k] -= *shift.mm[k];
            if (target.normalised.mm[k]) *target.normalised.mm[k] -= *shift.mm[k] / s;
        }
    const auto at_rest = build_library(rigged(GetParam()), t, "shifted.json", {});
    BuildOptions o;
    o.fit_neutral = true;
    const auto b = build_library(rigged(GetParam()), t, "shifted.json", o);
    ASSERT_TRUE(b.neutral);
    EXPECT_LT(b.worst_residual_mm, at_rest.worst_residual_mm);
    EXPECT_NEAR(b.neutral->worst_before_mm, at_rest.worst_residual_mm, kFitToleranceMm);
    // The posture found raises the upper lip and the lower lip, as N0 does.
    EXPECT_GT(*b.neutral->offset_mm[LipDim::UpperRaise], 0.5 * *shift[LipDim::UpperRaise]);
    EXPECT_LT(*b.neutral->offset_mm[LipDim::LowerDrop], 0.5 * *shift[LipDim::LowerDrop]);
    std::cout << GetParam() << ": worst residual " << at_rest.worst_residual_mm << " -> "
              << b.worst_residual_mm << " mm; upper raise shift " << *shift[LipDim::UpperRaise]
              << " found " << *b.neutral->offset_mm[LipDim::UpperRaise] << ", lower drop "
              << *shift[LipDim::LowerDrop] << " found " << *b.neutral->offset_mm[LipDim::LowerDrop]
              << "\n";
    // Entries carry the shifted targets, so validation checks what was fitted.
    for (const auto& fv : b.fitted) {
        const auto& e = b.library.visemes[static_cast<std::size_t>(library::viseme_index(fv.code))];
        const auto& before = at_rest.library.visemes[static_cast<std::size_t>(library::viseme_index(fv.code))];
        ASSERT_TRUE(e.target_mm && before.target_mm);
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (!before.target_mm->mm[k]) continue;
            EXPECT_NEAR(*e.target_mm->mm[k], *before.target_mm->mm[k] + *b.neutral->offset_mm.mm[k], 1e-9);
        }
    }
    const auto v = validate_library(b.library, rigged(GetParam()), 1.0);
    EXPECT_EQ(v.failed, 0);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         AuthorTest,
                         ::testing::ValuesIn(oris::test::face_names()),
                         face_param_name);

}  // namespace
}  // namespace oris::author::test
