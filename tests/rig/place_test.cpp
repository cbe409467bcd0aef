// Rig placement on both bundled faces, and the lip cut on a mesh whose lips are welded shut.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "rig/lip_regions.h"
#include "rig/measure.h"
#include "rig/place.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

constexpr double kOrthoTol = 1e-9;

class PlaceTest : public ::testing::TestWithParam<std::string> {
protected:
    const test::Face& f() const { return test::face(GetParam()); }
};

TEST_P(PlaceTest, FrameIsOrthonormalAndFacesForward) {
    const auto& fr = f().rig().frame;
    EXPECT_NEAR(glm::length(fr.x), 1.0, kOrthoTol);
    EXPECT_NEAR(glm::length(fr.y), 1.0, kOrthoTol);
    EXPECT_NEAR(glm::dot(fr.x, fr.y), 0.0, kOrthoTol);
    EXPECT_NEAR(glm::length(glm::cross(fr.x, fr.y) - fr.z), 0.0, kOrthoTol);
    // Both bundled meshes are modelled +y up, +z forward.
    EXPECT_GT(fr.z.z, 0.95);
    EXPECT_GT(fr.y.y, 0.95);
    // An adult face: eye corners 80-110 mm apart.
    EXPECT_GT(f().rig().face_scale_mm, 80.0);
    EXPECT_LT(f().rig().face_scale_mm, 110.0);
}

TEST_P(PlaceTest, AllMusclesArePlacedWithSaneGeometry) {
    const auto& r = f().rig();
    ASSERT_EQ(r.linear.size(), 24u);
    for (std::size_t i = 0; i < r.linear.size(); ++i) {
        const auto& m = r.linear[i];
        SCOPED_TRACE(m.name);
        EXPECT_EQ(m.name, kActuatorNames[i + kFirstLinearId]);
        EXPECT_GT(m.gain_mm, 0.0);
        EXPECT_LT(m.gain_mm * m.clamp[1], 0.64 * m.falloff_start_mm);
        EXPECT_NEAR(m.falloff_start_mm, glm::length(m.insertion - m.attachment), 1e-9);
        EXPECT_GT(m.falloff_finish_mm, m.falloff_start_mm);
        // Left muscles on the subject's left (+x), right ones on the right.
        const double x = glm::dot(m.insertion - r.orbicularis.centre, r.frame.x);
        if (m.side == Side::Left) { EXPECT_GT(x, 0.0); }
        if (m.side == Side::Right) { EXPECT_LT(x, 0.0); }
    }
    // The corner muscles insert near the mouth corners.
    const auto& P = f().mesh().positions;
    const glm::dvec3 c48 = P[static_cast<std::size_t>(r.landmarks[48])], c54 = P[static_cast<std::size_t>(r.landmarks[54])];
    for (int id : {8, 10}) EXPECT_LT(glm::length(r.linear[static_cast<std::size_t>(id - 2)].insertion - c54), 0.06 * r.face_scale_mm);
    for (int id : {9, 11}) EXPECT_LT(glm::length(r.linear[static_cast<std::size_t>(id - 2)].insertion - c48), 0.06 * r.face_scale_mm);
}

TEST_P(PlaceTest, PlacedMusclesMirrorEachOther) {
    const auto& r = f().rig();
    const glm::dvec3 o = f().mesh().positions[static_cast<std::size_t>(r.landmarks[30])];
    auto mirror = [&](glm::dvec3 p) { return p - 2.0 * glm::dot(p - o, r.frame.x) * r.frame.x; };
    for (std::size_t i = 0; i + 1 < r.linear.size(); i += 2) {
        SCOPED_TRACE(r.linear[i].name);
        EXPECT_LT(glm::length(mirror(r.linear[i].insertion) - r.linear[i + 1].insertion), 0.5);
        EXPECT_LT(glm::length(mirror(r.linear[i].attachment) - r.linear[i + 1].attachment), 0.5);
        EXPECT_NEAR(r.linear[i].gain_mm, r.linear[i + 1].gain_mm, 0.05);
    }
}

TEST_P(PlaceTest, LipArcsSeparateTheLips) {
    const auto& r = f().rig();
    EXPECT_EQ(r.lip_line_upper.front(), r.lip_line_lower.front());
    EXPECT_EQ(r.lip_line_upper.back(), r.lip_line_lower.back());
    std::set<int> up(r.lip_line_upper.begin() + 1, r.lip_line_upper.end() - 1);
    for (std::size_t k = 1; k + 1 < r.lip_line_lower.size(); ++k) EXPECT_FALSE(up.count(r.lip_line_lower[k]));
    // Upper-lip landmarks are labelled upper, lower-lip ones lower.
    for (int p : {50, 51, 52, 61, 62, 63}) EXPECT_EQ(r.labels.lower[static_cast<std::size_t>(r.landmarks[p])], 0.0) << p;
    for (int p : {56, 57, 58, 65, 66, 67, 8}) EXPECT_EQ(r.labels.lower[static_cast<std::size_t>(r.landmarks[p])], 1.0) << p;
    for (int p : {36, 45, 30, 27}) EXPECT_EQ(r.labels.lower[static_cast<std::size_t>(r.landmarks[p])], 0.0) << p;
}

