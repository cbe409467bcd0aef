// Properties of the deformation on both bundled faces (docs/model.md 2-5).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "rig/deform.h"
#include "rig/measure.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

using test::face;

constexpr double kExactTol = 1e-12;         // pure arithmetic on mm coordinates
constexpr double kSumTol = 1e-9;            // sums of up to 26 displacements in a different order
constexpr double kMirrorTolMm = 0.25;       // meshes and landmarks are symmetric to ~0.01 mm; the
                                            // lip-line labels and snapping add a little
constexpr double kVisibleMm = 1.0;          // Table 1: at least 1 mm at full contraction
constexpr double kJacobianStep = 1e-4;      // central difference step in contraction units
constexpr double kMidlineNarrowingMm = 0.2; // midline landmarks sit within ~0.1 mm of x = 0

class DeformTest : public ::testing::TestWithParam<std::string> {
protected:
    const test::Face& f() const { return face(GetParam()); }
    const Deformer& d() const { return *f().deformer; }
    LipDimensions dims(const Activations& a) const {
        return measure_lips(f().rig(), d().pose(a), f().mesh().positions);
    }
    double dim(const Activations& a, LipDim k) const { return *dims(a)[k]; }
};

Activations single(int id, double c) {
    Activations a;
    a[id] = c;
    return a;
}

TEST_P(DeformTest, ZeroContractionGivesTheRestMeshExactly) {
    const auto posed = d().pose(Activations{});
    ASSERT_EQ(posed.size(), f().mesh().positions.size());
    for (std::size_t v = 0; v < posed.size(); ++v) ASSERT_EQ(posed[v], f().mesh().positions[v]) << "vertex " << v;
}

TEST_P(DeformTest, EachLinearMuscleMovesItsInsertionRegionMostAndNothingOutsideItsZone) {
    const auto& rest = f().mesh().positions;
    for (int id = kFirstLinearId; id < kActuatorCount; ++id) {
        const auto& m = f().rig().linear[static_cast<std::size_t>(id - kFirstLinearId)];
        SCOPED_TRACE(m.name);
        const auto& B = d().basis(id);
        ASSERT_FALSE(B.vertex.empty()) << "muscle moves nothing";
        const double omega = m.zone_deg * std::numbers::pi / 180;
        std::size_t best = 0;
        for (std::size_t k = 0; k < B.vertex.size(); ++k) {
            const glm::dvec3 p = rest[static_cast<std::size_t>(B.vertex[k])];
            const glm::dvec3 b = p - m.attachment;
            const double D = glm::length(b);
            const double alpha = std::acos(std::clamp(glm::dot(b, m.insertion - m.attachment) /
                                                      (D * glm::length(m.insertion - m.attachment)), -1.0, 1.0));
            ASSERT_LT(alpha, omega) << "vertex " << B.vertex[k] << " outside the zone moved";
            ASSERT_LT(D, m.falloff_finish_mm) << "vertex " << B.vertex[k] << " beyond Rf moved";
            if (glm::length(B.displacement[k]) > glm::length(B.displacement[best])) best = k;
        }
        // The largest displacement lies in the insertion region: at about the insertion's
        // distance from the attachment (R peaks at Rs), within 40 % allowing for mesh spacing.
        const glm::dvec3 peak = rest[static_cast<std::size_t>(B.vertex[best])];
        EXPECT_NEAR(glm::length(peak - m.attachment), m.falloff_start_mm, 0.4 * m.falloff_start_mm)
            << "peak at vertex " << B.vertex[best];
        // Displacement points toward the attachment.
        EXPECT_GT(glm::dot(B.displacement[best], m.attachment - peak), 0.0);
    }
}

