#include "rig/mouth_parts.h"

#include <numbers>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "rig/detail/triangle_bvh.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/math.h"
#include "rig/vocab/text.h"

namespace oris::rig {
namespace {

// Placement search: from this many face scales in front of the asset's position, the teeth go
// back in steps of at least this many mm until the lips clear them (at most one face scale).
constexpr double kMaxForwardFraction = 0.08;
constexpr double kSetbackStepMm = 0.25;
// Placement keeps this much clearance at rest, so that the muscles' small inward motions (the
// sphincter's draw, /f/'s lower lip) stay clear of the teeth too.
constexpr double kPlacementClearanceMm = 2 * kLipClearanceMm;
// Face vertices farther than this many face scales from the mouth centre are not checked.
constexpr double kCheckRadiusFraction = 0.6;
// The incisors are the teeth within this many face scales of the midline.
constexpr double kIncisorHalfWidthFraction = 0.04;
// Soft tissue over the gums: a gum vertex lies at least this many face scales behind the skin
// straight in front of it (~4.5 mm; the ICT head's own is deeper, MakeHuman's lower gum, the
// asset registered to its shallower lower face, lay ~2 mm under the labiomental skin and showed
// through it when the mentalis slid the skin up in sadness).
constexpr double kGumDepthFraction = 0.05;

// Tongue postures, in face scales (s ~ 90 mm): the alveolar ridge stands about 10 mm above and
// 8 mm behind the upper incisor edge; the back of the tongue rises ~8 mm to the palate for
// /k g/; open vowels drop it ~4.5 mm.
constexpr double kRidgeAboveEdge = 0.11, kRidgeBehindEdge = 0.09;
// /th/: the tip a little past the incisor edges (the jaw's turn takes it back again).
constexpr double kDentalPast = 0.09;
// /th/ moves the tongue's blade, not the floor of the mouth under it: the forward reach fades from
// full within kDentalBladeDepth face scales below the tip to none kDentalFloorDepth below it (the
// floor pushed forward with the tip would pass through the lower lip's inner surface).
constexpr double kDentalBladeDepth = 0.05, kDentalFloorDepth = 0.15;
constexpr double kBackRaise = 0.09, kLowDrop = 0.05, kLowBack = 0.015;
// The tongue body: lower-mouth vertices at least this far (horizontally) from every lower tooth.
constexpr double kTongueInner = 0.02, kTongueOuter = 0.06;

}  // namespace

void cut_iris_cap(MouthParts& parts, std::vector<int>& side, int eye, const glm::dvec3& centre, const glm::dvec3& gaze,
                  double cone) {
    auto inside = [&](const glm::dvec3& p) { return glm::dot(glm::normalize(p - centre), gaze) > cone; };
    std::map<std::pair<int, int>, int> crossings;
    auto crossing = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        if (const auto it = crossings.find(key); it != crossings.end()) return it->second;
        const glm::dvec3 pa = parts.rest[static_cast<std::size_t>(key.first)], pb = parts.rest[static_cast<std::size_t>(key.second)];
        const bool a_in = inside(pa);
        double t0 = 0, t1 = 1;  // inside(pa + t0 (pb - pa)) == a_in, inside(at t1) != a_in
        for (int k = 0; k < 48; ++k) {
            const double t = 0.5 * (t0 + t1);
            (inside(pa + t * (pb - pa)) == a_in ? t0 : t1) = t;
        }
        const int v = static_cast<int>(parts.rest.size());
        parts.rest.push_back(pa + 0.5 * (t0 + t1) * (pb - pa));
        parts.kind.push_back(PartKind::Sclera);
        parts.jaw.push_back(0);
        side.push_back(eye);
        crossings.emplace(key, v);
        return v;
    };
    std::vector<std::array<int, 3>> kept;
    kept.reserve(parts.triangles.size());
    for (const auto& t : parts.triangles) {
        const auto a = static_cast<std::size_t>(t[0]);
        if (side[a] != eye || parts.kind[a] != PartKind::Sclera) {
            kept.push_back(t);
            continue;
        }
        std::array<bool, 3> in{};
        for (int k = 0; k < 3; ++k) in[static_cast<std::size_t>(k)] = inside(parts.rest[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]);
        const int n = in[0] + in[1] + in[2];
        if (n == 0) {
            kept.push_back(t);
            continue;
        }
        if (n == 3) continue;
        // the corner on its own side of the rim first, the winding kept
        int k = 0;
        while (in[static_cast<std::size_t>(k)] == in[static_cast<std::size_t>((k + 1) % 3)] ||
               in[static_cast<std::size_t>(k)] == in[static_cast<std::size_t>((k + 2) % 3)])
            ++k;
        const int v0 = t[static_cast<std::size_t>(k)], v1 = t[static_cast<std::size_t>((k + 1) % 3)],
                  v2 = t[static_cast<std::size_t>((k + 2) % 3)];
        const int e01 = crossing(v0, v1), e20 = crossing(v2, v0);
        if (in[static_cast<std::size_t>(k)]) {  // v0 inside the cap: the quad e01 v1 v2 e20 stays
            kept.push_back({e01, v1, v2});
            kept.push_back({e01, v2, e20});
        } else {  // v0 alone outside
            kept.push_back({v0, e01, e20});
        }
    }
    parts.triangles = std::move(kept);
}

