#include "rig/detail/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "rig/mouth_parts.h"
#include "rig/vocab/errors.h"

namespace oris::rig::detail {
namespace {

constexpr int kLeafSize = 4;
// A box is widened by this share of its diagonal and of its corners' magnitude: far above the
// rounding of the per-triangle arithmetic (~1e-16 relative), far below any spacing of triangles.
constexpr double kMarginFraction = 1e-7;
constexpr double kInf = std::numeric_limits<double>::infinity();

double box_distance(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi) {
    const glm::dvec3 d = glm::max(glm::max(lo - p, p - hi), glm::dvec3(0.0));
    return glm::length(d);
}

}  // namespace

glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return a + v * ab;
    }
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return a + w * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + w * (c - b);
    }
    const double denom = 1 / (va + vb + vc);
    const double v = vb * denom, w = vc * denom;
    return a + ab * v + ac * w;
}

TriangleBvh::TriangleBvh(std::vector<Triangle> triangles, const glm::dvec3& ray_dir)
    : triangles_(std::move(triangles)), dir_(ray_dir) {
    order_.resize(triangles_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    classify();
    if (!order_.empty()) {
        nodes_.reserve(2 * order_.size() / kLeafSize + 1);
        build(0, static_cast<int>(order_.size()));
    }
}

void TriangleBvh::update(std::vector<Triangle> triangles) {
    ORIS_CHECK(triangles.size() == triangles_.size(), "TriangleBvh::update: another number of triangles");
    triangles_ = std::move(triangles);
    classify();
    // children come after their parent: from the back, every child's box is fitted first
    for (auto n = nodes_.rbegin(); n != nodes_.rend(); ++n) fit_box(*n);
}

void TriangleBvh::classify() {
    const double dir_length = glm::length(dir_);
    grazing_.clear();
    grazes_.assign(triangles_.size(), 0);
    for (std::size_t i = 0; i < triangles_.size(); ++i) {
        const auto& t = triangles_[i];
        const glm::dvec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
        const double det = std::abs(glm::dot(dir_, glm::cross(e1, e2)));
        if (!(det > kGrazingSine * dir_length * glm::length(e1) * glm::length(e2))) {
            grazing_.push_back(static_cast<int>(i));
            grazes_[i] = 1;
        }
    }
}

void TriangleBvh::fit_box(Node& n) const {
    glm::dvec3 lo(kInf), hi(-kInf);
    if (n.count > 0) {
        for (int k = n.first; k < n.first + n.count; ++k)
            for (const auto& v : triangles_[static_cast<std::size_t>(order_[static_cast<std::size_t>(k)])])
                lo = glm::min(lo, v), hi = glm::max(hi, v);
    } else {
        for (const int c : {n.first, -n.count}) {
            // the children's boxes less their margins would do; with them it only grows the box
            lo = glm::min(lo, nodes_[static_cast<std::size_t>(c)].lo);
            hi = glm::max(hi, nodes_[static_cast<std::size_t>(c)].hi);
        }
    }
    const double margin =
        kMarginFraction * (glm::length(hi - lo) + std::max(glm::length(lo), glm::length(hi))) + 1e-300;
    n.lo = lo - glm::dvec3(margin);
    n.hi = hi + glm::dvec3(margin);
}

int TriangleBvh::build(int first, int count) {
    const int at = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    if (count <= kLeafSize) {
        nodes_[static_cast<std::size_t>(at)].first = first;
        nodes_[static_cast<std::size_t>(at)].count = count;
        fit_box(nodes_[static_cast<std::size_t>(at)]);
        return at;
    }
    // split at the median centre along the longest axis of the centres
    glm::dvec3 clo(kInf), chi(-kInf);
    for (int k = first; k < first + count; ++k) {
        const auto& t = triangles_[static_cast<std::size_t>(order_[static_cast<std::size_t>(k)])];
        const glm::dvec3 centre = (t[0] + t[1] + t[2]) / 3.0;
        clo = glm::min(clo, centre);
        chi = glm::max(chi, centre);
    }
    const glm::dvec3 extent = chi - clo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const int half = count / 2;
    std::vector<std::pair<double, int>> keyed(static_cast<std::size_t>(count));  // (3 x centre, triangle)
    for (int k = 0; k < count; ++k) {
        const int i = order_[static_cast<std::size_t>(first + k)];
        const auto& t = triangles_[static_cast<std::size_t>(i)];
        keyed[static_cast<std::size_t>(k)] = {t[0][axis] + t[1][axis] + t[2][axis], i};
    }
    std::nth_element(keyed.begin(), keyed.begin() + half, keyed.end());
    for (int k = 0; k < count; ++k) order_[static_cast<std::size_t>(first + k)] = keyed[static_cast<std::size_t>(k)].second;
    const int left = build(first, half);
    const int right = build(first + half, count - half);
    nodes_[static_cast<std::size_t>(at)].first = left;
    nodes_[static_cast<std::size_t>(at)].count = -right;  // < 0: inner node, -right child
    fit_box(nodes_[static_cast<std::size_t>(at)]);
    return at;
}

double TriangleBvh::nearest_distance(const glm::dvec3& p) const {
    double best = kInf;
    if (nodes_.empty()) return best;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
        if (box_distance(p, n.lo, n.hi) > best) continue;
        if (n.count > 0) {
            for (int k = n.first; k < n.first + n.count; ++k) {
                const auto& t = triangles_[static_cast<std::size_t>(order_[static_cast<std::size_t>(k)])];
                best = std::min(best, glm::length(p - closest_on_triangle(p, t[0], t[1], t[2])));
            }
            continue;
        }
        // the nearer child last (popped first)
        const int l = n.first, r = -n.count;
        const double dl = box_distance(p, nodes_[static_cast<std::size_t>(l)].lo, nodes_[static_cast<std::size_t>(l)].hi);
        const double dr = box_distance(p, nodes_[static_cast<std::size_t>(r)].lo, nodes_[static_cast<std::size_t>(r)].hi);
        if (dl <= dr) {
            stack[top++] = r;
            stack[top++] = l;
        } else {
            stack[top++] = l;
            stack[top++] = r;
        }
    }
    return best;
}

