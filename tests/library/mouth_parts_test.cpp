// Teeth, gums, tongue and eyes on every bundled face (rig/mouth_parts.h with the library's
// starter visemes, tongue postures and lip tuck): no lip or skin vertex inside a tooth at rest or
// in any starter viseme (signed distance), the lower teeth turn with the jaw exactly, /th/ puts the
// tongue tip between the incisors, /f/ the lower lip against the upper incisors (covering their
// edge, its surface within ~3 mm), the eyes look ahead.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "library/posture.h"
#include "library/starter.h"
#include "library/tongue.h"
#include "rig/detail/triangle_bvh.h"
#include "rig/eyelids.h"
#include "rig/mouth_parts.h"
#include "support/faces.h"

namespace oris::library {
namespace {

// Rotation by the jaw reproduced independently (glm's matrix, not the deformer's series): equal
// to rounding.
constexpr double kExactMm = 1e-9;
// "Between the incisors": within this many mm of the span between the two incisor edges.
constexpr double kBetweenToleranceMm = 1.0;
// "Against" (/f v/): the lower lip covers the upper incisor edge (its top, P66, no lower than the
// edge less kCoverToleranceMm) and its surface comes within this fraction of the face scale of the
// edge (~3.1 mm at s = 89 mm), on every face: the lip tuck (rig/eyelids.h) draws the lower lip back
// onto the incisors, so the one-sheet MediaPipe lips (no mouth interior) meet it as the lip
// volumes of MakeHuman and ICT do.
constexpr double kContactFraction = 0.035;
constexpr double kCoverToleranceMm = 0.5;

struct Placed {
    const test::Face* face;
    rig::MouthParts parts;
    VisemeLibrary starter;
    rig::Eyelids channels;  // the face's channels with the parts: the lip tuck stops at the teeth
};

// The face in viseme v (-1: rest) of the starter, with its channels (library/posture.h).
std::vector<glm::dvec3> pose_face(const Placed& p, int v) {
    if (v < 0) return p.face->mesh().positions;
    auto face = p.face->deformer->pose(p.starter.visemes[static_cast<std::size_t>(v)].contractions);
    rig::pose_eyelids(p.channels, posture_channels(v, EmotionTrack{}, 1.0), face);
    return face;
}

const Placed& placed(const std::string& name) {
    static std::map<std::string, std::unique_ptr<Placed>> cache;
    auto& slot = cache[name];
    if (!slot) {
        const auto& f = test::face(name);
        const auto asset = rig::read_parts_asset(rig::bundled_parts_asset(test::samples()), rig::parse_unit("cm"));
        auto parts = rig::place_mouth_parts(f.rig(), f.mesh(), asset);
        auto channels = rig::make_eyelids(f.rig(), f.mesh().positions, &parts);
        slot = std::make_unique<Placed>(Placed{&f, std::move(parts), starter_library(*f.deformer), std::move(channels)});
    }
    return *slot;
}

int code(std::string_view c) {
    for (int v = 0; v < kVisemeCount; ++v)
        if (kVisemeCodes[static_cast<std::size_t>(v)] == c) return v;
    return -1;
}

TEST(MouthParts, AssetHasEveryPartAndTheLandmarks) {
    const auto asset = rig::read_parts_asset(rig::bundled_parts_asset(test::samples()), rig::parse_unit("cm"));
    std::array<int, rig::kPartKindCount> count{};
    for (auto k : asset.kind) ++count[static_cast<std::size_t>(k)];
    for (int k = 0; k < rig::kPartKindCount; ++k) EXPECT_GT(count[static_cast<std::size_t>(k)], 100) << k;
    // the ICT face is life-size: outer eye corners ~ 90-100 mm apart
    EXPECT_NEAR(glm::length(asset.landmarks[36] - asset.landmarks[45]), 95.0, 10.0);
}

// Placement asks a tree of triangles (rig/detail/triangle_bvh.h) for the teeth's signed distance
// and the skin in front of the gums: its answers are the loops' over every triangle, to the bit
// (no tolerance), at rest, with the jaw open, after a refit to moved triangles, and from points
// on both sides of the surfaces.
// The parity ray of signed_distance_to_parts (rig/mouth_parts.cpp): a tree along it counts the
// same crossings.
const glm::dvec3 kParityRay = glm::normalize(glm::dvec3(0.131, 0.217, 0.967));

TEST(MouthParts, TheTriangleTreeAnswersExactlyAsTheLoopOverEveryTriangle) {
    using Tree = rig::detail::TriangleBvh;
    const glm::dvec3 parity = kParityRay;
    int compared = 0, inside = 0;
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& p = placed(name);
        const auto& rig = p.face->rig();
        const int aa = code("aa");
        const Activations open = posture(p.starter, rig, aa, EmotionTrack{}, 1.0);
        const auto at_rest = rig::pose_mouth_parts(p.parts, *p.face->deformer, {}, {});
        const auto jaw_open = rig::pose_mouth_parts(p.parts, *p.face->deformer, open, tongue_posture(aa));
        const auto face_open = pose_face(p, aa);
        for (const rig::PartKind kind : {rig::PartKind::UpperTeeth, rig::PartKind::LowerTeeth}) {
            auto triangles_of = [&](const std::vector<glm::dvec3>& posed) {
                std::vector<Tree::Triangle> out;
                for (const auto& t : p.parts.triangles)
                    if (p.parts.kind[static_cast<std::size_t>(t[0])] == kind)
                        out.push_back({posed[static_cast<std::size_t>(t[0])], posed[static_cast<std::size_t>(t[1])],
                                       posed[static_cast<std::size_t>(t[2])]});
                return out;
            };
            Tree tree(triangles_of(at_rest), parity);
            for (const auto* posed : {&at_rest, &jaw_open}) {
                const auto tris = triangles_of(*posed);
                if (posed != &at_rest) tree.update(tris);
                // lip and skin vertices near the mouth, and the teeth's own vertices pushed in and out
                std::vector<glm::dvec3> points;
                const auto& face = posed == &at_rest ? p.face->mesh().positions : face_open;
                for (std::size_t v = 0; v < face.size(); v += 11)
                    if (glm::length(face[v] - rig.orbicularis.centre) < 0.6 * rig.face_scale_mm) points.push_back(face[v]);
                for (std::size_t k = 0; k < posed->size(); k += 23)
                    if (p.parts.kind[k] == kind)
                        for (const double out : {-0.3, 0.3}) points.push_back((*posed)[k] + out * parity + 0.1 * rig.frame.y);
                for (const auto& q : points) {
                    double nearest = std::numeric_limits<double>::infinity();
                    int crossings = 0;
                    for (const auto& t : tris) {
                        nearest = std::min(nearest, glm::length(q - rig::detail::closest_on_triangle(q, t[0], t[1], t[2])));
                        if (rig::ray_triangle(q, parity, t[0], t[1], t[2]) > 0) ++crossings;
                    }
                    ASSERT_EQ(tree.nearest_distance(q), nearest);
                    ASSERT_EQ(tree.crossings(q), crossings);
                    ASSERT_EQ(rig::signed_distance_to_parts(p.parts, *posed, kind, q), crossings % 2 ? -nearest : nearest);
                    inside += crossings % 2;
                    ++compared;
                }
            }
        }
        // the first skin or lip triangle straight ahead of each gum vertex
        std::vector<Tree::Triangle> skin;
        for (const auto& t : rig::triangulate(p.face->mesh()))
            if (glm::length(face_open[static_cast<std::size_t>(t[0])] - rig.orbicularis.centre) < rig.face_scale_mm)
                skin.push_back({face_open[static_cast<std::size_t>(t[0])], face_open[static_cast<std::size_t>(t[1])],
                                face_open[static_cast<std::size_t>(t[2])]});
        const Tree ahead(skin, rig.frame.z);
        int hits = 0;
        for (std::size_t k = 0; k < jaw_open.size(); k += 5) {
            if (p.parts.kind[k] != rig::PartKind::UpperGum && p.parts.kind[k] != rig::PartKind::LowerMouth) continue;
            Tree::Hit want{std::numeric_limits<double>::infinity(), -1};
            for (std::size_t i = 0; i < skin.size(); ++i)
                if (const double along = rig::ray_triangle(jaw_open[k], rig.frame.z, skin[i][0], skin[i][1], skin[i][2]);
                    along > 0 && along < want.along)
                    want = {along, static_cast<int>(i)};
            const auto got = ahead.first_hit(jaw_open[k]);
            ASSERT_EQ(got.index, want.index) << "part vertex " << k;
            ASSERT_EQ(got.along, want.along) << "part vertex " << k;
            hits += want.index >= 0;
        }
        EXPECT_GT(hits, 50) << "gum vertices with skin ahead";
    }
    std::cout << compared << " points compared, " << inside << " inside a tooth\n";
    EXPECT_GT(compared, 1000);
    EXPECT_GT(inside, 50) << "points inside a tooth";
}

TEST(MouthParts, LowerTeethFollowTheJawExactly) {
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& p = placed(name);
        const auto& jaw = p.face->rig().jaw;
        for (const double c : {p.face->rig().clamp(kJawId)[0], 0.3, 1.0}) {
            Activations a;
            a[kJawId] = c;
            const auto posed = rig::pose_mouth_parts(p.parts, *p.face->deformer, a, {});
            const glm::dmat4 turn = glm::translate(glm::dmat4(1.0), jaw.pivot) *
                                    glm::rotate(glm::dmat4(1.0), glm::radians(c * jaw.max_angle_deg), glm::normalize(jaw.axis)) *
                                    glm::translate(glm::dmat4(1.0), -jaw.pivot);
            for (std::size_t i = 0; i < posed.size(); ++i) {
                const auto k = p.parts.kind[i];
                if (k == rig::PartKind::LowerTeeth || k == rig::PartKind::LowerMouth) {
                    const glm::dvec3 want(turn * glm::dvec4(p.parts.rest[i], 1.0));
                    ASSERT_LT(glm::length(posed[i] - want), kExactMm) << "vertex " << i << " c " << c;
                } else {
                    ASSERT_EQ(posed[i], p.parts.rest[i]) << "the skull's parts never move";
                }
            }
        }
    }
}