TEST_P(DeformTest, ZoneEdgeGetsZeroDisplacement) {
    const auto& fr = f().rig().frame;
    for (const auto& m : f().rig().linear) {
        SCOPED_TRACE(m.name);
        const glm::dvec3 axis = glm::normalize(m.insertion - m.attachment);
        const glm::dvec3 ortho = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0)
                                                                                           : glm::dvec3(0, 1, 0)));
        const double omega = m.zone_deg * std::numbers::pi / 180;
        // On the cone's edge, at the insertion's distance.
        const glm::dvec3 edge = m.attachment + m.falloff_start_mm * (std::cos(omega) * axis + std::sin(omega) * ortho);
        EXPECT_NEAR(glm::length(linear_muscle_displacement(m, edge, 0.5, true, fr)), 0.0, kExactTol);
        // On the axis at Rf, and at the attachment itself.
        EXPECT_NEAR(glm::length(linear_muscle_displacement(m, m.attachment + m.falloff_finish_mm * axis, 0.5, true, fr)),
                    0.0, kExactTol);
        EXPECT_NEAR(glm::length(linear_muscle_displacement(m, m.attachment + 1e-9 * axis, 0.5, true, fr)), 0.0, 1e-8);
        // On the axis at the insertion: exactly the gain (both-sided weight 1 / 0.5 for one lip).
        const double g = m.lip_side == LipSide::Both ? 1.0 : 0.5;
        EXPECT_NEAR(glm::length(linear_muscle_displacement(m, m.insertion, 0.5, true, fr)), g * m.gain_mm, 1e-9);
        // The skin mask stops everything.
        EXPECT_EQ(linear_muscle_displacement(m, m.insertion, 0.5, false, fr), glm::dvec3(0.0));
    }
}

TEST_P(DeformTest, UpperLipMusclesNeverMoveLowerLipVerticesAndTheReverse) {
    const auto& lower = f().rig().labels.lower;
    int checked_upper = 0, checked_lower = 0;
    for (int id = kFirstLinearId; id < kActuatorCount; ++id) {
        const auto& m = f().rig().linear[static_cast<std::size_t>(id - kFirstLinearId)];
        if (m.lip_side == LipSide::Both) continue;
        SCOPED_TRACE(m.name);
        const auto& B = d().basis(id);
        for (std::size_t k = 0; k < B.vertex.size(); ++k) {
            const double l = lower[static_cast<std::size_t>(B.vertex[k])];
            if (m.lip_side == LipSide::Upper) { ASSERT_LT(l, 1.0) << "lower vertex " << B.vertex[k] << " moved"; }
            if (m.lip_side == LipSide::Lower) { ASSERT_GT(l, 0.0) << "upper vertex " << B.vertex[k] << " moved"; }
        }
        (m.lip_side == LipSide::Upper ? checked_upper : checked_lower)++;
    }
    EXPECT_GT(checked_upper, 0);
    EXPECT_GT(checked_lower, 0);
    // The lip-line vertices themselves are labelled hard (only the corner neighbourhood ramps).
    const auto& r = f().rig();
    const double corner_r = 0.05 * r.face_scale_mm;
    for (int v : r.lip_line_upper) {
        const auto& p = f().mesh().positions[static_cast<std::size_t>(v)];
        const double dc = std::min(glm::length(p - f().mesh().positions[static_cast<std::size_t>(r.lip_line_upper.front())]),
                                   glm::length(p - f().mesh().positions[static_cast<std::size_t>(r.lip_line_upper.back())]));
        if (dc >= corner_r) { EXPECT_EQ(lower[static_cast<std::size_t>(v)], 0.0) << "upper arc vertex " << v; }
    }
    for (int v : r.lip_line_lower) {
        const auto& p = f().mesh().positions[static_cast<std::size_t>(v)];
        const double dc = std::min(glm::length(p - f().mesh().positions[static_cast<std::size_t>(r.lip_line_lower.front())]),
                                   glm::length(p - f().mesh().positions[static_cast<std::size_t>(r.lip_line_lower.back())]));
        if (dc >= corner_r) { EXPECT_EQ(lower[static_cast<std::size_t>(v)], 1.0) << "lower arc vertex " << v; }
    }
    // A lower-lip muscle at full contraction leaves the upper lip's landmarks where they were.
    const auto posed = d().pose(single(4, 1.0));  // depressor_labii_l
    for (int p : {50, 51, 52, 61, 62, 63}) {
        const auto v = static_cast<std::size_t>(r.landmarks[p]);
        EXPECT_EQ(posed[v], f().mesh().positions[v]) << "landmark " << p;
    }
}

