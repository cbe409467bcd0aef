#include "rig/lip_regions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"
#include "rig/vocab/math.h"

namespace oris::rig {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Adjacency {
    std::vector<std::vector<int>> nbr;        // vertex -> neighbour vertices
    std::vector<std::vector<int>> vfaces;     // vertex -> incident faces
    std::map<std::pair<int, int>, std::vector<int>> edge_faces;
};

Adjacency build_adjacency(const Mesh& mesh) {
    Adjacency a;
    a.nbr.resize(mesh.positions.size());
    a.vfaces.resize(mesh.positions.size());
    for (int f = 0; f < mesh.face_count(); ++f) {
        const auto& fv = mesh.faces[static_cast<std::size_t>(f)];
        for (std::size_t k = 0; k < fv.size(); ++k) {
            const int u = fv[k], v = fv[(k + 1) % fv.size()];
            a.vfaces[static_cast<std::size_t>(u)].push_back(f);
            a.edge_faces[std::minmax(u, v)].push_back(f);
        }
    }
    for (const auto& [e, fs] : a.edge_faces) {
        a.nbr[static_cast<std::size_t>(e.first)].push_back(e.second);
        a.nbr[static_cast<std::size_t>(e.second)].push_back(e.first);
    }
    return a;
}

// Shortest edge path from a to b (Dijkstra on edge lengths); empty if unreachable.
std::vector<int> shortest_path(const Mesh& mesh, const Adjacency& adj, int a, int b) {
    const std::size_t n = mesh.positions.size();
    std::vector<double> dist(n, kInf);
    std::vector<int> prev(n, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    dist[static_cast<std::size_t>(a)] = 0;
    pq.push({0, a});
    while (!pq.empty()) {
        auto [d, u] = pq.top();
        pq.pop();
        if (d > dist[static_cast<std::size_t>(u)]) continue;
        if (u == b) break;
        for (int v : adj.nbr[static_cast<std::size_t>(u)]) {
            const double nd = d + glm::length(mesh.positions[static_cast<std::size_t>(u)] -
                                              mesh.positions[static_cast<std::size_t>(v)]);
            if (nd < dist[static_cast<std::size_t>(v)]) {
                dist[static_cast<std::size_t>(v)] = nd;
                prev[static_cast<std::size_t>(v)] = u;
                pq.push({nd, v});
            }
        }
    }
    if (dist[static_cast<std::size_t>(b)] == kInf) return {};
    std::vector<int> path;
    for (int v = b; v != -1; v = prev[static_cast<std::size_t>(v)]) path.push_back(v);
    std::reverse(path.begin(), path.end());
    return path;
}

glm::dvec3 centroid(const Mesh& mesh, int f) {
    glm::dvec3 c(0.0);
    const auto& fv = mesh.faces[static_cast<std::size_t>(f)];
    for (int v : fv) c += mesh.positions[static_cast<std::size_t>(v)];
    return c / static_cast<double>(fv.size());
}

// Even-odd point-in-polygon test in the frame's x-y plane.
bool inside_polygon(const glm::dvec2& p, const std::vector<glm::dvec2>& poly) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const auto& a = poly[i];
        const auto& b = poly[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
            in = !in;
    }
    return in;
}

glm::dvec2 in_plane(const Frame& fr, const glm::dvec3& p) {
    const glm::dvec3 d = p - fr.origin;
    return {glm::dot(d, fr.x), glm::dot(d, fr.y)};
}

}  // namespace

double distance_to_loop(const glm::dvec2& p, const std::vector<glm::dvec2>& loop) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
        const glm::dvec2 a = loop[j], ab = loop[i] - a;
        const double len2 = glm::dot(ab, ab);
        const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, glm::length(p - (a + t * ab)));
    }
    return best;
}

bool inside_loop(const glm::dvec2& p, const std::vector<glm::dvec2>& loop) { return inside_polygon(p, loop); }