TEST_P(PlaceTest, PlacementIsDeterministic) {
    const auto again = test::place_bundled(f().spec);
    ASSERT_EQ(again.rig.linear.size(), f().rig().linear.size());
    for (std::size_t i = 0; i < again.rig.linear.size(); ++i)
        EXPECT_EQ(again.rig.linear[i].insertion, f().rig().linear[i].insertion);
    EXPECT_EQ(again.rig.jaw.weight_values, f().rig().jaw.weight_values);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, PlaceTest, ::testing::ValuesIn(test::rig_face_names()),
                         [](const auto& param_info) { return param_info.param; });

// The MediaPipe face with its inner lips welded shut: each lower inner-lip vertex merged into
// its upper partner. Placement must cut the mesh open again, appending the copies.
TEST(LipCut, WeldedLipsAreCutOpenAndTheCopiesAppended) {
    const auto dir = test::samples() / "mediapipe";
    Mesh mesh = read_mesh(dir / "canonical_face_model_open_mouth.obj", parse_unit("cm"));
    const auto lm = read_landmarks(dir / "landmarks.json", mesh.vertex_count());
    const auto& open = test::face("mediapipe");
    // Pair lower-arc vertices with upper-arc ones by position along x.
    const auto& up = open.rig().lip_line_upper;
    const auto& lo = open.rig().lip_line_lower;
    ASSERT_EQ(up.size(), lo.size()) << "the MediaPipe inner contour has as many upper as lower vertices";
    // Weld all but the vertex next to each corner (welding those would fold the corner's
    // triangles onto each other): the lips are fused in the middle, open at the corners.
    std::map<int, int> weld;  // lower -> upper
    for (std::size_t k = 2; k + 2 < lo.size(); ++k) weld[lo[k]] = up[k];
    Mesh welded = mesh;
    for (auto& f : welded.faces)
        for (int& v : f)
            if (weld.count(v)) v = weld[v];
    for (auto& [l, u] : weld) welded.positions[static_cast<std::size_t>(l)] = welded.positions[static_cast<std::size_t>(u)];

    Landmarks wlm = lm;
    for (int p : {65, 66, 67}) wlm.vertex[static_cast<std::size_t>(p)] = weld.count(lm[p]) ? weld[lm[p]] : lm[p];

    // The contact as a loop: the upper arc, then the lower arc back (on the welded ids), so the
    // fused stretch is visited twice; tracing through the landmarks alone is ambiguous there.
    std::vector<int> loop(up.begin(), up.end());
    for (std::size_t k = lo.size() - 2; k >= 1; --k) loop.push_back(weld.count(lo[k]) ? weld[lo[k]] : lo[k]);
    PlaceOptions po;
    po.id = "welded";
    po.lip_line = loop;
    const auto placed = place_rig(welded, wlm, po);
    EXPECT_EQ(placed.rig.lip_cut.size(), weld.size());
    EXPECT_EQ(placed.mesh.vertex_count(), welded.vertex_count() + static_cast<int>(weld.size()));
    // The original vertices keep their order and positions.
    for (int v = 0; v < welded.vertex_count(); ++v)
        ASSERT_EQ(placed.mesh.positions[static_cast<std::size_t>(v)], welded.positions[static_cast<std::size_t>(v)]);
    // Lower-lip landmarks now sit on the copies, and the lips part when the jaw opens.
    for (int p : {65, 66, 67}) EXPECT_GE(placed.rig.landmarks[p], welded.vertex_count()) << p;
    const Deformer d(placed.rig, placed.mesh);
    Activations a;
    a[kJawId] = 1.0;
    const auto dims = measure_lips(placed.rig, d.pose(a), placed.mesh.positions);
    EXPECT_GT(*dims[LipDim::Openness], 5.0);
    // Re-applying the recorded cut to the welded mesh gives the same mesh.
    const Mesh again = apply_lip_cut(welded, placed.rig);
    EXPECT_EQ(again.faces, placed.mesh.faces);
}

TEST(PlaceErrors, MissingLandmarkAndMirroredFacesAreRefused) {
    const auto dir = test::samples() / "mediapipe";
    const Mesh mesh = read_mesh(dir / "canonical_face_model_open_mouth.obj", parse_unit("cm"));
    auto lm = read_landmarks(dir / "landmarks.json", mesh.vertex_count());
    PlaceOptions po;
    auto missing = lm;
    missing.vertex[62] = -1;
    try {
        place_rig(mesh, missing, po);
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("62"), std::string::npos) << e.what();
    }
    auto swapped = lm;
    for (int p = 0; p < lm68::kCount; ++p) swapped.vertex[static_cast<std::size_t>(p)] = lm[lm68::kMirror[static_cast<std::size_t>(p)]];
    EXPECT_THROW(place_rig(mesh, swapped, po), InvalidInput);
    // A lip line that is not an edge loop.
    po.lip_line = std::vector<int>{lm[48], lm[8], lm[30], lm[54]};
    EXPECT_THROW(place_rig(mesh, lm, po), InvalidInput);
}

// The defect of issue 16: landmarks that all coincide were refused without naming the file.
TEST(PlaceErrors, CoincidentLandmarksAreRefusedNamingTheFile) {
    const auto dir = test::samples() / "mediapipe";
    const Mesh mesh = read_mesh(dir / "canonical_face_model_open_mouth.obj", parse_unit("cm"));
    Landmarks all_one;
    all_one.vertex.fill(7);
    PlaceOptions po;
    po.landmarks_name = "same_point_landmarks.json";
    try {
        place_rig(mesh, all_one, po);
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("same_point_landmarks.json: ", 0), 0u) << m;
        EXPECT_NE(m.find("coincide"), std::string::npos) << m;
    }
}

}  // namespace
}  // namespace oris::rig
