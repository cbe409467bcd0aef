#include "library/facs_check.h"

#include <algorithm>
#include <limits>

#include "library/eyes.h"
#include "library/viseme_library.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/landmarks68.h"

namespace oris::library {
namespace {

constexpr int kRight = 0, kLeft = 1;

glm::dvec3 landmark(const rig::Rig& rig, const std::vector<glm::dvec3>& pts, int point) {
    const int v = rig.landmarks[point];
    if (v < 0 || static_cast<std::size_t>(v) >= pts.size())
        throw InvalidInput("landmark " + std::to_string(point) + ": absent or outside the mesh (the FACS " +
                           "check needs the brows 17-26 and the eyes 36-47)");
    return pts[static_cast<std::size_t>(v)];
}

// The lower-lid centre of the right (0) or left (1) eye.
glm::dvec3 lower_lid(const rig::Rig& rig, const std::vector<glm::dvec3>& pts, int side) {
    return side == kRight ? 0.5 * (landmark(rig, pts, 40) + landmark(rig, pts, 41))
                          : 0.5 * (landmark(rig, pts, 46) + landmark(rig, pts, 47));
}

glm::dvec3 upper_lid(const rig::Rig& rig, const std::vector<glm::dvec3>& pts, int side) {
    return side == kRight ? 0.5 * (landmark(rig, pts, 37) + landmark(rig, pts, 38))
                          : 0.5 * (landmark(rig, pts, 43) + landmark(rig, pts, 44));
}

}  // namespace

FaceMotionSetup face_motion_setup(const rig::Rig& rig, const std::vector<glm::dvec3>& rest) {
    const auto& f = rig.frame;
    auto in_frame = [&](const glm::dvec3& p) {
        const glm::dvec3 d = p - f.origin;
        return glm::dvec3(glm::dot(d, f.x), glm::dot(d, f.y), glm::dot(d, f.z));
    };
    const double radius = kCheekPatchRadiusFraction * rig.face_scale_mm;
    const double y_nose = in_frame(landmark(rig, rest, lm68::kSubnasale)).y;
    FaceMotionSetup setup;
    for (int side : {kRight, kLeft}) {
        // The infraorbital triangle (the cheek that AU 6 and a strong AU 12 raise): below the
        // lower-lid centre, kCheekDepth of the way down to the base of the nose.
        const glm::dvec3 lid = in_frame(lower_lid(rig, rest, side));
        const glm::dvec2 centre(lid.x, lid.y + kCheekDepth * (y_nose - lid.y));
        std::vector<std::pair<int, double>> near;  // vertex, z
        double front = -std::numeric_limits<double>::infinity();
        for (std::size_t v = 0; v < rest.size(); ++v) {
            if (v < rig.labels.region.size() && rig.labels.region[v] != 0) continue;  // skin only
            const glm::dvec3 p = in_frame(rest[v]);
            if (glm::length(glm::dvec2(p.x, p.y) - centre) > radius) continue;
            near.emplace_back(static_cast<int>(v), p.z);
            front = std::max(front, p.z);
        }
        for (const auto& [v, z] : near)  // the front surface, not the inside of a thick mesh
            if (z > front - radius) setup.cheek[static_cast<std::size_t>(side)].push_back(v);
        if (setup.cheek[static_cast<std::size_t>(side)].empty())
            throw InvalidInput(std::string("FACS check: no skin vertex in the ") +
                               (side == kRight ? "right" : "left") + " cheek patch");
    }
    return setup;
}

FaceMotion measure_face_motion(const rig::Rig& rig,
                               const FaceMotionSetup& setup,
                               const std::vector<glm::dvec3>& posed,
                               const std::vector<glm::dvec3>& rest) {
    const glm::dvec3 x = rig.frame.x, y = rig.frame.y;
    auto dy = [&](int point) { return glm::dot(landmark(rig, posed, point) - landmark(rig, rest, point), y); };
    auto dx = [&](int point) { return glm::dot(landmark(rig, posed, point) - landmark(rig, rest, point), x); };
    FaceMotion m;
    m.brow_inner_raise = {dy(21), dy(22)};
    m.brow_outer_raise = {0.5 * (dy(17) + dy(18)), 0.5 * (dy(26) + dy(25))};
    m.brow_gap = dx(22) - dx(21);
    for (int side : {kRight, kLeft}) {
        const auto s = static_cast<std::size_t>(side);
        auto aperture = [&](const std::vector<glm::dvec3>& pts) {
            return glm::dot(upper_lid(rig, pts, side) - lower_lid(rig, pts, side), y);
        };
        m.eye_aperture[s] = aperture(posed) - aperture(rest);
        m.lower_lid_raise[s] = glm::dot(lower_lid(rig, posed, side) - lower_lid(rig, rest, side), y);
        double sum = 0;
        for (int v : setup.cheek[s]) sum += glm::dot(posed[static_cast<std::size_t>(v)] - rest[static_cast<std::size_t>(v)], y);
        m.cheek_raise[s] = sum / static_cast<double>(setup.cheek[s].size());
    }
    m.corner_raise = {dy(lm68::kOuterCornerR), dy(lm68::kOuterCornerL)};
    m.corner_out = {-dx(lm68::kOuterCornerR), dx(lm68::kOuterCornerL)};
    m.openness = dy(lm68::kInnerTop) - dy(lm68::kInnerBottom);
    m.outer_height = dy(lm68::kOuterTop) - dy(lm68::kOuterBottom);
    m.chin_drop = -dy(lm68::kChin);
    return m;
}

std::string FacsCheck::failures() const {
    std::string out;
    for (const auto& c : criteria) {
        if (c.pass) continue;
        if (!out.empty()) out += "; ";
        out += c.what + " " + fixed(c.value_mm, 2) + " mm (needs " + (c.at_least ? ">= " : "<= ") +
               fixed(c.threshold_mm, 2) + " mm)";
    }
    return out;
}

FacsCheck check_facs(int emotion, const FaceMotion& m, double s) {
    ORIS_CHECK(emotion >= 0 && emotion < kEmotionCount, "emotion index out of range");
    const double visible = kFacsVisibleFraction * s, cheek = kFacsCheekFraction * s,
                 still = kFacsStillFraction * s;
    FacsCheck out;
    out.emotion = emotion;
    auto at_least = [&](std::string what, double value, double threshold) {
        out.criteria.push_back({std::move(what), value, threshold, true, value >= threshold});
    };
    auto at_most = [&](std::string what, double value, double threshold) {
        out.criteria.push_back({std::move(what), value, threshold, false, value <= threshold});
    };
    auto both_at_least = [&](const std::string& what, const std::array<double, 2>& v, double t) {
        at_least(what + " (right)", v[0], t);
        at_least(what + " (left)", v[1], t);
    };
    auto both_at_most = [&](const std::string& what, const std::array<double, 2>& v, double t) {
        at_most(what + " (right)", v[0], t);
        at_most(what + " (left)", v[1], t);
    };
    const std::array<double, 2> oblique{m.brow_inner_raise[0] - m.brow_outer_raise[0],
                                        m.brow_inner_raise[1] - m.brow_outer_raise[1]};
    const std::string_view e = kEmotionNames[static_cast<std::size_t>(emotion)];
    if (e == "happiness") {  // AU 6 + 12
        both_at_least("mouth corner raise", m.corner_raise, visible);
        both_at_least("mouth corner outward", m.corner_out, visible);
        both_at_least("cheek raise", m.cheek_raise, cheek);
        both_at_most("eye aperture change", m.eye_aperture, -still);
        both_at_least("inner brow raise", m.brow_inner_raise, -still);
    } else if (e == "surprise") {  // AU 1 + 2 + 5B + 26
        both_at_least("inner brow raise", m.brow_inner_raise, visible);
        both_at_least("outer brow raise", m.brow_outer_raise, visible);
        both_at_least("eye aperture change", m.eye_aperture, still);
        at_least("inner brow gap change", m.brow_gap, -still);  // not drawn together (fear's)
        at_least("lip opening", m.openness, kFacsJawOpenFraction * s);
        at_least("chin drop", m.chin_drop, visible);
    } else if (e == "anger") {  // AU 4 + 5 + 7 + 23
        both_at_most("inner brow raise", m.brow_inner_raise, -visible);
        at_most("inner brow gap change", m.brow_gap, -visible);
        at_most("lip opening", m.openness, still);
        at_most("lip height change", m.outer_height, still);
        both_at_most("mouth corner outward", m.corner_out, -still);
        both_at_most("mouth corner raise", m.corner_raise, still);
    } else if (e == "sadness") {  // AU 1 + 4 + 15
        both_at_least("inner brow raise", m.brow_inner_raise, visible);
        both_at_least("inner over outer brow raise", oblique, still);
        at_most("inner brow gap change", m.brow_gap, still);
        both_at_most("eye aperture change", m.eye_aperture, still);  // lids not raised (fear's AU 5)
        both_at_most("mouth corner raise", m.corner_raise, -visible);
    } else if (e == "fear") {  // AU 1 + 2 + 4 + 5 + 20 + 26
        both_at_least("inner brow raise", m.brow_inner_raise, visible);
        at_most("inner brow gap change", m.brow_gap, -still);
        both_at_least("eye aperture change", m.eye_aperture, still);
        both_at_least("mouth corner outward", m.corner_out, visible);
        at_least("lip opening", m.openness, still);
    } else if (e == "contempt") {  // R12A + R14A: one side (the starters' is the subject's left)
        const int up = m.corner_raise[1] >= m.corner_raise[0] ? 1 : 0;
        const std::string side = up == 1 ? " (left)" : " (right)";
        const std::string other = up == 1 ? " (right)" : " (left)";
        at_least("one-sided corner raise" + side, m.corner_raise[up] - m.corner_raise[1 - up],
                 kFacsContemptFraction * s);
        at_least("mouth corner raise" + side, m.corner_raise[up], visible);
        at_least("mouth corner outward" + side, m.corner_out[up], still);
        at_most("mouth corner raise" + other, m.corner_raise[1 - up], still);
        both_at_least("inner brow raise", m.brow_inner_raise, -still);
    }
    out.pass = std::all_of(out.criteria.begin(), out.criteria.end(), [](const auto& c) { return c.pass; });
    return out;
}

std::vector<glm::dvec3> pose_emotion(const VisemeLibrary& lib,
                                     int emotion,
                                     const rig::Deformer& deformer,
                                     const rig::Eyelids& lids) {
    ORIS_CHECK(emotion >= 0 && emotion < kEmotionCount, "emotion index out of range");
    auto posed = deformer.pose(lib.emotions[static_cast<std::size_t>(emotion)].contractions);
    rig::pose_eyelids(lids, emotion_eyes(emotion), posed);
    return posed;
}

std::vector<FacsCheck> check_emotions(const VisemeLibrary& lib, const rig::Deformer& deformer) {
    const auto& rest = deformer.rest();
    const auto setup = face_motion_setup(deformer.rig(), rest);
    const auto lids = rig::make_eyelids(deformer.rig(), rest);
    std::vector<FacsCheck> out;
    for (int e = 0; e < kEmotionCount; ++e) {
        const auto m = measure_face_motion(deformer.rig(), setup, pose_emotion(lib, e, deformer, lids), rest);
        out.push_back(check_facs(e, m, deformer.rig().face_scale_mm));
    }
    return out;
}

}  // namespace oris::library