std::vector<glm::dvec2> vermilion_border(const Mesh& mesh, const Landmarks& lm, const Frame& frame) {
    std::vector<glm::dvec2> k;
    for (int p = 48; p <= 59; ++p) {
        if (!lm.has(p)) throw InvalidInput("vermilion border: landmark " + std::to_string(p) + " is absent");
        k.push_back(in_plane(frame, mesh.positions[static_cast<std::size_t>(lm[p])]));
    }
    // Centripetal Catmull-Rom (alpha = 1/2; Yuksel, Schaefer & Keyser 2011): no cusps or
    // self-intersections between the landmarks.
    std::vector<glm::dvec2> out;
    const std::size_t n = k.size();
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 p0 = k[(i + n - 1) % n], p1 = k[i], p2 = k[(i + 1) % n], p3 = k[(i + 2) % n];
        auto knot = [](double t, const glm::dvec2& a, const glm::dvec2& b) {
            return t + std::max(std::sqrt(glm::length(b - a)), 1e-9);
        };
        const double t0 = 0, t1 = knot(t0, p0, p1), t2 = knot(t1, p1, p2), t3 = knot(t2, p2, p3);
        for (int j = 0; j < kVermilionSamplesPerSpan; ++j) {
            const double t = t1 + (t2 - t1) * j / kVermilionSamplesPerSpan;
            const glm::dvec2 a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
            const glm::dvec2 a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
            const glm::dvec2 a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
            const glm::dvec2 b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
            const glm::dvec2 b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
            out.push_back((t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2);
        }
    }
    return out;
}

namespace {

// The lips (region 1): the surface bounded by the vermilion border (docs/model.md 2.4, 7), grown
// along the mesh from the lip line and the outer-lip landmarks (on the curve) through the
// vertices that lie inside the border curve in the face plane (or on it within the tolerance,
// at the depth of the border) and no deeper than kLipDepthFraction behind P62, then cleaned: a vertex in no all-lip triangle (a spike or a
// one-vertex strip) is dropped, a skin vertex inside the curve whose neighbours are all lip (a
// hole) is filled, and only the pieces that hold a seed are kept.
void label_lips(const Mesh& mesh,
                const Adjacency& adj,
                const LipLine& line,
                const Landmarks& lm,
                const Frame& frame,
                double s,
                std::vector<unsigned char>& region) {
    const std::size_t n = mesh.positions.size();
    const auto border = vermilion_border(mesh, lm, frame);
    const double tol = kLipBorderToleranceFraction * s;
    const glm::dvec3 front = mesh.positions[static_cast<std::size_t>(lm[lm68::kInnerTop])];
    std::vector<char> seed(n, 0), candidate(n, 0), lip(n, 0);
    for (const auto* arc : {&line.upper, &line.lower})
        for (int v : *arc) seed[static_cast<std::size_t>(v)] = 1;
    for (int p = 48; p <= 59; ++p) seed[static_cast<std::size_t>(lm[p])] = 1;
    for (std::size_t v = 0; v < n; ++v) {
        if (region[v] != 0) continue;  // never the interior or the eyes
        const glm::dvec2 p = in_plane(frame, mesh.positions[v]);
        const bool deep = glm::dot(mesh.positions[v] - front, frame.z) < -kLipDepthFraction * s;
        // inside, or on the curve within the tolerance (a coarse mesh's contour vertices between
        // the landmarks: MediaPipe's lie up to 0.46 mm outside it) if as far forward as the
        // nearest border landmark: just outside the curve below P57, 4 mm behind it, is the
        // lower lip's underside, which turns forward when the jaw opens
        bool in = inside_loop(p, border);
        if (!in && !deep && distance_to_loop(p, border) <= tol) {
            int nearest = 48;
            for (int q = 49; q <= 59; ++q)
                if (glm::length(p - in_plane(frame, mesh.positions[static_cast<std::size_t>(lm[q])])) <
                    glm::length(p - in_plane(frame, mesh.positions[static_cast<std::size_t>(lm[nearest])])))
                    nearest = q;
            in = glm::dot(mesh.positions[v] - mesh.positions[static_cast<std::size_t>(lm[nearest])], frame.z) >
                 -kLipBandDepthFraction * s;
        }
        candidate[v] = !deep && in;
    }
    const auto tris = triangulate(mesh);
    std::vector<std::vector<int>> vtris(n);
    for (std::size_t t = 0; t < tris.size(); ++t)
        for (int v : tris[t]) vtris[static_cast<std::size_t>(v)].push_back(static_cast<int>(t));
    auto grow = [&] {  // keeps the lip vertices joined to a seed by lip vertices
        std::vector<char> kept(n, 0);
        std::vector<int> stack;
        for (std::size_t v = 0; v < n; ++v)
            if (seed[v] && lip[v]) {
                kept[v] = 1;
                stack.push_back(static_cast<int>(v));
            }
        while (!stack.empty()) {
            const int u = stack.back();
            stack.pop_back();
            for (int w : adj.nbr[static_cast<std::size_t>(u)])
                if (lip[static_cast<std::size_t>(w)] && !kept[static_cast<std::size_t>(w)]) {
                    kept[static_cast<std::size_t>(w)] = 1;
                    stack.push_back(w);
                }
        }
        lip.swap(kept);
    };
    for (std::size_t v = 0; v < n; ++v) lip[v] = seed[v] || candidate[v];
    grow();
    for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t v = 0; v < n; ++v) {
            if (!lip[v] || seed[v]) continue;
            const bool in_lip_triangle = std::any_of(vtris[v].begin(), vtris[v].end(), [&](int t) {
                const auto& tri = tris[static_cast<std::size_t>(t)];
                return lip[static_cast<std::size_t>(tri[0])] && lip[static_cast<std::size_t>(tri[1])] &&
                       lip[static_cast<std::size_t>(tri[2])];
            });
            if (!in_lip_triangle) {
                lip[v] = 0;
                changed = true;
            }
        }
        for (std::size_t v = 0; v < n; ++v) {
            if (lip[v] || !candidate[v] || adj.nbr[v].empty()) continue;
            if (std::all_of(adj.nbr[v].begin(), adj.nbr[v].end(), [&](int w) { return lip[static_cast<std::size_t>(w)]; })) {
                lip[v] = 1;
                changed = true;
            }
        }
        if (changed) grow();
    }
    for (std::size_t v = 0; v < n; ++v)
        if (lip[v]) region[v] = 1;
}

}  // namespace