TEST(MouthParts, NoLipOrSkinInsideTheTeethAtRestOrInAnyStarterViseme) {
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& p = placed(name);
        const auto rest = rig::lip_clearance(p.parts, p.parts.rest, p.face->rig(), p.face->mesh().positions);
        EXPECT_GE(rest.mm, rig::kLipClearanceMm) << "rest: face vertex " << rest.vertex;
        for (int v = 0; v < kVisemeCount; ++v) {
            const auto& a = p.starter.visemes[static_cast<std::size_t>(v)].contractions;
            const auto parts = rig::pose_mouth_parts(p.parts, *p.face->deformer, a, tongue_posture(v));
            const auto c = rig::lip_clearance(p.parts, parts, p.face->rig(), pose_face(p, v));
            EXPECT_GE(c.mm, 0.0) << kVisemeCodes[static_cast<std::size_t>(v)] << ": face vertex " << c.vertex
                                 << " is inside a tooth";
        }
    }
}

// The tongue never passes through the lips: at rest and in every starter viseme (each with its
// tongue posture), no lip or skin vertex near the mouth lies inside the tongue and mouth floor by
// more than a touch (kTongueContactMm, a fifth of a millimetre of soft contact), on every face.
// /th dh dz/ came nearest: the tongue's blade clears the lower lip's inner surface by 0.39 mm on
// MakeHuman and 0.20 mm on ICT (before the floor of the mouth stayed put for /th/ it pushed
// 1.2 mm into it). The signed distance is asked of a tree of the tongue's triangles
// (rig/detail/triangle_bvh.h, refitted per viseme), whose answers are signed_distance_to_parts's
// to the bit (TheTriangleTreeAnswersExactlyAsTheLoopOverEveryTriangle; checked again at each
// viseme's deepest vertex).
constexpr double kTongueContactMm = 0.2;
TEST(MouthParts, NoLipOrSkinInsideTheTongueAtRestOrInAnyStarterViseme) {
    using Tree = rig::detail::TriangleBvh;
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& p = placed(name);
        const auto& rig = p.face->rig();
        const double radius = 0.6 * rig.face_scale_mm;  // the mouth's neighbourhood
        auto tongue_of = [&](const std::vector<glm::dvec3>& posed) {
            std::vector<Tree::Triangle> out;
            for (const auto& t : p.parts.triangles)
                if (p.parts.kind[static_cast<std::size_t>(t[0])] == rig::PartKind::LowerMouth)
                    out.push_back({posed[static_cast<std::size_t>(t[0])], posed[static_cast<std::size_t>(t[1])],
                                   posed[static_cast<std::size_t>(t[2])]});
            return out;
        };
        Tree tree(tongue_of(p.parts.rest), kParityRay);
        for (int v = -1; v < kVisemeCount; ++v) {
            const Activations a = v < 0 ? Activations{} : p.starter.visemes[static_cast<std::size_t>(v)].contractions;
            const auto parts = rig::pose_mouth_parts(p.parts, *p.face->deformer, a, v < 0 ? rig::TongueActivations{} : tongue_posture(v));
            tree.update(tongue_of(parts));
            const auto face = pose_face(p, v);
            double worst = 1e300;
            int at = -1;
            for (std::size_t i = 0; i < face.size(); ++i) {
                const auto r = rig.labels.region[i];
                if ((r != 0 && r != 1) || glm::length(face[i] - rig.orbicularis.centre) > radius) continue;
                const double near = tree.nearest_distance(face[i]);
                const double d = tree.crossings(face[i]) % 2 == 1 ? -near : near;
                if (d < worst) worst = d, at = static_cast<int>(i);
            }
            ASSERT_GE(at, 0);
            ASSERT_EQ(worst, rig::signed_distance_to_parts(p.parts, parts, rig::PartKind::LowerMouth,
                                                           face[static_cast<std::size_t>(at)]));
            EXPECT_GE(worst, -kTongueContactMm) << (v < 0 ? std::string("rest") : std::string(kVisemeCodes[static_cast<std::size_t>(v)]))
                                  << ": face vertex " << at << " is " << -worst << " mm inside the tongue";
        }
    }
}

