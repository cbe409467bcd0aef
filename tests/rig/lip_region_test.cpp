// The lip region (rig::VertexLabels::region == 1) of every bundled face, and of a face rigged here
// for the first time (the MediaPipe mesh subdivided twice and reshaped), is the surface bounded by
// the vermilion border: the curve through the outer-lip landmarks 48-59 (docs/model.md 2.4).

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "rig/lip_regions.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

// A boundary vertex of the region (a lip vertex with a skin neighbour) lies no farther inside the
// border curve than this (face scales) or than its edge to that neighbour, whichever is longer:
// the region reaches the curve everywhere to within one mesh edge, no skin notch runs into it.
// ~1.8 mm at s = 89 mm, a third of a lip's height; MediaPipe's lip edges are up to 4 mm long.
constexpr double kBoundaryToCurveFraction = 0.02;

struct Labelled {
    std::string name;
    Placement placed;
};

// A face nobody tuned for: MediaPipe's canonical face, each triangle split into 16, 8 % wider
// and 5 % shorter, placed from the same landmark vertex ids (subdivision keeps them first).
Placement new_face() {
    const auto dir = test::samples() / "mediapipe";
    auto mesh = subdivide_midpoint(subdivide_midpoint(
        read_mesh(dir / "canonical_face_model_open_mouth.obj", parse_unit("cm"))));
    for (auto& p : mesh.positions) p = {1.08 * p.x, 0.95 * p.y, p.z};
    const auto lm = read_landmarks(dir / "landmarks.json", mesh.vertex_count());
    PlaceOptions po;
    po.id = "mediapipe_subdivided";
    return place_rig(mesh, lm, po);
}

const Placement& placement(const std::string& name) {
    if (name != "new_face") return test::face(name).placed;
    static const Placement p = new_face();
    return p;
}

glm::dvec2 in_plane(const Frame& f, const glm::dvec3& p) {
    const glm::dvec3 d = p - f.origin;
    return {glm::dot(d, f.x), glm::dot(d, f.y)};
}

class LipRegion : public ::testing::TestWithParam<std::string> {};

TEST_P(LipRegion, IsTheSurfaceBoundedByTheVermilionBorder) {
    const auto& placed = placement(GetParam());
    const auto& rig = placed.rig;
    const auto& mesh = placed.mesh;
    const auto& rest = mesh.positions;
    const auto& region = rig.labels.region;
    const double s = rig.face_scale_mm;
    const auto border = vermilion_border(mesh, rig.landmarks, rig.frame);
    const double tol = kLipBorderToleranceFraction * s + 1e-9;
    auto is_lip = [&](int v) { return region[static_cast<std::size_t>(v)] == 1; };
    std::vector<std::set<int>> nbr(rest.size());
    const auto tris = triangulate(mesh);
    for (const auto& t : tris)
        for (int i = 0; i < 3; ++i) {
            nbr[static_cast<std::size_t>(t[i])].insert(t[(i + 1) % 3]);
            nbr[static_cast<std::size_t>(t[(i + 1) % 3])].insert(t[i]);
        }
    std::vector<char> in_lip_triangle(rest.size(), 0);
    for (const auto& t : tris)
        if (is_lip(t[0]) && is_lip(t[1]) && is_lip(t[2]))
            for (int v : t) in_lip_triangle[static_cast<std::size_t>(v)] = 1;

    std::vector<int> lips;
    double worst_outside = 0, worst_boundary = 0;
    for (std::size_t v = 0; v < rest.size(); ++v) {
        if (!is_lip(static_cast<int>(v))) continue;
        lips.push_back(static_cast<int>(v));
        const glm::dvec2 p = in_plane(rig.frame, rest[v]);
        const double d = distance_to_loop(p, border);
        const bool inside = inside_loop(p, border);
        if (!inside) worst_outside = std::max(worst_outside, d);
        // inside the curve, or on it within the tolerance
        EXPECT_TRUE(inside || d <= tol) << GetParam() << ": lip vertex " << v << " lies " << d
                                        << " mm outside the vermilion border";
        // no isolated vertex or one-vertex spike: each lip vertex is in an all-lip triangle
        EXPECT_TRUE(in_lip_triangle[v]) << GetParam() << ": lip vertex " << v << " is in no lip triangle";
        double edge = -1;  // the longest edge to a skin neighbour, in the face plane
        for (int w : nbr[v])
            if (region[static_cast<std::size_t>(w)] == 0)
                edge = std::max(edge, glm::length(in_plane(rig.frame, rest[static_cast<std::size_t>(w)]) - p));
        if (edge >= 0 && inside) {
            worst_boundary = std::max(worst_boundary, d);
            EXPECT_LE(d, std::max(kBoundaryToCurveFraction * s, edge))
                << GetParam() << ": boundary vertex " << v << " lies " << d << " mm inside the border";
        }
    }
    ASSERT_GT(lips.size(), 12u);
    // Skin in front of the depth limit never lies deep inside the curve (a skin notch or hole).
    const glm::dvec3 front = rest[static_cast<std::size_t>(rig.landmarks[62])];
    for (std::size_t v = 0; v < rest.size(); ++v) {
        if (region[v] != 0 || glm::dot(rest[v] - front, rig.frame.z) < -kLipDepthFraction * s) continue;
        const glm::dvec2 p = in_plane(rig.frame, rest[v]);
        if (inside_loop(p, border)) {
            EXPECT_LE(distance_to_loop(p, border), kBoundaryToCurveFraction * s)
                << GetParam() << ": skin vertex " << v << " lies deep inside the vermilion border";
        }
    }
    // The border landmarks and the lip line are lip.
    for (int p = 48; p <= 59; ++p) EXPECT_TRUE(is_lip(rig.landmarks[p])) << GetParam() << " landmark " << p;
    for (const auto* arc : {&rig.lip_line_upper, &rig.lip_line_lower})
        for (int v : *arc) EXPECT_TRUE(is_lip(v)) << GetParam() << " lip line vertex " << v;
    // Each lip is one piece along the mesh (the upper lip: lower-lip weight <= 1/2, the corners'
    // weight is 1/2 so they belong to both).
    for (int lower = 0; lower < 2; ++lower) {
        auto in_this_lip = [&](int v) {
            const double w = rig.labels.lower[static_cast<std::size_t>(v)];
            return is_lip(v) && (lower ? w >= 0.5 : w <= 0.5);
        };
        std::vector<int> members;
        for (int v : lips)
            if (in_this_lip(v)) members.push_back(v);
        ASSERT_FALSE(members.empty());
        std::set<int> seen{members.front()};
        std::vector<int> stack{members.front()};
        while (!stack.empty()) {
            const int v = stack.back();
            stack.pop_back();
            for (int w : nbr[static_cast<std::size_t>(v)])
                if (in_this_lip(w) && seen.insert(w).second) stack.push_back(w);
        }
        EXPECT_EQ(seen.size(), members.size())
            << GetParam() << ": the " << (lower ? "lower" : "upper") << " lip is not one piece";
    }
    std::cout << "[ lips     ] " << GetParam() << ": " << lips.size() << " lip vertices, farthest outside the "
              << "border " << worst_outside << " mm, boundary farthest inside " << worst_boundary << " mm\n";
}

INSTANTIATE_TEST_SUITE_P(Faces, LipRegion, ::testing::Values("mediapipe", "makehuman", "ict", "new_face"),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::rig