LipLine find_lip_line(const Mesh& mesh,
                      const Landmarks& lm,
                      const Frame& frame,
                      const std::optional<std::vector<int>>& explicit_loop) {
    const Adjacency adj = build_adjacency(mesh);
    LipLine line;
    const int c60 = lm[lm68::kInnerCornerR], c64 = lm[lm68::kInnerCornerL];
    if (explicit_loop) {
        const auto& loop = *explicit_loop;
        if (loop.size() < 4) throw InvalidInput("lip line: a loop needs at least 4 vertices");
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const int v = loop[i];
            if (v < 0 || v >= mesh.vertex_count())
                throw InvalidInput("lip line: vertex " + std::to_string(v) + " (entry " +
                                   std::to_string(i) + ") is out of range");
            const int w = loop[(i + 1) % loop.size()];
            if (v != w && !adj.edge_faces.count(std::minmax(v, w)))
                throw InvalidInput("lip line: vertices " + std::to_string(v) + " and " +
                                   std::to_string(w) + " (entries " + std::to_string(i) + ", " +
                                   std::to_string((i + 1) % loop.size()) +
                                   ") are not joined by an edge; the lip line must be an edge loop");
        }
        // Corners: the landmarks if they lie on the loop, else the loop's lateral extremes.
        auto pos = [&](int v) { return std::find(loop.begin(), loop.end(), v) - loop.begin(); };
        std::ptrdiff_t i60 = pos(c60), i64 = pos(c64);
        if (i60 == static_cast<std::ptrdiff_t>(loop.size()) || i64 == static_cast<std::ptrdiff_t>(loop.size())) {
            auto x = [&](int v) { return in_plane(frame, mesh.positions[static_cast<std::size_t>(v)]).x; };
            i60 = std::min_element(loop.begin(), loop.end(), [&](int a, int b) { return x(a) < x(b); }) - loop.begin();
            i64 = std::max_element(loop.begin(), loop.end(), [&](int a, int b) { return x(a) < x(b); }) - loop.begin();
        }
        const auto n = static_cast<std::ptrdiff_t>(loop.size());
        std::vector<int> arc1, arc2;
        for (std::ptrdiff_t k = i60;; k = (k + 1) % n) {
            arc1.push_back(loop[static_cast<std::size_t>(k)]);
            if (k == i64) break;
        }
        for (std::ptrdiff_t k = i60;; k = (k - 1 + n) % n) {
            arc2.push_back(loop[static_cast<std::size_t>(k)]);
            if (k == i64) break;
        }
        auto mean_y = [&](const std::vector<int>& arc) {
            double s = 0;
            for (int v : arc) s += in_plane(frame, mesh.positions[static_cast<std::size_t>(v)]).y;
            return s / static_cast<double>(arc.size());
        };
        line.upper = mean_y(arc1) >= mean_y(arc2) ? arc1 : arc2;
        line.lower = mean_y(arc1) >= mean_y(arc2) ? arc2 : arc1;
    } else {
        auto chain = [&](std::initializer_list<int> points) {
            std::vector<int> out;
            int prev = -1;
            for (int p : points) {
                const int v = lm[p];
                if (prev >= 0 && v != prev) {
                    auto seg = shortest_path(mesh, adj, prev, v);
                    if (seg.empty())
                        throw InvalidInput("lip line: no path along the mesh from landmark vertex " +
                                           std::to_string(prev) + " to " + std::to_string(v) +
                                           " (inner-lip landmarks 60-67 must lie on one connected lip "
                                           "surface; pass --lip-line to name the loop)");
                    out.insert(out.end(), seg.begin() + (out.empty() ? 0 : 1), seg.end());
                } else if (prev < 0) {
                    out.push_back(v);
                }
                prev = v;
            }
            return out;
        };
        line.upper = chain({60, 61, 62, 63, 64});
        line.lower = chain({60, 67, 66, 65, 64});
    }
    if (line.upper.size() < 3 || line.lower.size() < 3)
        throw InvalidInput("lip line: the inner-lip contour has fewer than 3 vertices per lip; "
                           "no identifiable lip line");
    if (line.upper.front() != line.lower.front() || line.upper.back() != line.lower.back())
        throw InvalidInput("lip line: the upper and lower arcs do not meet at the corners");
    std::set<int> up(line.upper.begin() + 1, line.upper.end() - 1);
    int shared = 0;
    for (std::size_t k = 1; k + 1 < line.lower.size(); ++k) shared += up.count(line.lower[k]) ? 1 : 0;
    line.fused = shared > 0;  // fused along those vertices (the rest may be open)
    return line;
}

