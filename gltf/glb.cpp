#include "gltf/glb.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "rig/deform.h"
#include "rig/eyelids.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_utf8.h"

namespace oris::gltf {
namespace {

using nlohmann::ordered_json;

constexpr double kMetresPerMm = 1e-3;
// glTF constants (glTF 2.0 spec 3.6, 5.1)
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;
constexpr int kTriangles = 4;
constexpr std::uint32_t kGlbMagic = 0x46546C67, kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

// Region labels of rig::VertexLabels::region and how each is drawn.
struct RegionLook {
    const char* name;
    std::array<double, 4> colour;
    double roughness;
    bool double_sided;
};
constexpr std::array<RegionLook, 4> kRegions = {{
    {"skin", {0.80, 0.62, 0.52, 1.0}, 0.6, false},
    {"lip", {0.66, 0.33, 0.33, 1.0}, 0.45, true},
    {"interior", {0.35, 0.10, 0.12, 1.0}, 0.7, true},
    {"eye", {0.92, 0.92, 0.90, 1.0}, 0.2, false},
}};
// The mouth parts' materials, and which each rig::PartKind is drawn with.
constexpr std::array<RegionLook, 5> kPartLooks = {{
    {"teeth", {0.93, 0.91, 0.84, 1.0}, 0.3, false},
    {"gum", {0.78, 0.42, 0.45, 1.0}, 0.5, false},
    {"tongue", {0.76, 0.40, 0.42, 1.0}, 0.5, false},
    {"sclera", {0.95, 0.95, 0.93, 1.0}, 0.15, false},
    {"iris", {0.30, 0.22, 0.15, 1.0}, 0.15, false},
}};
std::size_t part_look(rig::PartKind k) {
    switch (k) {
        case rig::PartKind::UpperTeeth:
        case rig::PartKind::LowerTeeth: return 0;
        case rig::PartKind::UpperGum: return 1;
        case rig::PartKind::LowerMouth: return 2;
        case rig::PartKind::Sclera: return 3;
        case rig::PartKind::Iris: return 4;
    }
    return 0;
}

// The binary chunk and the JSON arrays that index it.
class Builder {
public:
    ordered_json buffer_views = ordered_json::array();
    ordered_json accessors = ordered_json::array();
    std::vector<std::uint8_t> bin;

    // Appends bytes (4-aligned) as a buffer view; returns its index.
    int view(const void* data, std::size_t bytes, std::optional<int> target) {
        align();
        ordered_json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (target) v["target"] = *target;
        const auto* p = static_cast<const std::uint8_t*>(data);
        bin.insert(bin.end(), p, p + bytes);
        buffer_views.push_back(v);
        return static_cast<int>(buffer_views.size()) - 1;
    }
    int accessor(ordered_json a) {
        accessors.push_back(std::move(a));
        return static_cast<int>(accessors.size()) - 1;
    }
    // A dense float accessor of `count` elements of `type` ("SCALAR", "VEC3", ...).
    int floats(const std::vector<float>& v, std::size_t count, const char* type, bool bounds,
               std::optional<int> target = kArrayBuffer) {
        ordered_json a = {{"bufferView", view(v.data(), v.size() * sizeof(float), target)},
                          {"componentType", kFloat},
                          {"count", count},
                          {"type", type}};
        if (bounds) add_bounds(a, v, v.size() / count);
        return accessor(std::move(a));
    }
    static void add_bounds(ordered_json& a, const std::vector<float>& v, std::size_t width) {
        std::vector<float> lo(width, std::numeric_limits<float>::max()), hi(width, -std::numeric_limits<float>::max());
        for (std::size_t i = 0; i < v.size(); ++i) {
            lo[i % width] = std::min(lo[i % width], v[i]);
            hi[i % width] = std::max(hi[i % width], v[i]);
        }
        a["min"] = lo;
        a["max"] = hi;
    }

private:
    void align() {
        while (bin.size() % 4 != 0) bin.push_back(0);
    }
};

std::vector<float> to_floats(const std::vector<glm::dvec3>& v, double scale) {
    std::vector<float> out;
    out.reserve(v.size() * 3);
    for (const auto& p : v)
        for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k] * scale));
    return out;
}