TEST_P(DeformTest, OrbicularisOrisNarrowsAndProtrudesWithoutCollapsingTheCentre) {
    const Activations none;
    const auto rest = dims(none);
    for (double c : {0.25, 0.5, 0.75, 1.0}) {
        const auto d1 = dims(single(kOrbicularisOrisId, c));
        EXPECT_LT(*d1[LipDim::Width], *rest[LipDim::Width] - 0.5 * c) << "c=" << c;
        EXPECT_GT(*d1[LipDim::Protrusion], 0.5 * c) << "c=" << c;
    }
    // Shield: the middle of both lips is not drawn in-plane toward the centre, so the midline
    // points keep their height (openness and outer height unchanged to within 1 %).
    const auto full = dims(single(kOrbicularisOrisId, 1.0));
    EXPECT_NEAR(*full[LipDim::Openness], *rest[LipDim::Openness], 0.01 * f().rig().face_scale_mm);
    EXPECT_NEAR(*full[LipDim::OuterHeight], *rest[LipDim::OuterHeight], 0.01 * f().rig().face_scale_mm);
    // No vertex crosses the centre in the face plane.
    const auto& oo = f().rig().orbicularis;
    const auto& fr = f().rig().frame;
    const auto posed = d().pose(single(kOrbicularisOrisId, 1.0));
    for (std::size_t v = 0; v < posed.size(); ++v) {
        const glm::dvec3 a = f().mesh().positions[v] - oo.centre, b = posed[v] - oo.centre;
        ASSERT_GE(glm::dot(a, fr.x) * glm::dot(b, fr.x), -kExactTol) << "vertex " << v << " crossed in x";
    }
}

TEST_P(DeformTest, JawOpensMonotonicallyAndDropsTheLowerLipCentreMost) {
    double prev = dim(Activations{}, LipDim::Openness);
    for (int i = 1; i <= 10; ++i) {
        const double now = dim(single(kJawId, 0.1 * i), LipDim::Openness);
        EXPECT_GT(now, prev + 0.1) << "jaw=" << 0.1 * i;
        prev = now;
    }
    // Among the face's front vertices, the largest downward motion is at the lower-lip centre.
    const auto& r = f().rig();
    const auto posed = d().pose(single(kJawId, 1.0));
    const auto& rest = f().mesh().positions;
    const auto v57 = static_cast<std::size_t>(r.landmarks[57]);
    const double drop57 = -glm::dot(posed[v57] - rest[v57], r.frame.y);
    EXPECT_GT(drop57, 5.0);
    for (std::size_t v = 0; v < rest.size(); ++v) {
        if (r.labels.region[v] == 2) continue;  // interior (teeth, tongue, cavity) is not skin
        const double drop = -glm::dot(posed[v] - rest[v], r.frame.y);
        const double dist = glm::length(rest[v] - rest[v57]);
        if (dist > 0.15 * r.face_scale_mm) { ASSERT_LE(drop, drop57 * 1.02) << "vertex " << v << " drops more"; }
    }
    // The upper face does not move; the upper-lip midline only follows the narrowing, which is
    // along x and vanishes at the midline (docs/model.md 4).
    for (int p : {36, 39, 42, 45, 27, 30})
        EXPECT_EQ(posed[static_cast<std::size_t>(r.landmarks[p])], rest[static_cast<std::size_t>(r.landmarks[p])]) << p;
    for (int p : {51, 62}) {
        const auto v = static_cast<std::size_t>(r.landmarks[p]);
        EXPECT_NEAR(glm::dot(posed[v] - rest[v], r.frame.y), 0.0, kExactTol) << p;
        EXPECT_NEAR(glm::dot(posed[v] - rest[v], r.frame.z), 0.0, kExactTol) << p;
        EXPECT_LT(glm::length(posed[v] - rest[v]), kMidlineNarrowingMm) << p;
    }
}

TEST_P(DeformTest, JawNarrowsTheMouthAndLowersItsCornersMonotonically) {
    // docs/model.md 4: the corners ride down with the jaw (corner weight kappa) and are drawn
    // toward the midline by the narrowing field; both grow with the contraction.
    const auto& jaw = f().rig().jaw;
    double w_prev = dim(Activations{}, LipDim::Width), cl_prev = 0, cr_prev = 0;
    for (int i = 1; i <= 10; ++i) {
        const auto d1 = dims(single(kJawId, 0.1 * i));
        SCOPED_TRACE("jaw=" + std::to_string(0.1 * i));
        if (jaw.narrowing_mm > 0) {
            EXPECT_LT(*d1[LipDim::Width], w_prev);
        }
        EXPECT_LT(*d1[LipDim::CornerRaiseL], cl_prev);
        EXPECT_LT(*d1[LipDim::CornerRaiseR], cr_prev);
        w_prev = *d1[LipDim::Width];
        cl_prev = *d1[LipDim::CornerRaiseL];
        cr_prev = *d1[LipDim::CornerRaiseR];
    }
    if (jaw.narrowing_mm > 0) {
        const double narrowed = dim(Activations{}, LipDim::Width) - dim(single(kJawId, 1.0), LipDim::Width);
        EXPECT_GT(narrowed, jaw.narrowing_mm) << "both corners move in";
    }
    // The narrowing basis moves nothing vertically or in depth, and nothing on the eyes.
    const auto& B = d().basis(kJawId);
    for (std::size_t k = 0; k < B.vertex.size(); ++k) {
        ASSERT_NEAR(glm::dot(B.displacement[k], f().rig().frame.y), 0.0, kExactTol);
        ASSERT_NE(f().rig().labels.region[static_cast<std::size_t>(B.vertex[k])], 3);
    }
}