// No gum shows through the skin: in every starter emotion at full weight, on silence and on an
// open vowel, every gum vertex (upper gum, lower gum and mouth floor) that the lips do not frame
// (seen from the front, outside the outer lip contour P48-P59, so neither behind the lips nor in
// the mouth opening) has the face's skin in front of it (a ray straight ahead meets it). Found in
// session 7: MakeHuman's sadness (triangularis with the mentalis sliding the skin ~3 mm up) left
// eight lower-gum vertices 4-5 mm under the lower lip uncovered, seen as red patches on its
// emotion sheet; the gums now lie kGumDepthFraction behind the skin (rig/mouth_parts.cpp).
constexpr double kFrameMarginMm = 2.0;
TEST(MouthParts, NoGumShowsThroughTheSkinInAnyStarterEmotion) {
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& p = placed(name);
        const auto& rig = p.face->rig();
        const auto tris = rig::triangulate(p.face->mesh());
        for (int e = -1; e < kEmotionCount; ++e) {
            const EmotionTrack mood = e < 0 ? EmotionTrack{} : EmotionTrack{{EmotionKey{0.0, e, 1.0}}};
            for (const int v : {code("_"), code("aa")}) {
                const Activations a = posture(p.starter, rig, v, mood, 1.0);
                const auto parts = rig::pose_mouth_parts(p.parts, *p.face->deformer, a, tongue_posture(v));
                auto face = p.face->deformer->pose(a);
                rig::pose_eyelids(p.channels, posture_channels(v, mood, 1.0), face);
                // the outer lip contour seen from the front, in the frame's (x, y)
                std::vector<glm::dvec2> opening;
                for (int l = 48; l < 60; ++l) {
                    const glm::dvec3& q = face[static_cast<std::size_t>(rig.landmarks[l])];
                    opening.emplace_back(glm::dot(q, rig.frame.x), glm::dot(q, rig.frame.y));
                }
                const auto framed = [&](const glm::dvec3& q3) {  // even-odd rule
                    const glm::dvec2 q(glm::dot(q3, rig.frame.x), glm::dot(q3, rig.frame.y));
                    bool in = false;
                    for (std::size_t i = 0, j = opening.size() - 1; i < opening.size(); j = i++)
                        if ((opening[i].y > q.y) != (opening[j].y > q.y) &&
                            q.x < opening[j].x + (q.y - opening[j].y) * (opening[i].x - opening[j].x) / (opening[i].y - opening[j].y))
                            in = !in;
                    // within kFrameMarginMm of the contour counts as framed: the twelve landmarks'
                    // polygon cuts inside the lips' curve between them
                    for (std::size_t i = 0, j = opening.size() - 1; i < opening.size() && !in; j = i++) {
                        const glm::dvec2 edge = opening[i] - opening[j];
                        const double u = std::clamp(glm::dot(q - opening[j], edge) / glm::dot(edge, edge), 0.0, 1.0);
                        in = glm::length(q - (opening[j] + u * edge)) < kFrameMarginMm;
                    }
                    return in;
                };
                // the face's triangles near the mouth
                std::vector<std::array<int, 3>> near;
                for (const auto& t : tris)
                    if (glm::length(face[static_cast<std::size_t>(t[0])] - rig.orbicularis.centre) < rig.face_scale_mm)
                        near.push_back(t);
                int uncovered = 0, example = -1;
                for (std::size_t k = 0; k < parts.size(); ++k) {
                    const auto kind = p.parts.kind[k];
                    if (kind != rig::PartKind::UpperGum && kind != rig::PartKind::LowerMouth) continue;
                    if (framed(parts[k])) continue;  // behind the lips or in the mouth opening
                    const bool covered = std::any_of(near.begin(), near.end(), [&](const std::array<int, 3>& t) {
                        return rig::ray_triangle(parts[k], rig.frame.z, face[static_cast<std::size_t>(t[0])],
                                                 face[static_cast<std::size_t>(t[1])], face[static_cast<std::size_t>(t[2])]) > 0;
                    });
                    if (!covered && uncovered++ == 0) example = static_cast<int>(k);
                }
                EXPECT_EQ(uncovered, 0) << (e < 0 ? std::string("no emotion") : std::string(kEmotionNames[static_cast<std::size_t>(e)]))
                                        << " on " << kVisemeCodes[static_cast<std::size_t>(v)] << ": part vertices uncovered, e.g. "
                                        << example << " ("
                                        << (example < 0 ? "" : rig::kPartKindNames[static_cast<std::size_t>(p.parts.kind[static_cast<std::size_t>(example)])])
                                        << ")";
            }
        }
    }
}