template <class Visit>
void TriangleBvh::along_ray(const glm::dvec3& o, Visit&& visit) const {
    for (int i : grazing_) visit(i);
    if (nodes_.empty()) return;
    const glm::dvec3 inv(1 / dir_.x, 1 / dir_.y, 1 / dir_.z);
    auto meets = [&](const Node& n) {  // slab test for t in [0, inf)
        double t0 = 0, t1 = kInf;
        for (int a = 0; a < 3; ++a) {
            if (dir_[a] == 0) {
                if (o[a] < n.lo[a] || o[a] > n.hi[a]) return false;
                continue;
            }
            double u = (n.lo[a] - o[a]) * inv[a], v = (n.hi[a] - o[a]) * inv[a];
            if (u > v) std::swap(u, v);
            t0 = std::max(t0, u);
            t1 = std::min(t1, v);
            if (t0 > t1) return false;
        }
        return true;
    };
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
        if (!meets(n)) continue;
        if (n.count > 0) {
            for (int k = n.first; k < n.first + n.count; ++k)
                if (const int i = order_[static_cast<std::size_t>(k)]; !grazes_[static_cast<std::size_t>(i)]) visit(i);
            continue;
        }
        stack[top++] = -n.count;
        stack[top++] = n.first;
    }
}

int TriangleBvh::crossings(const glm::dvec3& o) const {
    int n = 0;
    along_ray(o, [&](int i) {
        const auto& t = triangles_[static_cast<std::size_t>(i)];
        if (ray_triangle(o, dir_, t[0], t[1], t[2]) > 0) ++n;
    });
    return n;
}

TriangleBvh::Hit TriangleBvh::first_hit(const glm::dvec3& o) const {
    Hit best{kInf, -1};
    along_ray(o, [&](int i) {
        const auto& t = triangles_[static_cast<std::size_t>(i)];
        const double along = ray_triangle(o, dir_, t[0], t[1], t[2]);
        if (along > 0 && (along < best.along || (along == best.along && i < best.index))) best = {along, i};
    });
    return best;
}

}  // namespace oris::rig::detail