TEST_P(DeformTest, SphincterNarrowsAndProtrudesMonotonically) {
    double w_prev = dim(Activations{}, LipDim::Width), pr_prev = 0, pu_prev = 0, pl_prev = 0;
    for (int i = 1; i <= 10; ++i) {
        const auto d1 = dims(single(kOrbicularisOrisId, 0.1 * i));
        SCOPED_TRACE("orbicularis_oris=" + std::to_string(0.1 * i));
        EXPECT_LT(*d1[LipDim::Width], w_prev);
        EXPECT_GT(*d1[LipDim::Protrusion], pr_prev);
        EXPECT_GT(*d1[LipDim::ProtrusionUpper], pu_prev);
        EXPECT_GT(*d1[LipDim::ProtrusionLower], pl_prev);
        w_prev = *d1[LipDim::Width];
        pr_prev = *d1[LipDim::Protrusion];
        pu_prev = *d1[LipDim::ProtrusionUpper];
        pl_prev = *d1[LipDim::ProtrusionLower];
    }
    // The weight is largest at the centre: along the frame's z through the centre the forward
    // motion never grows outward (plateau or (1 - rho^2)^2 profile, docs/model.md 3).
    const auto& oo = f().rig().orbicularis;
    double prev = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 20; ++i) {
        const glm::dvec3 p = oo.centre + (0.05 * i * oo.semi_axes.x) * f().rig().frame.x;
        const double fwd = glm::dot(sphincter_displacement(oo, f().rig().frame, p), f().rig().frame.z);
        EXPECT_LE(fwd, prev + kExactTol) << "at " << 0.05 * i << " of the semi-axis";
        prev = fwd;
    }
}

TEST_P(DeformTest, TheProtrusionTiltPushesTheUpperLipFurtherForwardAndEveryPointStillForward) {
    // docs/model.md 3: k_pr * w * (1 + beta * q_y / b). More tilt: the upper lip protrudes more and
    // the lower less; at the largest tilt every point inside the ellipsoid still moves forward, and
    // zero contraction is still the rest mesh.
    double gap_prev = -std::numeric_limits<double>::infinity();
    for (double beta : {-kMaxProtrusionTilt, -0.4, 0.0, 0.4, kMaxProtrusionTilt}) {
        Rig r = f().rig();
        r.orbicularis.protrusion_tilt = beta;
        const Deformer dt(r, f().mesh());
        const auto rest = dt.pose(Activations{});
        for (std::size_t v = 0; v < rest.size(); ++v) ASSERT_EQ(rest[v], f().mesh().positions[v]);
        const auto m = measure_lips(r, dt.pose(single(kOrbicularisOrisId, 1.0)), f().mesh().positions);
        const double gap = *m[LipDim::ProtrusionUpper] - *m[LipDim::ProtrusionLower];
        EXPECT_GT(gap, gap_prev) << "tilt " << beta;
        gap_prev = gap;
        EXPECT_GT(*m[LipDim::ProtrusionUpper], 0.0) << "tilt " << beta;
        EXPECT_GT(*m[LipDim::ProtrusionLower], 0.0) << "tilt " << beta;
        const auto& oo = r.orbicularis;
        for (int i = -9; i <= 9; ++i) {
            const glm::dvec3 p = oo.centre + (0.1 * i * oo.semi_axes.y) * r.frame.y;
            EXPECT_GT(glm::dot(sphincter_displacement(oo, r.frame, p), r.frame.z), 0.0)
                << "tilt " << beta << " at " << 0.1 * i << " of b";
        }
    }
}