std::vector<LipCutVertex> cut_lip_line(Mesh& mesh, LipLine& line, Landmarks& lm, const Frame& frame) {
    std::vector<LipCutVertex> cuts;
    if (!line.fused) return cuts;
    const Adjacency adj = build_adjacency(mesh);
    const std::set<int> lower_set(line.lower.begin() + 1, line.lower.end() - 1);
    const auto& path = line.upper;
    std::map<int, int> copy_of;
    for (std::size_t k = 1; k + 1 < path.size(); ++k) {
        const int v = path[k];
        if (!lower_set.count(v)) continue;  // this stretch of the lips is open already
        const int prev = path[k - 1], next = path[k + 1];
        const auto& fs = adj.vfaces[static_cast<std::size_t>(v)];
        // Group the faces around v into fans joined across edges (v, w) that are not on the
        // contact line; the line's two edges at v separate the upper fan from the lower one.
        std::vector<int> parent(fs.size());
        std::iota(parent.begin(), parent.end(), 0);
        std::function<int(int)> find = [&](int i) {
            return parent[static_cast<std::size_t>(i)] == i ? i : parent[static_cast<std::size_t>(i)] = find(parent[static_cast<std::size_t>(i)]);
        };
        auto neighbours_of_v = [&](const std::vector<int>& f) {
            const auto it = std::find(f.begin(), f.end(), v);
            const std::size_t iv = static_cast<std::size_t>(it - f.begin());
            return std::array<int, 2>{f[(iv + 1) % f.size()], f[(iv + f.size() - 1) % f.size()]};
        };
        for (std::size_t i = 0; i < fs.size(); ++i)
            for (std::size_t j = i + 1; j < fs.size(); ++j) {
                const auto a = neighbours_of_v(mesh.faces[static_cast<std::size_t>(fs[i])]);
                const auto b = neighbours_of_v(mesh.faces[static_cast<std::size_t>(fs[j])]);
                for (int w : a)
                    if (w != prev && w != next && (w == b[0] || w == b[1]))
                        parent[static_cast<std::size_t>(find(static_cast<int>(i)))] = find(static_cast<int>(j));
            }
        std::map<int, std::vector<int>> fans;
        for (std::size_t i = 0; i < fs.size(); ++i) fans[find(static_cast<int>(i))].push_back(fs[i]);
        if (fans.size() < 2)
            throw InvalidInput("lip line: vertex " + std::to_string(v) +
                               " has the lips on one side only; cannot cut the mesh open there");
        // The lower fan is the one whose faces lie lowest relative to v.
        const glm::dvec3 pv = mesh.positions[static_cast<std::size_t>(v)];
        double best = kInf;
        std::vector<int> lower;
        for (auto& [root, faces] : fans) {
            double y = 0;
            for (int f : faces) y += glm::dot(centroid(mesh, f) - pv, frame.y);
            y /= static_cast<double>(faces.size());
            if (y < best) {
                best = y;
                lower = faces;
            }
        }
        const int copy = mesh.vertex_count();
        mesh.positions.push_back(pv);
        for (int f : lower)
            for (int& w : mesh.faces[static_cast<std::size_t>(f)])
                if (w == v) w = copy;
        copy_of[v] = copy;
        cuts.push_back({v, lower});
    }
    for (std::size_t k = 1; k + 1 < line.lower.size(); ++k) {
        int& v = line.lower[k];
        if (copy_of.count(v)) v = copy_of[v];
    }
    for (int p : {65, 66, 67}) {
        auto& v = lm.vertex[static_cast<std::size_t>(p)];
        if (copy_of.count(v)) v = copy_of[v];
    }
    line.fused = false;
    return cuts;
}

