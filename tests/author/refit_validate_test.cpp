// author::refit_library and author::validate_library on libraries built from posed targets.

#include <gtest/gtest.h>

#include <cmath>

#include "author/refit.h"
#include "author/validate.h"
#include "author_support.h"

namespace oris::author::test {
namespace {


TEST_P(AuthorTest, RefittingOntoTheSameRigReproducesTheLipDimensions) {
    const auto& b = built(GetParam());
    const auto& model = fit::test::model(GetParam());
    RefitOptions o;
    o.tolerance_mm = kFitToleranceMm;
    const auto r = refit_library(b.library, "built.json", rigged(GetParam()), o);
    EXPECT_EQ(r.refitted, static_cast<int>(covered_codes().size()));
    EXPECT_EQ(r.carried.size(),
              library::kVisemeCount + library::kEmotionCount - covered_codes().size());
    EXPECT_TRUE(r.out_of_reach.empty());
    EXPECT_EQ(r.tolerance_mm, kFitToleranceMm);
    EXPECT_LE(r.worst_residual_mm, kFitToleranceMm);
    for (const auto& code : covered_codes()) {
        const auto i = static_cast<std::size_t>(library::viseme_index(code));
        const auto before =
            fit::lip_dimensions(model, fit::speech_params(b.library.visemes[i].contractions));
        const auto after =
            fit::lip_dimensions(model, fit::speech_params(r.library.visemes[i].contractions));
        for (int d = 0; d < kLipDimCount; ++d) {
            const auto dim = static_cast<LipDim>(d);
            if (!before[dim]) continue;
            EXPECT_NEAR(*after[dim], *before[dim], kFitToleranceMm) << code << " " << d;
        }
        ASSERT_TRUE(r.library.visemes[i].provenance);
        EXPECT_EQ(r.library.visemes[i].provenance->method, "refit");
        EXPECT_EQ(r.library.visemes[i].provenance->source,
                  "refit of " + rigged(GetParam()).rig.id + " (posed " + GetParam() + ")");
    }
}

TEST_P(AuthorTest, TheDefaultToleranceIsTheRigsBudget) {
    const auto& model = fit::test::model(GetParam());
    const auto r = refit_library(built(GetParam()).library, "built.json", rigged(GetParam()), {});
    EXPECT_EQ(r.tolerance_mm, std::max(1.0, 0.05 * *model.neutral[LipDim::Width]));
}

TEST_P(AuthorTest, AnEntryWhoseContractionsChangedFailsAndComesFirst) {
    auto lib = built(GetParam()).library;
    auto& changed = lib.visemes[static_cast<std::size_t>(library::viseme_index("aa"))];
    changed.contractions[0] += 0.3;  // open the jaw further than the targets say
    const auto v = validate_library(lib, rigged(GetParam()), kFitToleranceMm);
    EXPECT_EQ(v.failed, 1);
    EXPECT_EQ(v.passed, v.checked - 1);
    ASSERT_FALSE(v.verdicts.empty());
    const auto& worst = v.verdicts.front();
    EXPECT_EQ(worst.name, "aa");
    EXPECT_TRUE(worst.checked);
    EXPECT_FALSE(worst.pass);
    EXPECT_GT(worst.worst_mm, kFitToleranceMm);
    EXPECT_EQ(std::abs(*worst.residual[worst.worst_dim]), worst.worst_mm);
    EXPECT_EQ(worst.contractions[0], changed.contractions[0]);
}

TEST_P(AuthorTest, VerdictsAreWorstFirstWithTheUncheckedLast) {
    const auto v = validate_library(built(GetParam()).library, rigged(GetParam()), kFitToleranceMm);
    ASSERT_EQ(v.verdicts.size(),
              static_cast<std::size_t>(library::kVisemeCount + library::kEmotionCount));
    for (std::size_t i = 1; i < v.verdicts.size(); ++i) {
        const auto& a = v.verdicts[i - 1];
        const auto& b = v.verdicts[i];
        EXPECT_TRUE(a.checked || !b.checked) << i;
        if (a.checked && b.checked) {
            EXPECT_GE(a.worst_mm, b.worst_mm) << i;
        }
    }
    for (const auto& r : v.verdicts)
        if (!r.checked) {
            EXPECT_EQ(r.why, "no targets") << r.name;
        }
}

TEST_P(AuthorTest, MillimetreTargetsCountOnlyOnTheirOwnRig) {
    auto lib = built(GetParam()).library;
    for (auto& e : lib.visemes) e.target_normalised.reset();
    EXPECT_EQ(validate_library(lib, rigged(GetParam()), kFitToleranceMm).checked,
              static_cast<int>(covered_codes().size()));
    lib.rig_id = "another";
    const auto v = validate_library(lib, rigged(GetParam()), kFitToleranceMm);
    EXPECT_EQ(v.checked, 0);
    for (const auto& r : v.verdicts)
        if (r.name == "aa") {
            EXPECT_EQ(r.why, "targets in mm for rig 'another' only: no normalised targets");
        }
}

}  // namespace
}  // namespace oris::author::test