namespace {

// The parity test's ray: off-axis, so that it meets no edge of the (axis-aligned) asset.
glm::dvec3 parity_ray() { return glm::normalize(glm::dvec3(0.131, 0.217, 0.967)); }

glm::dvec3 in_frame(const Frame& f, const glm::dvec3& d) { return {glm::dot(d, f.x), glm::dot(d, f.y), glm::dot(d, f.z)}; }
glm::dvec3 from_frame(const Frame& f, const glm::dvec3& q) { return q.x * f.x + q.y * f.y + q.z * f.z; }

bool is_teeth(PartKind k) { return k == PartKind::UpperTeeth || k == PartKind::LowerTeeth; }

// The midline incisor edge: the lowest upper (or highest lower) tooth vertex near the midline.
glm::dvec3 incisor_edge(const std::vector<glm::dvec3>& pos,
                        const std::vector<PartKind>& kind,
                        PartKind which,
                        const Frame& fr,
                        const glm::dvec3& midline,
                        double half_width) {
    glm::dvec3 best(0.0);
    double score = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pos.size(); ++i) {
        if (kind[i] != which) continue;
        const glm::dvec3 q = in_frame(fr, pos[i] - midline);
        if (std::abs(q.x) > half_width) continue;
        const double s = which == PartKind::UpperTeeth ? -q.y : q.y;
        if (s > score) {
            score = s;
            best = pos[i];
        }
    }
    ORIS_CHECK(std::isfinite(score), "mouth parts: no incisor near the midline");
    return best;
}

}  // namespace