TEST(MouthParts, ThPutsTheTongueTipBetweenTheIncisors) {
    for (const auto& name : test::rig_face_names()) {
        for (const char* c : {"th", "dh"}) {
            SCOPED_TRACE(name + " " + c);
            const auto& p = placed(name);
            const auto& fr = p.face->rig().frame;
            const int v = code(c);
            const auto& a = p.starter.visemes[static_cast<std::size_t>(v)].contractions;
            const auto posed = rig::pose_mouth_parts(p.parts, *p.face->deformer, a, tongue_posture(v));
            // the lower incisor edge turns with the jaw: pose it like a part of the jaw
            const glm::dvec3 lower =
                p.parts.lower_incisor_edge + p.face->deformer->jaw_displacement(p.parts.lower_incisor_edge, 1.0,
                                                                                 p.face->deformer->clamped(a)[kJawId]);
            const glm::dvec3 upper = p.parts.upper_incisor_edge;
            const glm::dvec3 tip = posed[static_cast<std::size_t>(p.parts.tongue_tip)];
            auto y = [&](const glm::dvec3& q) { return glm::dot(q, fr.y); };
            auto z = [&](const glm::dvec3& q) { return glm::dot(q, fr.z); };
            EXPECT_GE(y(tip), std::min(y(lower), y(upper)) - kBetweenToleranceMm);
            EXPECT_LE(y(tip), std::max(y(lower), y(upper)) + kBetweenToleranceMm);
            EXPECT_GE(z(tip), std::min(z(lower), z(upper)) - kBetweenToleranceMm) << "the tip reaches the edges";
        }
    }
}

