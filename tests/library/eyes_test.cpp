#include "library/eyes.h"

#include <cmath>

#include <gtest/gtest.h>

#include "library/animate.h"
#include "library/tongue.h"
#include "rig/eyelids.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::library {
namespace {

//! Posing is linear and exact: a zero channel leaves the muscles' pose bit for bit.
TEST(Eyelids, ZeroChannelsLeaveTheRestExactly) {
    for (const auto& name : test::rig_face_names()) {
        const auto& f = test::face(name);
        const auto lids = rig::make_eyelids(f.rig(), f.mesh().positions);
        auto posed = f.mesh().positions;
        rig::pose_eyelids(lids, {}, posed);
        EXPECT_EQ(posed, f.mesh().positions) << name;
        for (const auto& b : lids.basis) EXPECT_FALSE(b.vertex.empty()) << name;
    }
}

//! A full blink brings the upper-lid landmarks 37, 38 / 43, 44 down onto the lower lid line (the
//! lids overlap by at most kMaxOverlapMm), and the lower lid does not move.
TEST(Eyelids, ABlinkClosesTheUpperLidOntoTheLowerLid) {
    constexpr double kMaxOverlapMm = 1.5;
    for (const auto& name : test::rig_face_names()) {
        const auto& f = test::face(name);
        const auto& rig = f.rig();
        const auto lids = rig::make_eyelids(rig, f.mesh().positions);
        auto closed = f.mesh().positions;
        rig::pose_eyelids(lids, {1.0, 1.0, 0.0, 0.0}, closed);
        auto y = [&](const std::vector<glm::dvec3>& p, int point) {
            return glm::dot(p[static_cast<std::size_t>(rig.landmarks[point])] - rig.frame.origin, rig.frame.y);
        };
        // upper point -> the lower point under it (iBUG: 37 over 41, 38 over 40, 43 over 47, 44 over 46)
        for (auto [up, low] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}}) {
            const double open = y(f.mesh().positions, up) - y(f.mesh().positions, low);
            EXPECT_GT(open, 0) << name;
            const double gap = y(closed, up) - y(closed, low);
            EXPECT_LT(gap, 0.1 * open) << name << " " << up << " stays " << gap << " mm above " << low;
            EXPECT_GT(gap, -kMaxOverlapMm) << name << " " << up;
            EXPECT_EQ(closed[static_cast<std::size_t>(rig.landmarks[low])],
                      f.mesh().positions[static_cast<std::size_t>(rig.landmarks[low])]);
        }
        // half a blink: half way
        auto half = f.mesh().positions;
        rig::pose_eyelids(lids, {0.5, 0.5, 0.0, 0.0}, half);
        for (int up : {37, 38, 43, 44})
            EXPECT_NEAR(y(half, up) - y(f.mesh().positions, up), 0.5 * (y(closed, up) - y(f.mesh().positions, up)), 1e-9);
    }
}

//! A raised lid (blink < 0, AU 5) takes its inner rim along: every vertex within 0.015 s of an
//! upper-lid landmark 37, 38, 43, 44 (MakeHuman labels its lid's inner rim there as eye) rises
//! with the landmark, within kRimLagFraction of the landmark's rise. Left behind, the rim cut a
//! notch into the raised lid over the top of the iris.
TEST(Eyelids, ARaisedLidTakesItsInnerRimAlong) {
    constexpr double kRimLagFraction = 0.1;
    for (const auto& name : test::rig_face_names()) {
        const auto& f = test::face(name);
        const auto& rig = f.rig();
        const auto lids = rig::make_eyelids(rig, f.mesh().positions);
        const auto& rest = f.mesh().positions;
        auto raised = rest;
        rig::pose_eyelids(lids, {rig::kBlinkRange[0], rig::kBlinkRange[0], 0.0, 0.0, 0.0}, raised);
        auto rise = [&](std::size_t v) { return glm::dot(raised[v] - rest[v], rig.frame.y); };
        int rim = 0;
        for (int point : {37, 38, 43, 44}) {
            const auto lm = static_cast<std::size_t>(rig.landmarks[point]);
            const double want = rise(lm);
            EXPECT_GT(want, 0.5) << name << " " << point << " rises";
            for (std::size_t v = 0; v < rest.size(); ++v) {
                if (glm::length(rest[v] - rest[lm]) > 0.015 * rig.face_scale_mm) continue;
                rim += rig.labels.region[v] == 3;
                EXPECT_NEAR(rise(v), want, kRimLagFraction * want)
                    << name << " vertex " << v << " (region " << int(rig.labels.region[v]) << ") by landmark " << point;
            }
        }
        if (name == "makehuman") {
            EXPECT_GT(rim, 0) << "MakeHuman has eye-labelled rim vertices there";
        }
    }
}