PartsAsset read_parts_asset(const std::filesystem::path& path, LengthUnit unit) {
    PartsAsset a;
    a.source = path.string();
    PartKind kind = PartKind::UpperTeeth;
    int side = 0;
    bool in_group = false;
    std::vector<bool> landmark_seen(68, false);
    std::vector<int> vertex_kind_set;
    std::vector<std::vector<int>> faces;
    std::vector<std::pair<PartKind, int>> face_group;
    auto fail = [&](int line, const std::string& what) {
        throw InvalidInput(path.string() + ":" + std::to_string(line) + ": " + what);
    };
    for_each_line(path, "cannot open the mouth parts file", [&](const std::string& line, int number) {
        std::istringstream in(line);
        std::string tag;
        in >> tag;
        if (tag == "#") {
            std::string word;
            in >> word;
            if (word != "landmark") return;
            int i = -1;
            glm::dvec3 p;
            if (!(in >> i >> p.x >> p.y >> p.z) || i < 0 || i >= 68) fail(number, "expected '# landmark i x y z', 0 <= i < 68");
            a.landmarks[static_cast<std::size_t>(i)] = p * unit.mm;
            landmark_seen[static_cast<std::size_t>(i)] = true;
        } else if (tag == "v") {
            glm::dvec3 p;
            if (!(in >> p.x >> p.y >> p.z) || !std::isfinite(p.x + p.y + p.z)) fail(number, "expected 'v x y z' (finite numbers)");
            a.positions.push_back(p * unit.mm);
        } else if (tag == "g") {
            std::string name;
            in >> name;
            side = 0;
            if (name.size() > 2 && (name.ends_with("_l") || name.ends_with("_r"))) {
                side = name.back() == 'l' ? 1 : -1;
                name.resize(name.size() - 2);
            }
            const auto it = std::find(kPartKindNames.begin(), kPartKindNames.end(), name);
            if (it == kPartKindNames.end()) fail(number, "unknown part '" + name + "'");
            kind = static_cast<PartKind>(it - kPartKindNames.begin());
            if ((kind == PartKind::Sclera || kind == PartKind::Iris) != (side != 0))
                fail(number, "eye parts need _l or _r, mouth parts neither");
            in_group = true;
        } else if (tag == "f") {
            if (!in_group) fail(number, "a face before any 'g' group");
            std::vector<int> f;
            std::string item;
            while (in >> item) {
                const int v = std::atoi(item.c_str());
                if (v < 1 || v > static_cast<int>(a.positions.size())) fail(number, "face vertex " + item + " is not a vertex");
                f.push_back(v - 1);
            }
            if (f.size() < 3) fail(number, "a face needs 3 vertices or more");
            faces.push_back(std::move(f));
            face_group.emplace_back(kind, side);
        }
    });
    for (int i = 0; i < 68; ++i)
        if (!landmark_seen[static_cast<std::size_t>(i)]) throw InvalidInput(path.string() + ": landmark " + std::to_string(i) + " is missing");
    a.kind.assign(a.positions.size(), PartKind::UpperTeeth);
    a.side.assign(a.positions.size(), 0);
    std::vector<bool> used(a.positions.size(), false);
    std::array<int, kPartKindCount> count{};
    for (std::size_t k = 0; k < faces.size(); ++k) {
        const auto& f = faces[k];
        for (int v : f) {
            a.kind[static_cast<std::size_t>(v)] = face_group[k].first;
            a.side[static_cast<std::size_t>(v)] = face_group[k].second;
            used[static_cast<std::size_t>(v)] = true;
        }
        ++count[static_cast<std::size_t>(face_group[k].first)];
        for (std::size_t j = 1; j + 1 < f.size(); ++j) a.triangles.push_back({f[0], f[j], f[j + 1]});
    }
    for (int k = 0; k < kPartKindCount; ++k)
        if (count[static_cast<std::size_t>(k)] == 0)
            throw InvalidInput(path.string() + ": part '" + std::string(kPartKindNames[static_cast<std::size_t>(k)]) + "' has no faces");
    return a;
}

std::filesystem::path bundled_parts_asset(const std::filesystem::path& samples) {
    return samples / "mouth_parts" / "ict_mouth_parts.obj";
}

double ray_triangle(const glm::dvec3& o, const glm::dvec3& dir, const glm::dvec3& a, const glm::dvec3& b,
                    const glm::dvec3& c) {
    // Moeller-Trumbore
    const glm::dvec3 e1 = b - a, e2 = c - a, h = glm::cross(dir, e2);
    const double det = glm::dot(e1, h);
    if (std::abs(det) < 1e-15) return -1;
    const glm::dvec3 q = o - a;
    const double u = glm::dot(q, h) / det;
    if (u < 0 || u > 1) return -1;
    const glm::dvec3 r = glm::cross(q, e1);
    const double v = glm::dot(dir, r) / det;
    if (v < 0 || u + v > 1) return -1;
    const double t = glm::dot(e2, r) / det;
    return t > 0 ? t : -1;
}

