// Every actuator fitted to lip, brow and nose dimensions (fit/fit_shape.h): poses the rig makes
// itself fit back, the brows are measured as defined (docs/model.md 0.3), bad input is refused.

#include <gtest/gtest.h>

#include "fit/fit_shape.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::fit {
namespace {

using oris::test::face;

// The solver's landmark model and the posed mesh agree closely; a rig's own pose fits back to
// within this on every dimension (mm). Not 0: the regulariser's bias where muscles move the seven
// brow dimensions nearly alike (on MediaPipe frontalis outer 0.6 comes back as 0.56 with a little
// frontalis middle and corrugator, 0.052 mm off, since the calibrated brow gains of issue 11).
constexpr double kOwnPoseMm = 0.1;
constexpr double kExactMm = 1e-9;

class FitShapeTest : public ::testing::TestWithParam<std::string> {};

Activations with(std::initializer_list<std::pair<const char*, double>> list) {
    Activations a;
    for (const auto& [n, c] : list) a[find_actuator(n)->value] = c;
    return a;
}

TEST_P(FitShapeTest, TheRestFaceMeasuresZeroOnEveryBrowDimension) {
    const auto& f = face(GetParam());
    const auto b = rig::measure_brows(f.rig(), f.mesh().positions, f.mesh().positions);
    for (const auto& v : b.mm) {
        ASSERT_TRUE(v.has_value());
        EXPECT_NEAR(*v, 0.0, kExactMm);
    }
}

TEST_P(FitShapeTest, FrontalisRaisesItsBrowAndCorrugatorDrawsTheBrowsTogether) {
    const auto& f = face(GetParam());
    const auto up = measure_shape(*f.deformer, with({{"frontalis_inner_l", 1.0}}));
    EXPECT_GT(*up.brows[BrowDim::InnerRaiseL], 0.5);
    EXPECT_GT(*up.brows[BrowDim::InnerRaiseL], std::abs(*up.brows[BrowDim::InnerRaiseR]));
    const auto down = measure_shape(*f.deformer, with({{"corrugator_l", 1.0}, {"corrugator_r", 1.0}}));
    EXPECT_GT(*down.brows[BrowDim::Squeeze], 0.0);
    const auto sneer = measure_shape(*f.deformer, with({{"levator_labii_alaeque_nasi_r", 1.0}}));
    EXPECT_GT(*sneer.brows[BrowDim::NoseRaiseR], *sneer.brows[BrowDim::NoseRaiseL]);
}

TEST_P(FitShapeTest, PosesTheRigMakesItselfFitBack) {
    const auto& f = face(GetParam());
    for (const auto& pose : {with({{"jaw", 0.5}, {"orbicularis_oris", 0.3}}),
                             with({{"zygomatic_major_l", 0.8}, {"frontalis_outer_r", 0.6}}),
                             with({{"corrugator_l", 0.7}, {"corrugator_r", 0.7}, {"levator_labii_alaeque_nasi_l", 0.5}})}) {
        const ShapeTarget target = measure_shape(*f.deformer, pose);
        Activations a;
        const auto r = fit_shape(*f.deformer, target, ShapeFitOptions{}, a);
        ASSERT_TRUE(r.usable) << r.message;
        EXPECT_LT(r.max_residual_mm(), kOwnPoseMm) << GetParam();
        EXPECT_GT(r.max_rest_residual_mm(), r.max_residual_mm());
        for (int i = 0; i < kActuatorCount; ++i) {
            EXPECT_GE(a[i], f.rig().clamp(i)[0]);
            EXPECT_LE(a[i], f.rig().clamp(i)[1]);
        }
    }
}

TEST_P(FitShapeTest, OnlyTheObservedDimensionsAreFittedAndReported) {
    const auto& f = face(GetParam());
    ShapeTarget t;
    t.brows[BrowDim::InnerRaiseR] = 2.0;
    Activations a;
    const auto r = fit_shape(*f.deformer, t, ShapeFitOptions{}, a);
    ASSERT_TRUE(r.usable);
    EXPECT_NEAR(*r.rest_residual.brows[BrowDim::InnerRaiseR], -2.0, kExactMm);
    int given = 0;
    for (const auto& v : r.residual.lips.mm) given += v.has_value();
    for (const auto& v : r.residual.brows.mm) given += v.has_value();
    EXPECT_EQ(given, 1);
    EXPECT_LT(r.max_residual_mm(), 2.0);
}

TEST(FitShape, RefusesAnEmptyOrNonFiniteTargetAndBadOptions) {
    const auto& f = face("mediapipe");
    Activations a;
    EXPECT_THROW((void)fit_shape(*f.deformer, ShapeTarget{}, ShapeFitOptions{}, a), InvalidInput);
    ShapeTarget t;
    t.lips[LipDim::Width] = std::nan("");
    EXPECT_THROW((void)fit_shape(*f.deformer, t, ShapeFitOptions{}, a), InvalidInput);
    t.lips[LipDim::Width] = 50;
    ShapeFitOptions o;
    o.regulariser = -1;
    EXPECT_THROW((void)fit_shape(*f.deformer, t, o, a), InvalidInput);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, FitShapeTest, ::testing::Values("mediapipe", "makehuman", "ict"));

}  // namespace
}  // namespace oris::fit
