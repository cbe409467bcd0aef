#pragma once
//! \file A bounding-volume hierarchy over a set of triangles, for the mouth parts' placement
//! (rig/mouth_parts.h): the nearest triangle's distance, the crossings of a ray and a ray's first
//! hit, each the exact answer of the brute-force loop over every triangle (the same per-triangle
//! arithmetic; a box is left out only when it is farther than the best distance so far, or the
//! ray misses it, by a margin far above the rounding of that arithmetic).
//!
//! Rays go along one direction fixed at construction. A triangle nearly parallel to it (Möller-
//! Trumbore's determinant, |dir . (e1 x e2)|, below kGrazingSine of |dir| |e1| |e2|) is tested
//! on every ray: its computed crossing can lie far from the triangle.

#include <array>
#include <vector>

#include <glm/glm.hpp>

namespace oris::rig::detail {

//! The point of triangle (a, b, c) nearest to p (Ericson, Real-Time Collision Detection 5.1.5).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

class TriangleBvh {
public:
    using Triangle = std::array<glm::dvec3, 3>;
    static constexpr double kGrazingSine = 1e-6;

    //! The triangles in order (their index is their place in `triangles`); rays along `ray_dir`.
    TriangleBvh(std::vector<Triangle> triangles, const glm::dvec3& ray_dir);

    //! The same triangles moved (as many, in the same order): the boxes are recomputed about the
    //! tree's grouping (a refit; the answers stay exact, a grouping of triangles moved far apart
    //! only slower). \pre triangles.size() == size()
    void update(std::vector<Triangle> triangles);

    //! min over the triangles of |p - closest_on_triangle(p, a, b, c)|; infinity for none.
    double nearest_distance(const glm::dvec3& p) const;
    //! How many triangles ray_triangle(o, ray_dir, a, b, c) > 0 reports.
    int crossings(const glm::dvec3& o) const;
    //! The smallest ray_triangle(o, ray_dir, a, b, c) > 0 and its triangle (the lowest index of
    //! equal ones); {infinity, -1} when the ray meets none.
    struct Hit {
        double along;
        int index;
    };
    Hit first_hit(const glm::dvec3& o) const;

    std::size_t size() const { return triangles_.size(); }

private:
    struct Node {
        glm::dvec3 lo, hi;  // the box of its triangles, widened by the margin
        int first = 0;      // leaf: its triangles order_[first, first + count); inner: the left child
        int count = 0;      // > 0: a leaf; < 0: an inner node, -count the right child
    };
    int build(int first, int count);
    void fit_box(Node& n) const;  // the box of a leaf's triangles, or of an inner node's children
    void classify();              // the grazing triangles
    template <class Visit>
    void along_ray(const glm::dvec3& o, Visit&& visit) const;

    std::vector<Triangle> triangles_;
    glm::dvec3 dir_;
    std::vector<int> order_;              // every triangle, grouped by leaf
    std::vector<int> grazing_;            // tested on every ray
    std::vector<unsigned char> grazes_;   // per triangle: in grazing_ (the tree's rays skip it)
    std::vector<Node> nodes_;   // nodes_[0] the root
};

}  // namespace oris::rig::detail