TEST(MouthParts, FPutsTheLowerLipAgainstTheUpperIncisors) {
    for (const auto& name : test::rig_face_names()) {
        for (const char* c : {"f", "v"}) {
            SCOPED_TRACE(name + " " + c);
            const auto& p = placed(name);
            const auto& rig = p.face->rig();
            const int v = code(c);
            const auto& a = p.starter.visemes[static_cast<std::size_t>(v)].contractions;
            const auto face = pose_face(p, v);
            // the lower lip's surface: its triangles, and how near it comes to the incisor edge
            rig::MouthParts lip;
            lip.rest = face;
            for (const auto& t : rig::triangulate(p.face->mesh())) {
                bool lower = true;
                for (int k : t) lower = lower && rig.labels.region[static_cast<std::size_t>(k)] == 1 &&
                                        rig.labels.lower[static_cast<std::size_t>(k)] > 0.5;
                if (lower) lip.triangles.push_back(t);
            }
            lip.kind.assign(face.size(), rig::PartKind::LowerMouth);
            ASSERT_FALSE(lip.triangles.empty());
            const double nearest = std::abs(rig::signed_distance_to_parts(lip, face, rig::PartKind::LowerMouth,
                                                                          p.parts.upper_incisor_edge));
            const bool sheet = std::none_of(rig.labels.region.begin(), rig.labels.region.end(),
                                            [](unsigned char r) { return r == 2; });
            const double bound = kContactFraction * rig.face_scale_mm;
            const double cover = glm::dot(face[static_cast<std::size_t>(rig.landmarks[66])] - p.parts.upper_incisor_edge,
                                          rig.frame.y);
            std::printf("%s %s: lower lip %.2f mm from the upper incisor edge (bound %.2f, %s), its top %.2f mm above it\n",
                        name.c_str(), c, nearest, bound, sheet ? "lip sheet" : "lip volume", cover);
            EXPECT_LE(nearest, bound) << "lower lip to the upper incisor edge";
            EXPECT_GE(cover, -kCoverToleranceMm) << "the lower lip covers the incisor edge";
            const auto parts = rig::pose_mouth_parts(p.parts, *p.face->deformer, a, tongue_posture(v));
            EXPECT_GE(rig::lip_clearance(p.parts, parts, rig, face).mm, 0.0) << "and not through it";
        }
    }
}