TEST_P(DeformTest, MentalisRaisesTheLowerLipAndTheChinMonotonically) {
    // docs/model.md 6.4: the mentalis lifts the lower lip and the chin together (AU 17, the ICT
    // mouthShrugLower scan lifts both 7-8 mm) and leaves the upper lip where it is.
    const int l = find_actuator("mentalis_l")->value, r = find_actuator("mentalis_r")->value;
    const auto& rest = f().mesh().positions;
    const auto chin = static_cast<std::size_t>(f().rig().landmarks[lm68::kChin]);
    double drop_prev = 0, chin_prev = 0;
    for (int i = 1; i <= 10; ++i) {
        Activations a;
        a[l] = a[r] = 0.1 * i;
        const auto posed = d().pose(a);
        const auto m = measure_lips(f().rig(), posed, rest);
        SCOPED_TRACE("mentalis=" + std::to_string(0.1 * i));
        EXPECT_LT(*m[LipDim::LowerDrop], drop_prev);
        const double chin_up = glm::dot(posed[chin] - rest[chin], f().rig().frame.y);
        EXPECT_GT(chin_up, chin_prev);
        EXPECT_NEAR(*m[LipDim::UpperRaise], 0.0, kExactTol);
        drop_prev = *m[LipDim::LowerDrop];
        chin_prev = chin_up;
    }
    EXPECT_LT(drop_prev, -kVisibleMm);
    EXPECT_GT(chin_prev, kVisibleMm);
}

TEST_P(DeformTest, JawAtItsClosingLimitJustClosesTheLips) {
    // Placement gives the jaw a minimum below rest where the inner midline gap closes, so a
    // face modelled with its lips apart can still make /p b m/.
    const double lo = f().rig().jaw.clamp[0];
    EXPECT_LE(lo, 0.0);
    const double rest = dim(Activations{}, LipDim::Openness);
    const double closed = dim(single(kJawId, lo), LipDim::Openness);
    if (rest > 0) {
        EXPECT_LT(lo, 0.0);
        EXPECT_NEAR(closed, 0.0, 1e-6);
    }
    // Between the limit and rest the gap grows monotonically.
    EXPECT_LT(dim(single(kJawId, 0.5 * lo), LipDim::Openness), rest + 1e-12);
    EXPECT_GT(dim(single(kJawId, 0.5 * lo), LipDim::Openness), closed - 1e-12);
}

TEST_P(DeformTest, SummedPoseEqualsSumOfSingleMuscleDisplacements) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto& rest = f().mesh().positions;
    for (int trial = 0; trial < 3; ++trial) {
        Activations all;
        for (int i = 0; i < kActuatorCount; ++i) all[i] = u(rng);
        const auto posed = d().pose(all);
        std::vector<glm::dvec3> sum = rest;
        for (int i = 0; i < kActuatorCount; ++i) {
            const auto p = d().pose(single(i, all[i]));
            for (std::size_t v = 0; v < rest.size(); ++v) sum[v] += p[v] - rest[v];
        }
        for (std::size_t v = 0; v < rest.size(); ++v)
            ASSERT_NEAR(glm::length(posed[v] - sum[v]), 0.0, kSumTol) << "vertex " << v;
    }
}

TEST_P(DeformTest, ContractionsBeyondTheClampGiveTheClampedPose) {
    Activations over, clamped;
    for (int i = 0; i < kActuatorCount; ++i) {
        over[i] = (i % 2 == 0) ? 3.0 : -2.0;
        const auto r = f().rig().clamp(i);
        clamped[i] = (i % 2 == 0) ? r[1] : r[0];
    }
    const auto a = d().pose(over), b = d().pose(clamped);
    for (std::size_t v = 0; v < a.size(); ++v) ASSERT_EQ(a[v], b[v]) << "vertex " << v;
    Activations nan;
    nan[kJawId] = std::nan("");
    for (const auto& p : d().pose(nan)) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
}