VertexLabels label_vertices(const Mesh& mesh,
                            const LipLine& line,
                            const Landmarks& lm,
                            const Frame& frame,
                            double corner_radius_mm) {
    const std::size_t n = mesh.positions.size();
    const Adjacency adj = build_adjacency(mesh);
    VertexLabels L;
    L.lower.assign(n, 0.0);
    L.excluded.assign(n, 0);
    L.region.assign(n, 0);
    const int corner_a = line.upper.front(), corner_b = line.upper.back();

    // Lip-line arc membership.
    std::vector<signed char> arc(n, 0);  // +1 upper, -1 lower
    for (std::size_t k = 1; k + 1 < line.upper.size(); ++k) arc[static_cast<std::size_t>(line.upper[k])] = 1;
    for (std::size_t k = 1; k + 1 < line.lower.size(); ++k) arc[static_cast<std::size_t>(line.lower[k])] = -1;

    // 1. Mouth interior: faces behind the lip line, reached from the inner face of each line
    //    edge without crossing the line. A fill that leaks round to the outside is no interior.
    std::set<std::pair<int, int>> line_edges;
    for (const auto* a : {&line.upper, &line.lower})
        for (std::size_t k = 0; k + 1 < a->size(); ++k) line_edges.insert(std::minmax((*a)[k], (*a)[k + 1]));
    std::vector<char> face_state(mesh.faces.size(), 0);  // 1 inner seed/filled, 2 outer
    std::vector<int> stack;
    for (const auto& e : line_edges) {
        auto it = adj.edge_faces.find(e);
        if (it == adj.edge_faces.end() || it->second.size() != 2) continue;
        const glm::dvec3 m = 0.5 * (mesh.positions[static_cast<std::size_t>(e.first)] +
                                    mesh.positions[static_cast<std::size_t>(e.second)]);
        const int f0 = it->second[0], f1 = it->second[1];
        const double z0 = glm::dot(centroid(mesh, f0) - m, frame.z);
        const double z1 = glm::dot(centroid(mesh, f1) - m, frame.z);
        const int inner = z0 < z1 ? f0 : f1, outer = z0 < z1 ? f1 : f0;
        face_state[static_cast<std::size_t>(outer)] = 2;
        if (face_state[static_cast<std::size_t>(inner)] == 0) {
            face_state[static_cast<std::size_t>(inner)] = 1;
            stack.push_back(inner);
        }
    }
    bool leaked = false;
    std::size_t filled = stack.size();
    while (!stack.empty() && !leaked) {
        const int f = stack.back();
        stack.pop_back();
        const auto& fv = mesh.faces[static_cast<std::size_t>(f)];
        for (std::size_t k = 0; k < fv.size(); ++k) {
            const auto e = std::minmax(fv[k], fv[(k + 1) % fv.size()]);
            if (line_edges.count(e)) continue;
            for (int g : adj.edge_faces.at(e)) {
                if (face_state[static_cast<std::size_t>(g)] == 2) leaked = true;
                if (face_state[static_cast<std::size_t>(g)] != 0) continue;
                face_state[static_cast<std::size_t>(g)] = 1;
                stack.push_back(g);
                ++filled;
            }
        }
    }
    if (leaked || filled > mesh.faces.size() * 35 / 100) std::fill(face_state.begin(), face_state.end(), 0);
    std::vector<char> interior(n, 0);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
        if (face_state[f] == 1)
            for (int v : mesh.faces[f])
                if (!arc[static_cast<std::size_t>(v)] && v != corner_a && v != corner_b) interior[static_cast<std::size_t>(v)] = 1;

    // 2. Side by geodesic distance to the two arcs; corners and interior block the way so a
    //    side cannot leak round a corner or through the mouth.
    std::vector<double> dist(n, kInf);
    std::vector<signed char> side(n, 0);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    for (std::size_t v = 0; v < n; ++v)
        if (arc[v]) {
            dist[v] = 0;
            side[v] = arc[v];
            pq.push({0.0, static_cast<int>(v)});
        }
    while (!pq.empty()) {
        auto [d, u] = pq.top();
        pq.pop();
        if (d > dist[static_cast<std::size_t>(u)]) continue;
        for (int v : adj.nbr[static_cast<std::size_t>(u)]) {
            if (v == corner_a || v == corner_b || interior[static_cast<std::size_t>(v)]) continue;
            const double nd = d + glm::length(mesh.positions[static_cast<std::size_t>(u)] -
                                              mesh.positions[static_cast<std::size_t>(v)]);
            if (nd < dist[static_cast<std::size_t>(v)]) {
                dist[static_cast<std::size_t>(v)] = nd;
                side[static_cast<std::size_t>(v)] = side[static_cast<std::size_t>(u)];
                pq.push({nd, v});
            }
        }
    }
    // Unreached vertices (interior, separate parts) take their side from the lip line's height.
    std::vector<glm::dvec2> lip_pts;
    for (int v : line.upper) lip_pts.push_back(in_plane(frame, mesh.positions[static_cast<std::size_t>(v)]));
    for (int v : line.lower) lip_pts.push_back(in_plane(frame, mesh.positions[static_cast<std::size_t>(v)]));
    const glm::dvec2 ca = in_plane(frame, mesh.positions[static_cast<std::size_t>(corner_a)]);
    const glm::dvec2 cb = in_plane(frame, mesh.positions[static_cast<std::size_t>(corner_b)]);
    auto line_height = [&](double x) {  // mid-line between the arcs, straight past the corners
        const double t = std::clamp((x - ca.x) / (cb.x - ca.x), 0.0, 1.0);
        const double x0 = ca.x + t * (cb.x - ca.x);
        double lo = kInf, hi = -kInf;
        for (int s = 0; s < 2; ++s) {
            const auto& a = s == 0 ? line.upper : line.lower;
            for (std::size_t k = 0; k + 1 < a.size(); ++k) {
                const glm::dvec2 p = in_plane(frame, mesh.positions[static_cast<std::size_t>(a[k])]);
                const glm::dvec2 q = in_plane(frame, mesh.positions[static_cast<std::size_t>(a[k + 1])]);
                if ((p.x - x0) * (q.x - x0) > 0) continue;
                const double u = std::abs(q.x - p.x) < 1e-12 ? 0.0 : (x0 - p.x) / (q.x - p.x);
                const double y = p.y + u * (q.y - p.y);
                lo = std::min(lo, y);
                hi = std::max(hi, y);
            }
        }
        if (lo == kInf) return ca.y + t * (cb.y - ca.y);
        return 0.5 * (lo + hi);
    };
    for (std::size_t v = 0; v < n; ++v) {
        if (side[v] == 0) {
            const glm::dvec2 p = in_plane(frame, mesh.positions[v]);
            side[v] = p.y >= line_height(p.x) ? 1 : -1;
        }
        L.lower[v] = side[v] < 0 ? 1.0 : 0.0;
    }
    // 3. Corner ramp: within corner_radius of a corner the weight blends toward 1/2, so muscles
    //    of one lip fade out smoothly instead of creasing the skin at the corner.
    for (std::size_t v = 0; v < n; ++v) {
        const double d = std::min(glm::length(mesh.positions[v] - mesh.positions[static_cast<std::size_t>(corner_a)]),
                                  glm::length(mesh.positions[v] - mesh.positions[static_cast<std::size_t>(corner_b)]));
        if (d < corner_radius_mm) {
            const double t = smoothstep(0.0, corner_radius_mm, d);
            L.lower[v] = 0.5 + t * (L.lower[v] - 0.5);
        }
    }

    // 4. Regions: interior, eyes (inside the eyelid polygons), lips (inside the outer lip contour).
    auto polygon = [&](int first, int last) {
        std::vector<glm::dvec2> poly;
        for (int p = first; p <= last; ++p)
            if (lm.has(p)) poly.push_back(in_plane(frame, mesh.positions[static_cast<std::size_t>(lm[p])]));
        return poly;
    };
    const auto eye_r = polygon(36, 41), eye_l = polygon(42, 47);
    const glm::dvec3 eye_front = 0.5 * (mesh.positions[static_cast<std::size_t>(lm[36])] +
                                        mesh.positions[static_cast<std::size_t>(lm[45])]);
    const double s = glm::length(mesh.positions[static_cast<std::size_t>(lm[36])] -
                                 mesh.positions[static_cast<std::size_t>(lm[45])]);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::dvec2 p = in_plane(frame, mesh.positions[v]);
        if (interior[v]) {
            L.region[v] = 2;
            L.excluded[v] = 1;
            continue;
        }
        const bool front_of_eyes = glm::dot(mesh.positions[v] - eye_front, frame.z) > -0.15 * s;
        const bool on_eye_ring = [&] {
            for (int q = 36; q <= 47; ++q)
                if (lm[q] == static_cast<int>(v)) return true;
            return false;
        }();
        if (!on_eye_ring && front_of_eyes && ((eye_r.size() == 6 && inside_polygon(p, eye_r)) ||
                                              (eye_l.size() == 6 && inside_polygon(p, eye_l)))) {
            L.region[v] = 3;
            L.excluded[v] = 1;
            continue;
        }
    }
    label_lips(mesh, adj, line, lm, frame, s, L.region);
    return L;
}

}  // namespace oris::rig