double signed_distance_to_parts(const MouthParts& parts,
                                const std::vector<glm::dvec3>& posed,
                                PartKind kind,
                                const glm::dvec3& p) {
    // distance: the nearest triangle; sign: the parity of a ray's crossings (each tooth is a
    // closed surface, so an odd count is inside, whatever the triangles' orientation)
    double best = std::numeric_limits<double>::infinity();
    int crossings = 0;
    const glm::dvec3 dir = parity_ray();
    for (const auto& t : parts.triangles) {
        if (parts.kind[static_cast<std::size_t>(t[0])] != kind) continue;
        const glm::dvec3 &a = posed[static_cast<std::size_t>(t[0])], &b = posed[static_cast<std::size_t>(t[1])],
                         &c = posed[static_cast<std::size_t>(t[2])];
        best = std::min(best, glm::length(p - detail::closest_on_triangle(p, a, b, c)));
        if (ray_triangle(p, dir, a, b, c) > 0) ++crossings;
    }
    return crossings % 2 == 1 ? -best : best;
}

namespace {

// The upper and the lower teeth of posed parts as two trees of triangles (signed_distance_to_parts
// for each kind: the same answer), refitted when the parts move.
class TeethTrees {
public:
    void update(const MouthParts& parts, const std::vector<glm::dvec3>& posed) {
        std::array<std::vector<detail::TriangleBvh::Triangle>, 2> teeth;
        for (const auto& t : parts.triangles) {
            const PartKind k = parts.kind[static_cast<std::size_t>(t[0])];
            if (!is_teeth(k)) continue;
            teeth[k == PartKind::UpperTeeth ? 0 : 1].push_back({posed[static_cast<std::size_t>(t[0])],
                                                                posed[static_cast<std::size_t>(t[1])],
                                                                posed[static_cast<std::size_t>(t[2])]});
        }
        for (std::size_t k = 0; k < 2; ++k) {
            if (trees_[k]) trees_[k]->update(std::move(teeth[k]));
            else trees_[k].emplace(std::move(teeth[k]), parity_ray());
        }
    }
    double signed_distance(std::size_t k, const glm::dvec3& p) const {
        const double best = trees_[k]->nearest_distance(p);
        return trees_[k]->crossings(p) % 2 == 1 ? -best : best;
    }

private:
    std::array<std::optional<detail::TriangleBvh>, 2> trees_;
};

Clearance clearance_of(const MouthParts& parts,
                       const std::vector<glm::dvec3>& posed_parts,
                       const TeethTrees& trees,
                       const Rig& rig,
                       const std::vector<glm::dvec3>& posed_face) {
    // the teeth's bounding box: a face vertex outside it by more than the clearance is clear
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < posed_parts.size(); ++i)
        if (is_teeth(parts.kind[i])) {
            lo = glm::min(lo, posed_parts[i]);
            hi = glm::max(hi, posed_parts[i]);
        }
    lo -= glm::dvec3(2 * kLipClearanceMm);
    hi += glm::dvec3(2 * kLipClearanceMm);
    Clearance c{std::numeric_limits<double>::infinity(), -1};
    const double radius = kCheckRadiusFraction * rig.face_scale_mm;
    for (std::size_t v = 0; v < posed_face.size(); ++v) {
        const auto region = rig.labels.region[v];
        if (region != 0 && region != 1) continue;  // lips and skin; not the mouth interior or eyes
        const glm::dvec3& p = posed_face[v];
        if (glm::length(p - rig.orbicularis.centre) > radius) continue;
        if (glm::any(glm::lessThan(p, lo)) || glm::any(glm::greaterThan(p, hi))) continue;
        for (std::size_t k = 0; k < 2; ++k) {  // upper, lower
            const double d = trees.signed_distance(k, p);
            if (d < c.mm) c = {d, static_cast<int>(v)};
        }
    }
    return c;
}

}  // namespace

Clearance lip_clearance(const MouthParts& parts,
                        const std::vector<glm::dvec3>& posed_parts,
                        const Rig& rig,
                        const std::vector<glm::dvec3>& posed_face) {
    TeethTrees trees;
    trees.update(parts, posed_parts);
    return clearance_of(parts, posed_parts, trees, rig, posed_face);
}

