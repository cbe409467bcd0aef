#include "library/facs_check.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "library/eyes.h"
#include "library/starter.h"
#include "support/faces.h"

namespace oris::library {
namespace {

class Facs : public ::testing::TestWithParam<std::string> {
protected:
    const test::Face& face() const { return test::face(GetParam()); }
};

// Every starter emotion, as generated and as bundled, moves brows, eyes, cheeks and mouth with
// the signs of its FACS prototype, each visibly.
TEST_P(Facs, EveryStarterEmotionHasItsPrototypesSigns) {
    const auto& f = face();
    for (const auto& lib : {starter_library(*f.deformer),
                            read_library(test::samples() / GetParam() / "starter_library.json")}) {
        const auto checks = check_emotions(lib, *f.deformer);
        ASSERT_EQ(checks.size(), static_cast<std::size_t>(kEmotionCount));
        for (const auto& c : checks) {
            EXPECT_TRUE(c.pass) << GetParam() << " " << kEmotionNames[c.emotion] << ": " << c.failures();
            EXPECT_GE(c.criteria.size(), 5u);
        }
    }
}

// The check tells the emotions apart: each emotion's pose fails every other prototype's check.
TEST_P(Facs, OtherEmotionsFailAPrototypesCheck) {
    const auto& f = face();
    const auto lib = starter_library(*f.deformer);
    const auto setup = face_motion_setup(f.rig(), f.mesh().positions);
    const auto lids = rig::make_eyelids(f.rig(), f.mesh().positions);
    for (int posed = 0; posed < kEmotionCount; ++posed) {
        const auto m = measure_face_motion(f.rig(), setup, pose_emotion(lib, posed, *f.deformer, lids), f.mesh().positions);
        for (int checked = 0; checked < kEmotionCount; ++checked) {
            if (checked == posed) continue;
            EXPECT_FALSE(check_facs(checked, m, f.rig().face_scale_mm).pass)
                << GetParam() << ": " << kEmotionNames[posed] << " passes the check of " << kEmotionNames[checked];
        }
    }
    // and the rest face passes none
    const auto still = measure_face_motion(f.rig(), setup, f.mesh().positions, f.mesh().positions);
    for (int e = 0; e < kEmotionCount; ++e) EXPECT_FALSE(check_facs(e, still, f.rig().face_scale_mm).pass);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, Facs, ::testing::ValuesIn(test::rig_face_names()),
                         [](const auto& p) { return p.param; });

// The measurement reads real faces the FACS way: the ICT Face Model's light-stage scans of single
// actions (samples/ict/shapes) show the sign each action unit has in FACS.
TEST(FacsScans, TheMotionOfIctScansHasTheirActionUnitsSigns) {
    const auto& f = test::face("ict");
    const double s = f.rig().face_scale_mm, visible = kFacsVisibleFraction * s;
    const auto setup = face_motion_setup(f.rig(), f.mesh().positions);
    auto scan = [&](const char* name) {
        const auto m = rig::apply_lip_cut(
            rig::read_mesh(test::samples() / "ict" / "shapes" / (std::string(name) + ".obj.gz"), rig::parse_unit("cm")),
            f.rig());
        return measure_face_motion(f.rig(), setup, m.positions, f.mesh().positions);
    };
    constexpr int kLeft = 1;
    const auto smile = scan("mouthSmile_L");  // AU 12: corner up and out, cheek up, eye narrowed
    EXPECT_GE(smile.corner_raise[kLeft], visible);
    EXPECT_GE(smile.corner_out[kLeft], visible);
    EXPECT_GE(smile.cheek_raise[kLeft], kFacsCheekFraction * s);
    EXPECT_LE(smile.eye_aperture[kLeft], -kFacsStillFraction * s);
    const auto inner_up = scan("browInnerUp_L");  // AU 1
    EXPECT_GE(inner_up.brow_inner_raise[kLeft], visible);
    EXPECT_GT(inner_up.brow_inner_raise[kLeft], inner_up.brow_outer_raise[kLeft]);
    const auto outer_up = scan("browOuterUp_L");  // AU 2
    EXPECT_GE(outer_up.brow_outer_raise[kLeft], visible);
    const auto down = scan("browDown_L");  // AU 4: down and together
    EXPECT_LE(down.brow_inner_raise[kLeft], -visible + kFacsStillFraction * s);
    EXPECT_LE(down.brow_gap, -visible);
    const auto frown = scan("mouthFrown_L");  // AU 15
    EXPECT_LE(frown.corner_raise[kLeft], -visible);
    const auto stretch = scan("mouthStretch_L");  // AU 20
    EXPECT_GE(stretch.corner_out[kLeft], visible);
    const auto jaw = scan("jawOpen");  // AU 26
    EXPECT_GE(jaw.openness, kFacsJawOpenFraction * s);
    EXPECT_GE(jaw.chin_drop, visible);
    const auto press = scan("mouthPress_L");  // AU 24: the lips pressed, not parted
    EXPECT_LE(press.openness, kFacsStillFraction * s);
    EXPECT_LE(press.outer_height, kFacsStillFraction * s);
}

}  // namespace
}  // namespace oris::library