TEST(MouthParts, TonguePosturesAreLinear) {
    const auto& p = placed("makehuman");
    for (int k = 0; k < rig::kTongueActuatorCount; ++k) {
        rig::TongueActivations half{}, full{};
        half[static_cast<std::size_t>(k)] = 0.5;
        full[static_cast<std::size_t>(k)] = 1.0;
        const auto h = rig::pose_mouth_parts(p.parts, *p.face->deformer, {}, half);
        const auto f = rig::pose_mouth_parts(p.parts, *p.face->deformer, {}, full);
        double moved = 0;
        for (std::size_t i = 0; i < h.size(); ++i) {
            ASSERT_LT(glm::length(2.0 * (h[i] - p.parts.rest[i]) - (f[i] - p.parts.rest[i])), 1e-9);
            moved = std::max(moved, glm::length(f[i] - p.parts.rest[i]));
        }
        EXPECT_GT(moved, 2.0) << rig::kTongueActuatorNames[static_cast<std::size_t>(k)] << " moves the tongue";
    }
}

TEST(MouthParts, EyesLookAhead) {
    for (const auto& name : test::rig_face_names()) {
        SCOPED_TRACE(name);
        const auto& p = placed(name);
        for (const bool left : {true, false}) {
            glm::dvec3 iris(0.0);
            int ns = 0, ni = 0;
            const double side = left ? 1.0 : -1.0;
            const auto& fr = p.face->rig().frame;
            for (std::size_t i = 0; i < p.parts.rest.size(); ++i) {
                const auto k = p.parts.kind[i];
                if (side * glm::dot(p.parts.rest[i] - fr.origin, fr.x) <= 0) continue;
                if (k == rig::PartKind::Sclera) ++ns;
                if (k == rig::PartKind::Iris) iris += p.parts.rest[i], ++ni;
            }
            ASSERT_GT(ns, 0);
            ASSERT_GT(ni, 0);
            // the eyeball's centre: the middle of the sclera's bounds (not its mean, which the
            // vertices of the iris opening's rim draw forward)
            glm::dvec3 lo(1e300), hi(-1e300);
            for (std::size_t i = 0; i < p.parts.rest.size(); ++i)
                if (p.parts.kind[i] == rig::PartKind::Sclera && side * glm::dot(p.parts.rest[i] - fr.origin, fr.x) > 0)
                    lo = glm::min(lo, p.parts.rest[i]), hi = glm::max(hi, p.parts.rest[i]);
            const glm::dvec3 centre = 0.5 * (lo + hi);
            const glm::dvec3 gaze = glm::normalize(iris / double(ni) - centre);
            EXPECT_GT(glm::dot(gaze, fr.z), 0.95) << (left ? "left" : "right") << " eye";
            // the white shows round the iris: seen from the front, the sclera triangles left cover
            // a ring about the gaze but not its middle (the iris cap, ~30 degrees, is open)
            double nearest_deg = 180;
            bool ring = false;
            for (const auto& t : p.parts.triangles) {
                if (p.parts.kind[static_cast<std::size_t>(t[0])] != rig::PartKind::Sclera) continue;
                const glm::dvec3 m = (p.parts.rest[static_cast<std::size_t>(t[0])] + p.parts.rest[static_cast<std::size_t>(t[1])] +
                                      p.parts.rest[static_cast<std::size_t>(t[2])]) / 3.0;
                if (side * glm::dot(m - fr.origin, fr.x) <= 0) continue;
                const double deg = std::acos(std::clamp(glm::dot(glm::normalize(m - centre), gaze), -1.0, 1.0)) * 180 / M_PI;
                nearest_deg = std::min(nearest_deg, deg);
                ring = ring || deg < 45;
            }
            EXPECT_GT(nearest_deg, 20.0) << "the iris is open to view";
            EXPECT_TRUE(ring) << "sclera round the iris";
            // The opening is round: the sclera is cut on the cap's rim, not along its triangles.
            // Every edge that only one sclera triangle of this eye has, near the front, lies on the
            // rim (kIrisHalfAngleDeg from the gaze within kRimToleranceDeg), and they close a loop
            // (each of their corners has two of them).
            constexpr double kRimToleranceDeg = 1e-6;
            auto angle = [&](int v) {
                return std::acos(std::clamp(glm::dot(glm::normalize(p.parts.rest[static_cast<std::size_t>(v)] - centre), gaze), -1.0, 1.0)) * 180 / M_PI;
            };
            std::map<std::pair<int, int>, int> edges;
            for (const auto& t : p.parts.triangles) {
                if (p.parts.kind[static_cast<std::size_t>(t[0])] != rig::PartKind::Sclera ||
                    side * glm::dot(p.parts.rest[static_cast<std::size_t>(t[0])] - fr.origin, fr.x) <= 0)
                    continue;
                for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)])];
            }
            std::map<int, int> rim;
            for (const auto& [e, n] : edges)
                if (n == 1 && angle(e.first) < 60 && angle(e.second) < 60) {
                    EXPECT_NEAR(angle(e.first), rig::kIrisHalfAngleDeg, kRimToleranceDeg);
                    EXPECT_NEAR(angle(e.second), rig::kIrisHalfAngleDeg, kRimToleranceDeg);
                    ++rim[e.first], ++rim[e.second];
                }
            EXPECT_GT(rim.size(), 12u) << "the rim has its own vertices";
            for (const auto& [v, n] : rim) EXPECT_EQ(n, 2) << "rim vertex " << v;
        }
    }
}

}  // namespace
}  // namespace oris::library