//! The brow muscles leave the upper lid margin to the lid's channel (docs/model.md 6.7): with every
//! linear muscle at full contraction the upper-lid landmarks 37, 38, 43, 44 stay exactly where
//! they were and every vertex within kRimRadiusFraction of them (MakeHuman's eye-labelled inner
//! rim among them, which no muscle moves) within kNearMarginMm, while the brow above the crease
//! still rises. Before, the frontalis
//! drew the margin up off the rim and the raised lid of surprise showed a notch over the iris.
TEST(Eyelids, TheMusclesLeaveTheUpperLidMarginToTheLid) {
    constexpr double kRimRadiusFraction = 0.01, kNearMarginMm = 0.05, kMinBrowRiseMm = 2.0;
    for (const auto& name : test::rig_face_names()) {
        const auto& f = test::face(name);
        const auto& rig = f.rig();
        const auto& rest = f.mesh().positions;
        Activations all{};
        for (int id = kFirstLinearId; id < kActuatorCount; ++id) all[id] = rig.clamp(id)[1];
        const auto posed = f.deformer->pose(all);
        for (int point : {37, 38, 43, 44}) {
            const auto lm = static_cast<std::size_t>(rig.landmarks[point]);
            for (std::size_t v = 0; v < rest.size(); ++v) {
                if (glm::length(rest[v] - rest[lm]) <= kRimRadiusFraction * rig.face_scale_mm) {
                    EXPECT_LT(glm::length(posed[v] - rest[v]), kNearMarginMm) << name << " vertex " << v << " by landmark " << point;
                }
            }
            EXPECT_EQ(posed[lm], rest[lm]) << name << " landmark " << point;
        }
        Activations brows{};
        for (const char* m : {"frontalis_inner_l", "frontalis_inner_r", "frontalis_outer_l", "frontalis_outer_r"})
            brows[find_actuator(m)->value] = 1.0;
        const auto raised = f.deformer->pose(brows);
        for (int point : {19, 24}) {  // the brow tops
            const auto v = static_cast<std::size_t>(rig.landmarks[point]);
            EXPECT_GT(glm::dot(raised[v] - rest[v], rig.frame.y), kMinBrowRiseMm) << name << " brow " << point;
        }
    }
}

//! The cheek raiser lifts the cheek and the lower lid, not the upper lid; contractions clamp.
TEST(Eyelids, TheCheekRaiserLiftsTheCheekAndLowerLid) {
    const auto& f = test::face("ict");
    const auto& rig = f.rig();
    const auto lids = rig::make_eyelids(rig, f.mesh().positions);
    auto raised = f.mesh().positions, over = f.mesh().positions;
    rig::pose_eyelids(lids, {0.0, 0.0, 1.0, 1.0}, raised);
    rig::pose_eyelids(lids, {0.0, 0.0, 5.0, 5.0}, over);
    EXPECT_EQ(raised, over);
    auto dy = [&](int point) {
        const auto v = static_cast<std::size_t>(rig.landmarks[point]);
        return glm::dot(raised[v] - f.mesh().positions[v], rig.frame.y);
    };
    for (int low : {40, 41, 46, 47}) EXPECT_GT(dy(low), 0.2);
    for (int up : {37, 38, 43, 44}) EXPECT_EQ(dy(up), 0.0);
}

