// The lip region of every bundled face, each rigged here from its mesh and landmarks alone, is
// bounded by the vermilion border (the curve through the outer-lip landmarks 48-59).

#include <queue>
#include <set>

#include <gtest/gtest.h>

#include "rig/lip_regions.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

class LipRegion : public ::testing::TestWithParam<std::string> {};

TEST_P(LipRegion, IsBoundedByTheVermilionBorderWithoutSpikes) {
    const auto& f = test::face(GetParam());
    const auto& rig = f.rig();
    const auto& rest = f.mesh().positions;
    const auto border = vermilion_border(f.mesh(), rig.landmarks, rig.frame);
    const double tol = kLipBorderToleranceFraction * rig.face_scale_mm;
    std::set<int> line(rig.lip_line_upper.begin(), rig.lip_line_upper.end());
    line.insert(rig.lip_line_lower.begin(), rig.lip_line_lower.end());
    std::vector<int> lips;
    for (std::size_t v = 0; v < rest.size(); ++v) {
        if (rig.labels.region[v] != 1) continue;
        lips.push_back(static_cast<int>(v));
        const glm::dvec3 d = rest[v] - rig.frame.origin;
        const glm::dvec2 p(glm::dot(d, rig.frame.x), glm::dot(d, rig.frame.y));
        EXPECT_TRUE(inside_loop(p, border) || distance_to_loop(p, border) < tol + 1e-9)
            << GetParam() << ": lip vertex " << v << " lies " << distance_to_loop(p, border)
            << " mm outside the vermilion border";
    }
    ASSERT_GT(lips.size(), 12u);
    // Connected along the mesh, and no spike: every lip vertex has two lip neighbours at least.
    std::vector<std::set<int>> adj(rest.size());
    for (const auto& t : triangulate(f.mesh()))
        for (int i = 0; i < 3; ++i) {
            adj[static_cast<std::size_t>(t[i])].insert(t[(i + 1) % 3]);
            adj[static_cast<std::size_t>(t[(i + 1) % 3])].insert(t[i]);
        }
    auto is_lip = [&](int v) { return rig.labels.region[static_cast<std::size_t>(v)] == 1; };
    for (int v : lips) {
        int n = 0;
        for (int w : adj[static_cast<std::size_t>(v)]) n += is_lip(w) ? 1 : 0;
        EXPECT_GE(n, 2) << GetParam() << ": lip vertex " << v << " sticks out with " << n << " lip neighbours";
    }
    std::set<int> seen{lips.front()};
    std::queue<int> todo;
    todo.push(lips.front());
    while (!todo.empty()) {
        const int v = todo.front();
        todo.pop();
        for (int w : adj[static_cast<std::size_t>(v)])
            if (is_lip(w) && seen.insert(w).second) todo.push(w);
    }
    EXPECT_EQ(seen.size(), lips.size()) << GetParam() << ": the lip region is not one piece";
    // The region covers the lips: every outer-lip landmark and every lip-line vertex is lip.
    for (int p = 48; p <= 59; ++p) EXPECT_TRUE(is_lip(rig.landmarks[p])) << GetParam() << " landmark " << p;
    for (int v : line) EXPECT_TRUE(is_lip(v)) << GetParam() << " lip line vertex " << v;
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, LipRegion, ::testing::ValuesIn(test::rig_face_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace oris::rig