TEST_P(DeformTest, MirroredContractionsGiveAMirroredMouth) {
    const auto& r = f().rig();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Activations a, m;
    for (int i = 0; i < kActuatorCount; ++i) a[i] = u(rng);
    for (int i = 0; i < kActuatorCount; ++i) m[mirror_actuator(i)] = a[i];
    const auto pa = d().pose(a), pm = d().pose(m);
    // Mirror plane: through the midline landmarks, normal to the frame's x axis.
    const glm::dvec3 o = f().mesh().positions[static_cast<std::size_t>(r.landmarks[lm68::kNoseTip])];
    auto mirror = [&](glm::dvec3 p) { return p - 2.0 * glm::dot(p - o, r.frame.x) * r.frame.x; };
    for (int p = lm68::kMouthFirst; p <= lm68::kMouthLast; ++p) {
        const auto va = static_cast<std::size_t>(r.landmarks[p]);
        const auto vm = static_cast<std::size_t>(r.landmarks[lm68::kMirror[static_cast<std::size_t>(p)]]);
        EXPECT_LT(glm::length(mirror(pa[va]) - pm[vm]), kMirrorTolMm) << "landmark " << p;
    }
    const auto da = measure_lips(r, pa, f().mesh().positions), dm = measure_lips(r, pm, f().mesh().positions);
    EXPECT_NEAR(*da[LipDim::CornerRaiseR], *dm[LipDim::CornerRaiseL], kMirrorTolMm);
    EXPECT_NEAR(*da[LipDim::Width], *dm[LipDim::Width], kMirrorTolMm);
}

// Table 1 (docs/model.md 6.2): each speech function moves its dimension in the stated direction, by a
// visible amount at full contraction, and its Jacobian at c = 0.5 has that sign.
struct Table1Row {
    int id;
    LipDim dim;
    double sign;
};
const Table1Row kTable1[] = {
    {kOrbicularisOrisId, LipDim::Width, -1},   {kOrbicularisOrisId, LipDim::Protrusion, +1},
    {2, LipDim::Width, +1},                    {3, LipDim::Width, +1},
    {4, LipDim::LowerDrop, +1},                {5, LipDim::LowerDrop, +1},
    {6, LipDim::UpperRaise, +1},               {7, LipDim::UpperRaise, +1},
    {8, LipDim::CornerRaiseL, +1},             {9, LipDim::CornerRaiseR, +1},
    {10, LipDim::CornerRaiseL, -1},            {11, LipDim::CornerRaiseR, -1},
    {kJawId, LipDim::Openness, +1},
};

TEST_P(DeformTest, EveryTable1FunctionMovesItsDimensionVisiblyInTheStatedDirection) {
    const Activations none;
    for (const auto& row : kTable1) {
        SCOPED_TRACE(std::string(kActuatorNames[static_cast<std::size_t>(row.id)]) + " / " +
                     std::string(kLipDimNames[static_cast<std::size_t>(row.dim)]));
        const double hi = f().rig().clamp(row.id)[1];
        const double change = dim(single(row.id, hi), row.dim) - dim(none, row.dim);
        EXPECT_GT(row.sign * change, kVisibleMm) << "change " << change << " mm";
        const double jac = (dim(single(row.id, 0.5 * hi + kJacobianStep), row.dim) -
                            dim(single(row.id, 0.5 * hi - kJacobianStep), row.dim)) / (2 * kJacobianStep);
        EXPECT_GT(row.sign * jac, 0.0) << "dX/dc = " << jac;
    }
}

TEST_P(DeformTest, JawFollowsItsClosedFormJacobian) {
    // docs/model.md 4: dp/dc = theta_max * w * (axis x (R(theta w)(p0 - o))).
    const auto& jaw = f().rig().jaw;
    const double theta = jaw.max_angle_deg * std::numbers::pi / 180;
    const glm::dvec3 k = glm::normalize(jaw.axis);
    for (std::size_t i = 0; i < jaw.weight_vertices.size(); i += 97) {
        const glm::dvec3 p0 = f().mesh().positions[static_cast<std::size_t>(jaw.weight_vertices[i])];
        const double w = jaw.weight_values[i], c = 0.6;
        const glm::dvec3 p = p0 + d().jaw_displacement(p0, w, c);
        const glm::dvec3 analytic = theta * w * glm::cross(k, p - jaw.pivot);
        const glm::dvec3 numeric = (d().jaw_displacement(p0, w, c + 1e-6) - d().jaw_displacement(p0, w, c - 1e-6)) / 2e-6;
        ASSERT_NEAR(glm::length(analytic - numeric), 0.0, 1e-6);
        // and the rotation is rigid: distance to the pivot kept
        ASSERT_NEAR(glm::length(p - jaw.pivot), glm::length(p0 - jaw.pivot), 1e-9);
    }
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, DeformTest, ::testing::ValuesIn(test::rig_face_names()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace oris::rig