std::vector<glm::dvec3> pose_mouth_parts(const MouthParts& parts,
                                         const Deformer& deformer,
                                         const Activations& a,
                                         const TongueActivations& tongue) {
    std::vector<glm::dvec3> out = parts.rest;
    for (int k = 0; k < kTongueActuatorCount; ++k) {
        const double c = std::clamp(std::isnan(tongue[static_cast<std::size_t>(k)]) ? 0.0 : tongue[static_cast<std::size_t>(k)], 0.0, 1.0);
        if (c == 0) continue;
        const auto& B = parts.tongue[static_cast<std::size_t>(k)];
        for (std::size_t i = 0; i < B.vertex.size(); ++i) out[static_cast<std::size_t>(B.vertex[i])] += c * B.displacement[i];
    }
    const double cj = deformer.clamped(a)[kJawId];
    if (cj != 0)
        for (std::size_t i = 0; i < out.size(); ++i)
            if (parts.jaw[i]) out[i] += deformer.jaw_displacement(out[i], 1.0, cj);
    return out;
}

MouthParts place_mouth_parts(const Rig& rig, const Mesh& rest, const PartsAsset& asset) {
    const Frame& fr = rig.frame;
    const double s = rig.face_scale_mm;
    auto T = [&](int i) { return rest.positions[static_cast<std::size_t>(rig.landmarks[i])]; };
    auto A = [&](int i) { return asset.landmarks[static_cast<std::size_t>(i)]; };
    const double ratio_s = s / glm::length(A(36) - A(45));
    const double ratio_w = glm::length(T(48) - T(54)) / glm::length(A(48) - A(54));
    const glm::dvec3 mouth_scale(std::sqrt(ratio_s * ratio_w), ratio_s, ratio_s);

    MouthParts parts;
    parts.triangles = asset.triangles;
    parts.kind = asset.kind;
    parts.rest.resize(asset.positions.size());
    parts.jaw.assign(asset.positions.size(), 0);
    for (std::size_t i = 0; i < asset.positions.size(); ++i) {
        const glm::dvec3& p = asset.positions[i];
        const int side = asset.side[i];
        if (side == 0) {  // mouth: about the inner upper lip
            parts.rest[i] = T(62) + from_frame(fr, mouth_scale * (p - A(62)));
            parts.jaw[i] = asset.kind[i] == PartKind::LowerTeeth || asset.kind[i] == PartKind::LowerMouth;
        } else {  // an eye: about the midpoint of its corners, scaled by their distance
            const int c0 = side > 0 ? 42 : 36, c1 = side > 0 ? 45 : 39;
            const double e = glm::length(T(c0) - T(c1)) / glm::length(A(c0) - A(c1));
            parts.rest[i] = 0.5 * (T(c0) + T(c1)) + from_frame(fr, e * (p - 0.5 * (A(c0) + A(c1))));
        }
    }
    // The asset's sclera is the whole eyeball, its front a clear cornea; under it the iris mesh is
    // a second, inner ball (its vertices face every way), untextured here: cut the iris cap
    // (kIrisHalfAngleDeg about the gaze, from the eyeball's centre, the middle of the sclera's
    // bounds) out of the sclera so that the iris shows there and white sclera round it.
    std::vector<int> side = asset.side;  // grows with the vertices the cut adds
    const double iris_cone = std::cos(kIrisHalfAngleDeg * std::numbers::pi / 180);
    for (const int eye : {1, -1}) {
        glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity()), iris(0.0);
        int ns = 0, ni = 0;
        for (std::size_t i = 0; i < parts.rest.size(); ++i) {
            if (side[i] != eye) continue;
            if (parts.kind[i] == PartKind::Sclera) lo = glm::min(lo, parts.rest[i]), hi = glm::max(hi, parts.rest[i]), ++ns;
            if (parts.kind[i] == PartKind::Iris) iris += parts.rest[i], ++ni;
        }
        if (ns == 0 || ni == 0) continue;
        const glm::dvec3 centre = 0.5 * (lo + hi);
        cut_iris_cap(parts, side, eye, centre, glm::normalize(iris / double(ni) - centre), iris_cone);
    }
    // the upper incisor edge onto the teeth line
    const double half_width = kIncisorHalfWidthFraction * s;
    auto move_mouth = [&](const glm::dvec3& d) {
        for (std::size_t i = 0; i < parts.rest.size(); ++i)
            if (side[i] == 0) parts.rest[i] += d;
    };
    {
        const glm::dvec3 edge = incisor_edge(parts.rest, parts.kind, PartKind::UpperTeeth, fr, T(62), half_width);
        const double want = glm::dot(T(62) - fr.origin, fr.y) - kTeethShowFraction * s;
        move_mouth((want - glm::dot(edge - fr.origin, fr.y)) * fr.y);
    }
    // as far forward as keeps every lip and skin vertex clear of the teeth, at rest and with the
    // jaw at its closing limit: the upper lip rests on the incisors
    const Deformer deformer(rig, rest);
    std::vector<Activations> checks(2);
    checks[1][kJawId] = rig.clamp(kJawId)[0];
    std::vector<std::vector<glm::dvec3>> faces;
    for (const auto& a : checks) faces.push_back(deformer.pose(a));
    std::vector<TeethTrees> trees(checks.size());  // built once, refitted as the teeth move
    auto clearance = [&] {
        double worst = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < checks.size(); ++k) {
            const auto posed = pose_mouth_parts(parts, deformer, checks[k], {});
            trees[k].update(parts, posed);
            worst = std::min(worst, clearance_of(parts, posed, trees[k], rig, faces[k]).mm);
        }
        return worst;
    };
    move_mouth(kMaxForwardFraction * s * fr.z);
    double offset = kMaxForwardFraction * s;  // forward of the asset's own position
    for (double worst = clearance(); worst < kPlacementClearanceMm; worst = clearance()) {
        if (offset < -s)
            throw InvalidInput(rig.id + ": mouth parts: the teeth stay inside the lips " + std::to_string(-worst) +
                               " mm deep after setting them back one face scale");
        const double step = std::max(kSetbackStepMm, 0.5 * (kPlacementClearanceMm - worst));
        move_mouth(-step * fr.z);
        offset -= step;
    }
    parts.setback_mm = -offset;

    // The gums under the skin, set back where the skin in front of them is thinner than
    // kGumDepthFraction: for each gum vertex the nearest lip or skin triangle straight ahead
    // (fr.z); when it is skin, not lip (the lips rest on the gums and teeth), and nearer than the
    // depth, the vertex goes back to that depth. Gums the skin covers deeply, those behind the
    // lips and those seen through the open mouth stay where the asset puts them.
    {
        const double depth = kGumDepthFraction * s;
        const double radius = kCheckRadiusFraction * s;
        std::vector<detail::TriangleBvh::Triangle> tris;
        std::vector<bool> skin;
        for (const auto& t : triangulate(rest)) {
            bool near = false, any_lip = false, all_face = true;
            for (const int v : t) {
                const auto r = rig.labels.region[static_cast<std::size_t>(v)];
                all_face = all_face && (r == 0 || r == 1);
                any_lip = any_lip || r == 1;
                near = near || glm::length(rest.positions[static_cast<std::size_t>(v)] - rig.orbicularis.centre) < radius;
            }
            if (!near || !all_face) continue;
            tris.push_back({rest.positions[static_cast<std::size_t>(t[0])], rest.positions[static_cast<std::size_t>(t[1])],
                            rest.positions[static_cast<std::size_t>(t[2])]});
            skin.push_back(!any_lip);
        }
        const detail::TriangleBvh tree(std::move(tris), fr.z);  // the nearest straight ahead, as a loop over all
        for (std::size_t i = 0; i < parts.rest.size(); ++i) {
            if (parts.kind[i] != PartKind::UpperGum && parts.kind[i] != PartKind::LowerMouth) continue;
            const auto hit = tree.first_hit(parts.rest[i]);
            if (hit.index >= 0 && skin[static_cast<std::size_t>(hit.index)] && hit.along < depth)
                parts.rest[i] -= (depth - hit.along) * fr.z;
        }
    }
    parts.upper_incisor_edge = incisor_edge(parts.rest, parts.kind, PartKind::UpperTeeth, fr, T(62), half_width);
    parts.lower_incisor_edge = incisor_edge(parts.rest, parts.kind, PartKind::LowerTeeth, fr, T(62), half_width);

    // the tongue body: lower-mouth vertices away from the lower teeth
    std::vector<glm::dvec3> lower_teeth;
    for (std::size_t i = 0; i < parts.rest.size(); ++i)
        if (parts.kind[i] == PartKind::LowerTeeth) lower_teeth.push_back(in_frame(fr, parts.rest[i]));
    // sorted by x: the search goes out from q.x both ways and stops where |dx| alone exceeds the
    // nearest so far (hypot >= |dx|, and q.x - t.x is monotone in t.x): the loop's minimum
    std::sort(lower_teeth.begin(), lower_teeth.end(), [](const glm::dvec3& l, const glm::dvec3& r) { return l.x < r.x; });
    std::vector<double> body(parts.rest.size(), 0.0);
    double tip_z = -std::numeric_limits<double>::infinity(), back_z = std::numeric_limits<double>::infinity();
    const glm::dvec3 mid = in_frame(fr, T(62));
    for (std::size_t i = 0; i < parts.rest.size(); ++i) {
        if (parts.kind[i] != PartKind::LowerMouth) continue;
        const glm::dvec3 q = in_frame(fr, parts.rest[i]);
        double d = std::numeric_limits<double>::infinity();
        const auto from = std::lower_bound(lower_teeth.begin(), lower_teeth.end(), q.x,
                                           [](const glm::dvec3& t, double x) { return t.x < x; });
        for (auto t = from; t != lower_teeth.end() && t->x - q.x <= d; ++t) d = std::min(d, std::hypot(q.x - t->x, q.z - t->z));
        for (auto t = from; t != lower_teeth.begin() && q.x - (t - 1)->x <= d; --t)
            d = std::min(d, std::hypot(q.x - (t - 1)->x, q.z - (t - 1)->z));
        body[i] = smoothstep(kTongueInner * s, kTongueOuter * s, d);
        if (body[i] < 0.5) continue;
        back_z = std::min(back_z, q.z);
        if (std::abs(q.x - mid.x) < half_width && q.z > tip_z) {
            tip_z = q.z;
            parts.tongue_tip = static_cast<int>(i);
        }
    }
    if (parts.tongue_tip < 0) throw InvalidInput(asset.source + ": no tongue found behind the lower teeth");
    const glm::dvec3 tip = parts.rest[static_cast<std::size_t>(parts.tongue_tip)];
    const glm::dvec3 ridge = parts.upper_incisor_edge + kRidgeAboveEdge * s * fr.y - kRidgeBehindEdge * s * fr.z;
    const glm::dvec3 dental = 0.5 * (parts.upper_incisor_edge + parts.lower_incisor_edge) + kDentalPast * s * fr.z;
    const double length = std::max(tip_z - back_z, 1e-6);
    const double tip_y = glm::dot(tip, fr.y);
    for (std::size_t i = 0; i < parts.rest.size(); ++i) {
        if (body[i] <= 0) continue;
        const double u = (glm::dot(parts.rest[i], fr.z) - back_z) / length;  // 0 back, 1 tip
        const double front = smoothstep(0.3, 0.95, u), rear = 1 - smoothstep(0.25, 0.7, u);
        const double blade = smoothstep(-kDentalFloorDepth * s, -kDentalBladeDepth * s, glm::dot(parts.rest[i], fr.y) - tip_y);
        const std::array<glm::dvec3, kTongueActuatorCount> d = {
            body[i] * front * (ridge - tip),
            body[i] * front * blade * (dental - tip),
            body[i] * rear * kBackRaise * s * fr.y,
            body[i] * (-kLowDrop * s * fr.y - kLowBack * s * fr.z),
        };
        for (int k = 0; k < kTongueActuatorCount; ++k)
            if (glm::length(d[static_cast<std::size_t>(k)]) > 0) {
                parts.tongue[static_cast<std::size_t>(k)].vertex.push_back(static_cast<int>(i));
                parts.tongue[static_cast<std::size_t>(k)].displacement.push_back(d[static_cast<std::size_t>(k)]);
            }
    }
    return parts;
}

}  // namespace oris::rig