// A morph target attribute (VEC3 deltas): dense, sparse, or (all zero) with no buffer view.
// Returns the accessor; counts a sparse one.
int delta_accessor(Builder& b, const std::vector<float>& delta, bool bounds, bool& sparse) {
    const std::size_t n = delta.size() / 3;
    std::vector<std::uint32_t> nonzero;
    for (std::size_t v = 0; v < n; ++v)
        if (delta[3 * v] != 0 || delta[3 * v + 1] != 0 || delta[3 * v + 2] != 0)
            nonzero.push_back(static_cast<std::uint32_t>(v));
    const bool small_index = n <= 65536;
    const std::size_t index_bytes = small_index ? 2 : 4;
    const std::size_t dense_bytes = 12 * n, sparse_bytes = nonzero.size() * (index_bytes + 12);
    sparse = false;
    if (!nonzero.empty() && dense_bytes <= sparse_bytes) return b.floats(delta, n, "VEC3", bounds);
    ordered_json a = {{"componentType", kFloat}, {"count", n}, {"type", "VEC3"}};
    if (bounds) Builder::add_bounds(a, delta, 3);
    if (!nonzero.empty()) {
        std::vector<float> values;
        values.reserve(nonzero.size() * 3);
        for (auto v : nonzero)
            for (int k = 0; k < 3; ++k) values.push_back(delta[3 * v + static_cast<std::size_t>(k)]);
        int indices = 0;
        if (small_index) {
            std::vector<std::uint16_t> i16(nonzero.begin(), nonzero.end());
            indices = b.view(i16.data(), i16.size() * 2, std::nullopt);
        } else {
            indices = b.view(nonzero.data(), nonzero.size() * 4, std::nullopt);
        }
        const int vals = b.view(values.data(), values.size() * sizeof(float), std::nullopt);
        a["sparse"] = {{"count", nonzero.size()},
                       {"indices", {{"bufferView", indices}, {"componentType", small_index ? kUnsignedShort : kUnsignedInt}}},
                       {"values", {{"bufferView", vals}}}};
        sparse = true;
    }
    return b.accessor(std::move(a));
}

// JOINTS_0 / WEIGHTS_0 of vertices bound to the head (joint 0) and the jaw (joint 1) by their
// jaw weights; a joint index is given only with a non-zero weight (the validator's rule).
void add_skin(Builder& b, const std::vector<double>& jaw_weight, ordered_json& attributes) {
    const std::size_t n = jaw_weight.size();
    std::vector<std::uint8_t> joints(4 * n, 0);
    std::vector<float> weights(4 * n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        const float jw = static_cast<float>(std::clamp(jaw_weight[v], 0.0, 1.0));
        if (jw >= 1.0f) {
            joints[4 * v] = 1;
            weights[4 * v] = 1.0f;
        } else if (jw <= 0.0f) {
            weights[4 * v] = 1.0f;
        } else {
            joints[4 * v + 1] = 1;
            weights[4 * v] = 1.0f - jw;
            weights[4 * v + 1] = jw;
        }
    }
    attributes["JOINTS_0"] = b.accessor({{"bufferView", b.view(joints.data(), joints.size(), kArrayBuffer)},
                                         {"componentType", kUnsignedByte},
                                         {"count", n},
                                         {"type", "VEC4"}});
    attributes["WEIGHTS_0"] = b.floats(weights, n, "VEC4", false);
}