//! The lip tuck (docs/model.md 6.8) draws the middle of the lower lip back and up (P57 at most
//! kLipTuckBackFraction of the face scale), moves nothing of the upper lip or above the inner upper
//! lip P62, is linear and clamps at 1; /f v/ set it, other visemes do not.
TEST(Eyelids, TheLipTuckDrawsTheLowerLipBackAndUp) {
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& f = test::face(name);
        const auto& rig = f.rig();
        const auto lids = rig::make_eyelids(rig, f.mesh().positions);
        const auto& rest = f.mesh().positions;
        auto full = rest, half = rest, over = rest;
        rig::EyeActivations c{};
        c[rig::kLipTuck] = 1.0;
        rig::pose_eyelids(lids, c, full);
        c[rig::kLipTuck] = 0.5;
        rig::pose_eyelids(lids, c, half);
        c[rig::kLipTuck] = 4.0;
        rig::pose_eyelids(lids, c, over);
        EXPECT_EQ(full, over);
        const auto p57 = static_cast<std::size_t>(rig.landmarks[57]);
        const glm::dvec3 d = full[p57] - rest[p57];
        EXPECT_LT(glm::dot(d, rig.frame.z), -0.5) << "P57 back";
        EXPECT_GE(glm::dot(d, rig.frame.z), -rig::kLipTuckBackFraction * rig.face_scale_mm - 1e-9);
        EXPECT_GT(glm::dot(d, rig.frame.y), 0.0) << "and up";
        const double top = glm::dot(rest[static_cast<std::size_t>(rig.landmarks[62])] - rig.frame.origin, rig.frame.y);
        for (std::size_t v = 0; v < rest.size(); ++v) {
            ASSERT_LT(glm::length(2.0 * (half[v] - rest[v]) - (full[v] - rest[v])), 1e-9) << "linear";
            if (full[v] == rest[v]) continue;
            EXPECT_GT(rig.labels.lower[v], 0.0) << "vertex " << v << " is not of the lower lip";
            EXPECT_LE(glm::dot(rest[v] - rig.frame.origin, rig.frame.y), top) << "vertex " << v;
            EXPECT_LE(rig.labels.region[v], 1) << "vertex " << v;
        }
    }
    for (int code = 0; code < kVisemeCount; ++code) {
        const auto c = kVisemeCodes[static_cast<std::size_t>(code)];
        EXPECT_EQ(lip_tuck(code), c == "f" || c == "v" ? 1.0 : 0.0) << c;
    }
}

//! Blink timing: the same seed gives the same blinks; intervals average 3-4 s with spread; each
//! blink keeps the lid more than half closed for 100-150 ms.
TEST(Blinks, NaturalTimingDeterministicBySeed) {
    BlinkOptions o;
    const auto a = blink_starts(600.0, o), b = blink_starts(600.0, o);
    EXPECT_EQ(a, b);
    o.seed = 2;
    EXPECT_NE(blink_starts(600.0, o), a);
    o.seed = 1;
    ASSERT_GT(a.size(), 100u);
    double sum = 0, sum2 = 0, shortest = 1e9;
    for (std::size_t i = 1; i < a.size(); ++i) {
        const double d = a[i] - a[i - 1];
        sum += d;
        sum2 += d * d;
        shortest = std::min(shortest, d);
    }
    const double n = static_cast<double>(a.size() - 1), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_GT(mean, 3.0);
    EXPECT_LT(mean, 4.0);
    EXPECT_GT(sd / mean, 0.3);  // not a metronome
    EXPECT_GE(shortest, o.min_interval_s - 1e-9);  // start times are sums: rounding
    EXPECT_GE(a.front(), o.first_after_s);
    // closure above one half, sampled every 1 ms
    constexpr double kStep = 0.001;
    double closed = 0;
    for (double t = a[0]; t < a[0] + 0.5; t += kStep) closed += blink_closure(a, t, o) > 0.5 ? kStep : 0;
    EXPECT_GT(closed, 0.100);
    EXPECT_LT(closed, 0.150);
    EXPECT_EQ(blink_closure(a, a[0] - 0.01, o), 0.0);
    EXPECT_EQ(blink_closure(a, a[0] + o.closing_s + 0.5 * o.closed_s, o), 1.0);
}

//! The animator's eye track: blinks on by default and closing both lids over an emotion's raised
//! lids; off, the emotion's own channels only.
TEST(Blinks, TheAnimatorsEyeTrack) {
    AnimateOptions on, off;
    off.blinks = false;
    const auto mood = parse_emotion("surprise:1");
    std::vector<double> times;
    for (int i = 0; i < 300; ++i) times.push_back(i / 30.0);
    const auto with = eye_track(mood, on, times), without = eye_track(mood, off, times);
    double most = -1;
    for (std::size_t i = 0; i < times.size(); ++i) {
        EXPECT_EQ(without[i], emotion_eyes(emotion_index("surprise")));
        EXPECT_GE(with[i][rig::kBlinkL], without[i][rig::kBlinkL]);
        EXPECT_EQ(with[i][rig::kBlinkL], with[i][rig::kBlinkR]);
        most = std::max(most, with[i][rig::kBlinkL]);
    }
    EXPECT_GT(most, 0.9);  // a 10-s clip at 30 fps shows some blink nearly shut
    AnimateOptions bad;
    bad.blink.closing_s = 0;
    EXPECT_THROW(bad.validate(), oris::InvalidInput);
}

}  // namespace
}  // namespace oris::library
