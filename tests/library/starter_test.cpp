#include "library/starter.h"

#include <gtest/gtest.h>

#include "library/lip_checks.h"
#include "rig/measure.h"
#include "support/faces.h"

namespace oris::library {
namespace {

//! measure_lips on the same posed mesh is deterministic: targets are reproduced exactly.
constexpr double kExactTolMm = 1e-9;

class Starter : public ::testing::TestWithParam<std::string> {
protected:
    const test::Face& face() const { return test::face(GetParam()); }
};

TEST_P(Starter, EveryVisemeMovesTheWayItsPhonemeNeeds) {
    const auto& f = face();
    const auto lib = starter_library(*f.deformer);
    const auto rest = rig::measure_lips(f.rig(), f.mesh().positions, f.mesh().positions);
    int checked = 0;
    for (int v = 0; v < kVisemeCount; ++v) {
        const auto posed = f.deformer->pose(lib.visemes[v].contractions);
        const auto mm = rig::measure_lips(f.rig(), posed, f.mesh().positions);
        const auto req = lip_requirement(v);
        const auto c = check_lips(req, mm, rest, f.rig().face_scale_mm);
        EXPECT_TRUE(c.pass) << GetParam() << " " << kVisemeCodes[v] << ": " << c.what;
        checked += req != LipRequirement::None;
    }
    EXPECT_EQ(checked, 16);  // p b m f v w uw uh ow oy ao aa ah ae ay aw
}

TEST_P(Starter, BilabialsCloseOnEveryFace) {
    // Both faces, including the MediaPipe face that rests 5.5 mm open: its jaw's closing range
    // shuts the gap.
    const auto& f = face();
    const auto lib = starter_library(*f.deformer);
    for (auto c : {"p", "b", "m"}) {
        const auto posed = f.deformer->pose(lib.visemes[viseme_index(c)].contractions);
        EXPECT_LT(*rig::measure_lips(f.rig(), posed, f.mesh().positions)[LipDim::Openness],
                  kClosedOpennessMm);
    }
}

TEST_P(Starter, EntriesCarryTheirMeasuredTargetsAndProvenance) {
    const auto& f = face();
    const auto lib = starter_library(*f.deformer);
    EXPECT_EQ(lib.rig_id, f.rig().id);
    EXPECT_EQ(lib.face_scale_mm, f.rig().face_scale_mm);
    for (const auto* group : {&lib.visemes}) {
        for (const auto& e : *group) {
            ASSERT_TRUE(e.target_mm && e.target_normalised && e.provenance);
            EXPECT_EQ(e.provenance->method, "recipe");
            const auto posed = f.deformer->pose(e.contractions);
            const auto m = rig::measure_lips_full(f.rig(), posed, f.mesh().positions);
            for (int d = 0; d < kLipDimCount; ++d) {
                EXPECT_NEAR(*e.target_mm->mm[d], *m.mm.mm[d], kExactTolMm);
                EXPECT_NEAR(*e.target_normalised->mm[d], *m.normalised.mm[d], kExactTolMm);
            }
            // visemes use the speech functions only (docs/model.md 6.2)
            for (int i = kSpeechActuatorCount; i < kActuatorCount; ++i)
                EXPECT_EQ(e.contractions[i], 0.0);
        }
    }
    // rest is silence
    for (int i = 0; i < kActuatorCount; ++i) EXPECT_EQ(lib.visemes[0].contractions[i], 0.0);
}

TEST_P(Starter, EmotionsMoveTheMouthCorners) {
    const auto& f = face();
    const auto lib = starter_library(*f.deformer);
    auto dims = [&](const char* e) {
        return rig::measure_lips(f.rig(),
                                 f.deformer->pose(lib.emotions[emotion_index(e)].contractions),
                                 f.mesh().positions);
    };
    const auto rest = rig::measure_lips(f.rig(), f.mesh().positions, f.mesh().positions);
    const auto happy = dims("happiness"), sad = dims("sadness"), surprise = dims("surprise"),
               contempt = dims("contempt");
    EXPECT_GT(*happy[LipDim::CornerRaiseL], 0);
    EXPECT_GT(*happy[LipDim::CornerRaiseR], 0);
    EXPECT_LT(*sad[LipDim::CornerRaiseL], 0);
    EXPECT_GT(*surprise[LipDim::Openness], *rest[LipDim::Openness]);
    EXPECT_GT(*contempt[LipDim::CornerRaiseL], *contempt[LipDim::CornerRaiseR]);  // one-sided
}

TEST_P(Starter, BundledStarterFileIsTheGeneratedOne) {
    // samples/<face>/starter_library.json comes from `oris library starter`; regenerate it when
    // the recipes change (library/README.md).
    const auto lib = read_library(test::samples() / GetParam() / "starter_library.json");
    const auto made = starter_library(*face().deformer);
    EXPECT_EQ(lib.rig_id, made.rig_id);
    for (int v = 0; v < kVisemeCount; ++v)
        for (int i = 0; i < kActuatorCount; ++i)
            ASSERT_EQ(lib.visemes[v].contractions[i], made.visemes[v].contractions[i])
                << kVisemeCodes[v];
    for (int e = 0; e < kEmotionCount; ++e)
        for (int i = 0; i < kActuatorCount; ++i)
            ASSERT_EQ(lib.emotions[e].contractions[i], made.emotions[e].contractions[i])
                << kEmotionNames[e];
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         Starter,
                         ::testing::ValuesIn(test::face_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::library