// One morph target: the POSITION and NORMAL deltas of a posed surface from its rest; keeps the
// report's largest displacement and says whether the position deltas went sparse.
ordered_json morph_target(Builder& b, const std::vector<glm::dvec3>& posed, const std::vector<glm::dvec3>& rest,
                          const std::vector<glm::dvec3>& normals, const std::vector<glm::dvec3>& rest_normals,
                          double& max_displacement_mm, bool& sparse) {
    const std::size_t n = rest.size();
    std::vector<glm::dvec3> dp(n), dn(n);
    for (std::size_t v = 0; v < n; ++v) {
        dp[v] = posed[v] - rest[v];
        dn[v] = normals[v] - rest_normals[v];
        max_displacement_mm = std::max(max_displacement_mm, glm::length(dp[v]));
    }
    bool sn = false;
    const int pa = delta_accessor(b, to_floats(dp, kMetresPerMm), true, sparse);
    const int na = delta_accessor(b, to_floats(dn, 1.0), false, sn);
    return {{"POSITION", pa}, {"NORMAL", na}};
}

// One primitive per look that has triangles (`lists[r]`: its vertex indices), each with its
// material; 16-bit indices where the vertices allow (`short_indices`).
template <std::size_t N>
void add_primitives(Builder& b, const std::array<std::vector<std::uint32_t>, N>& lists,
                    const std::array<RegionLook, N>& looks, bool short_indices, const ordered_json& attributes,
                    const ordered_json& targets, ordered_json& materials, ordered_json& primitives) {
    for (std::size_t r = 0; r < N; ++r) {
        const auto& list = lists[r];
        if (list.empty()) continue;
        const auto [lo, hi] = std::minmax_element(list.begin(), list.end());
        std::vector<std::uint16_t> i16;
        if (short_indices) i16.assign(list.begin(), list.end());
        const int view = short_indices ? b.view(i16.data(), i16.size() * 2, kElementArrayBuffer)
                                       : b.view(list.data(), list.size() * 4, kElementArrayBuffer);
        const int idx = b.accessor({{"bufferView", view},
                                    {"componentType", short_indices ? kUnsignedShort : kUnsignedInt},
                                    {"count", list.size()},
                                    {"type", "SCALAR"},
                                    {"min", {*lo}},
                                    {"max", {*hi}}});
        const auto& look = looks[r];
        materials.push_back({{"name", look.name},
                             {"pbrMetallicRoughness",
                              {{"baseColorFactor", look.colour}, {"metallicFactor", 0.0}, {"roughnessFactor", look.roughness}}},
                             {"doubleSided", look.double_sided}});
        ordered_json prim = {{"attributes", attributes},
                             {"indices", idx},
                             {"material", materials.size() - 1},
                             {"mode", kTriangles}};
        if (!targets.empty()) prim["targets"] = targets;
        primitives.push_back(prim);
    }
}

// The region a triangle is drawn with: the label most of its vertices carry (the first vertex's
// when all three differ).
int triangle_region(const std::array<int, 3>& t, const std::vector<unsigned char>& region) {
    const int a = region[static_cast<std::size_t>(t[0])], b = region[static_cast<std::size_t>(t[1])],
              c = region[static_cast<std::size_t>(t[2])];
    const int r = (b == c) ? b : a;
    return std::clamp(r, 0, static_cast<int>(kRegions.size()) - 1);
}

void check_finite(double v, const std::string& what) {
    if (!std::isfinite(v)) throw InvalidInput("glb: " + what + ": not a finite number");
}

std::array<float, 4> jaw_rotation(const rig::Jaw& jaw, double c) {
    const double phi = c * jaw.max_angle_deg * std::numbers::pi / 180;
    const glm::dvec3 k = glm::normalize(jaw.axis);
    const double s = std::sin(phi / 2);
    return {static_cast<float>(k.x * s), static_cast<float>(k.y * s), static_cast<float>(k.z * s),
            static_cast<float>(std::cos(phi / 2))};
}

}  // namespace

std::vector<glm::dvec3> vertex_normals(const std::vector<glm::dvec3>& positions,
                                       const std::vector<std::array<int, 3>>& triangles) {
    std::vector<glm::dvec3> n(positions.size(), glm::dvec3(0.0));
    for (const auto& t : triangles) {
        const auto& a = positions[static_cast<std::size_t>(t[0])];
        const glm::dvec3 face = glm::cross(positions[static_cast<std::size_t>(t[1])] - a,
                                           positions[static_cast<std::size_t>(t[2])] - a);
        for (int v : t) n[static_cast<std::size_t>(v)] += face;
    }
    for (auto& v : n) {
        const double len = glm::length(v);
        v = len > 0 ? v / len : glm::dvec3(0, 0, 1);
    }
    return n;
}

GlbReport write_glb(const std::filesystem::path& path, const rig::RiggedFace& face, const GlbRequest& request) {
    const rig::Rig& rig = face.rig;
    const rig::Deformer deformer(rig, face.mesh);
    const auto& rest = face.mesh.positions;
    const std::size_t n = rest.size();
    const auto triangles = rig::triangulate(face.mesh);
    const auto rest_normals = vertex_normals(rest, triangles);
    const bool skinned = request.jaw_joint;
    if (const auto& anim = request.animation) {
        check_finite(anim->fps, "animation fps");
        if (anim->fps <= 0) throw InvalidInput("glb: animation fps must be positive");
        if (anim->weights.empty()) throw InvalidInput("glb: the animation has no frames");
        for (std::size_t f = 0; f < anim->weights.size(); ++f) {
            if (anim->weights[f].size() != request.targets.size())
                throw InvalidInput("glb: animation frame " + std::to_string(f) + " has " +
                                   std::to_string(anim->weights[f].size()) + " weights, the mesh " +
                                   std::to_string(request.targets.size()) + " targets");
            for (double w : anim->weights[f]) check_finite(w, "animation frame " + std::to_string(f) + " weight");
        }
        if (!anim->jaw.empty() && !skinned) throw InvalidInput("glb: a jaw track needs the jaw joint");
        if (!anim->jaw.empty() && anim->jaw.size() != anim->weights.size())
            throw InvalidInput("glb: the jaw track has " + std::to_string(anim->jaw.size()) + " frames, the weights " +
                               std::to_string(anim->weights.size()));
        for (double c : anim->jaw) check_finite(c, "animation jaw");
    }

    GlbReport report;
    report.vertices = n;
    report.triangles = triangles.size();
    Builder b;
    ordered_json attributes;
    attributes["POSITION"] = b.floats(to_floats(rest, kMetresPerMm), n, "VEC3", true);
    attributes["NORMAL"] = b.floats(to_floats(rest_normals, 1.0), n, "VEC3", false);
    if (skinned) {
        // joint 0 the head (1 - w), joint 1 the jaw (w)
        std::vector<double> w(n, 0.0);
        for (std::size_t k = 0; k < rig.jaw.weight_vertices.size(); ++k)
            w[static_cast<std::size_t>(rig.jaw.weight_vertices[k])] = rig.jaw.weight_values[k];
        add_skin(b, w, attributes);
    }

    // morph targets
    ordered_json targets = ordered_json::array(), names = ordered_json::array();
    std::vector<glm::dvec3> posed;
    const auto lids = rig::make_eyelids(rig, rest, request.parts);
    for (const auto& entry : request.targets) {
        for (int i = 0; i < kActuatorCount; ++i) check_finite(entry.contractions[i], "target " + entry.name);
        for (double c : entry.eyes) check_finite(c, "target " + entry.name + " eye channel");
        for (double c : entry.tongue) check_finite(c, "target " + entry.name + " tongue posture");
        deformer.pose(entry.contractions, posed);
        rig::pose_eyelids(lids, entry.eyes, posed);
        bool sp = false;
        targets.push_back(morph_target(b, posed, rest, vertex_normals(posed, triangles), rest_normals,
                                       report.max_displacement_mm, sp));
        names.push_back(entry.name);
        report.sparse_targets += sp ? 1 : 0;
    }
    report.targets = request.targets.size();

    // one primitive per region that has triangles
    std::array<std::vector<std::uint32_t>, kRegions.size()> by_region;
    for (const auto& t : triangles) {
        auto& list = by_region[static_cast<std::size_t>(triangle_region(t, rig.labels.region))];
        for (int v : t) list.push_back(static_cast<std::uint32_t>(v));
    }
    ordered_json primitives = ordered_json::array(), materials = ordered_json::array();
    add_primitives(b, by_region, kRegions, n <= 65535, attributes, targets, materials, primitives);
    if (const rig::MouthParts* parts = request.parts) {
        // the parts' own vertices and targets, one primitive per material
        const std::size_t m = parts->rest.size();
        report.part_vertices = m;
        ordered_json pattr;
        pattr["POSITION"] = b.floats(to_floats(parts->rest, kMetresPerMm), m, "VEC3", true);
        const auto part_normals = vertex_normals(parts->rest, parts->triangles);
        pattr["NORMAL"] = b.floats(to_floats(part_normals, 1.0), m, "VEC3", false);
        if (skinned) {
            // the parts that turn with the jaw wholly on it, the others wholly on the head
            std::vector<double> w(m, 0.0);
            for (std::size_t v = 0; v < m; ++v) w[v] = parts->jaw[v] ? 1.0 : 0.0;
            add_skin(b, w, pattr);
        }
        ordered_json ptargets = ordered_json::array();
        for (const auto& entry : request.targets) {
            const auto pp = rig::pose_mouth_parts(*parts, deformer, entry.contractions, entry.tongue);
            bool sp = false;
            ptargets.push_back(morph_target(b, pp, parts->rest, vertex_normals(pp, parts->triangles), part_normals,
                                            report.max_displacement_mm, sp));
        }
        std::array<std::vector<std::uint32_t>, kPartLooks.size()> by_look;
        for (const auto& t : parts->triangles) {
            auto& list = by_look[part_look(parts->kind[static_cast<std::size_t>(t[0])])];
            for (int v : t) list.push_back(static_cast<std::uint32_t>(v));
        }
        add_primitives(b, by_look, kPartLooks, false, pattr, ptargets, materials, primitives);
    }
    report.primitives = primitives.size();

    ordered_json mesh = {{"name", rig.id}, {"primitives", primitives}};
    if (!targets.empty()) {
        mesh["weights"] = std::vector<double>(targets.size(), 0.0);
        mesh["extras"] = {{"targetNames", names}};
    }
    if (!request.mesh_extras_json.empty()) {
        const auto more = ordered_json::parse(request.mesh_extras_json);
        if (!more.is_object()) throw InvalidInput("glb: mesh extras: expected a JSON object");
        for (auto it = more.begin(); it != more.end(); ++it) {
            if (it.key() == "targetNames") throw InvalidInput("glb: mesh extras: targetNames is the writer's own");
            mesh["extras"][it.key()] = it.value();
        }
    }
    ordered_json nodes = ordered_json::array();
    ordered_json face_node = {{"name", rig.id}, {"mesh", 0}};
    if (skinned) face_node["skin"] = 0;
    nodes.push_back(face_node);
    ordered_json gltf;
    ordered_json asset = {{"version", "2.0"}, {"generator", "oris export"}};
    if (!request.asset_extras_json.empty()) asset["extras"] = ordered_json::parse(request.asset_extras_json);
    gltf["asset"] = asset;
    gltf["scene"] = 0;
    ordered_json scene_nodes = {0};
    if (skinned) {
        const glm::dvec3 pivot = rig.jaw.pivot * kMetresPerMm;
        nodes.push_back({{"name", "head"}, {"children", {2}}});
        nodes.push_back({{"name", "jaw"}, {"translation", {pivot.x, pivot.y, pivot.z}}});
        scene_nodes.push_back(1);
        // inverse bind matrices, column-major: identity for the head, translate(-pivot) for the jaw
        std::vector<float> ibm(32, 0.0f);
        for (int k = 0; k < 4; ++k) ibm[static_cast<std::size_t>(5 * k)] = ibm[static_cast<std::size_t>(16 + 5 * k)] = 1.0f;
        for (int k = 0; k < 3; ++k) ibm[static_cast<std::size_t>(28 + k)] = static_cast<float>(-pivot[k]);
        gltf["skins"] = {{{"name", "jaw"}, {"joints", {1, 2}}, {"skeleton", 1},
                          {"inverseBindMatrices", b.floats(ibm, 2, "MAT4", false, std::nullopt)}}};
    }
    gltf["scenes"] = {{{"name", rig.id}, {"nodes", scene_nodes}}};
    if (const auto& anim = request.animation) {
        const std::size_t frames = anim->weights.size();
        std::vector<float> times(frames), weights;
        for (std::size_t f = 0; f < frames; ++f) times[f] = static_cast<float>(static_cast<double>(f) / anim->fps);
        weights.reserve(frames * request.targets.size());
        for (const auto& row : anim->weights)
            for (double w : row) weights.push_back(static_cast<float>(w));
        const int input = b.floats(times, frames, "SCALAR", true, std::nullopt);
        ordered_json samplers = ordered_json::array(), channels = ordered_json::array();
        if (!request.targets.empty()) {
            samplers.push_back({{"input", input},
                                {"interpolation", "LINEAR"},
                                {"output", b.floats(weights, weights.size(), "SCALAR", false, std::nullopt)}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", 0}, {"path", "weights"}}}});
        }
        if (!anim->jaw.empty()) {
            std::vector<float> q;
            for (double c : anim->jaw)
                for (float x : jaw_rotation(rig.jaw, c)) q.push_back(x);
            samplers.push_back({{"input", input},
                                {"interpolation", "LINEAR"},
                                {"output", b.floats(q, frames, "VEC4", false, std::nullopt)}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", 2}, {"path", "rotation"}}}});
        }
        if (channels.empty()) throw InvalidInput("glb: the animation drives nothing (no targets, no jaw)");
        gltf["animations"] = {{{"name", anim->name}, {"samplers", samplers}, {"channels", channels}}};
    }
    gltf["nodes"] = nodes;
    gltf["meshes"] = {mesh};
    gltf["materials"] = materials;
    gltf["accessors"] = b.accessors;
    gltf["bufferViews"] = b.buffer_views;
    while (b.bin.size() % 4 != 0) b.bin.push_back(0);
    gltf["buffers"] = {{{"byteLength", b.bin.size()}}};

    jsonio::check_utf8(gltf, path.string());  // target names may come from scans' file names
    std::string text = gltf.dump();
    while (text.size() % 4 != 0) text.push_back(' ');
    const std::uint32_t total = static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + b.bin.size());
    write_file_atomically(
        path,
        [&](std::ostream& out) {
            auto u32 = [&](std::uint32_t v) {
                char c[4];
                std::memcpy(c, &v, 4);  // GLB is little-endian, as is every target oris builds for
                out.write(c, 4);
            };
            u32(kGlbMagic);
            u32(2);
            u32(total);
            u32(static_cast<std::uint32_t>(text.size()));
            u32(kJsonChunk);
            out.write(text.data(), static_cast<std::streamsize>(text.size()));
            u32(static_cast<std::uint32_t>(b.bin.size()));
            u32(kBinChunk);
            out.write(reinterpret_cast<const char*>(b.bin.data()), static_cast<std::streamsize>(b.bin.size()));
        },
        true);
    report.bytes = total;
    return report;
}

}  // namespace oris::gltf
