#include "rig/rig_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <fstream>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"

namespace oris::rig {
namespace {

using json = nlohmann::ordered_json;

// A cursor into the JSON document that knows its own path, for error messages.
struct Field {
    const json& j;
    std::string path;  // e.g. "rig.json: muscles[3].clamp"

    [[noreturn]] void fail(const std::string& what) const {
        throw InvalidInput(path + (path.back() == ':' ? " " : ": ") + what);
    }

    Field operator[](const std::string& key) const {
        if (!j.is_object()) fail("expected an object");
        auto it = j.find(key);
        if (it == j.end()) throw InvalidInput(child(key) + ": missing");
        return Field{*it, child(key)};
    }
    Field operator[](std::size_t i) const {
        return Field{j.at(i), path + "[" + std::to_string(i) + "]"};
    }
    std::string child(const std::string& key) const {
        return path + (path.back() == ':' ? " " : ".") + key;
    }
    bool has(const std::string& key) const { return j.is_object() && j.contains(key); }
    std::size_t size() const { return j.size(); }

    double number() const {
        if (!j.is_number()) fail("expected a number, got " + j.dump());
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail("expected a finite number");
        return v;
    }
    double positive() const {
        const double v = number();
        if (!(v > 0)) fail("expected a positive number, got " + j.dump());
        return v;
    }
    int integer() const {
        if (!j.is_number_integer() || j.get<std::int64_t>() < std::numeric_limits<int>::min() ||
            j.get<std::int64_t>() > std::numeric_limits<int>::max())
            fail("expected an integer, got " + j.dump().substr(0, 40));
        return j.get<int>();
    }
    std::string string() const {
        if (!j.is_string()) fail("expected a string, got " + j.dump());
        return j.get<std::string>();
    }
    const json& array(std::size_t n = 0) const {
        if (!j.is_array()) fail("expected an array");
        if (n && j.size() != n)
            fail("expected " + std::to_string(n) + " values, got " + std::to_string(j.size()));
        return j;
    }
    glm::dvec3 vec3() const {
        array(3);
        return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
    }
    std::array<double, 2> range(double lowest = 0.0) const {
        if (!j.is_array() || j.size() != 2) fail("expected [min, max]");
        std::array<double, 2> r{(*this)[0].number(), (*this)[1].number()};
        if (!(r[0] >= lowest && r[0] <= r[1]))
            fail("expected [min, max] with " + std::to_string(lowest) + " <= min <= max");
        return r;
    }
    std::vector<int> indices() const {
        array();
        std::vector<int> v;
        for (std::size_t i = 0; i < j.size(); ++i) v.push_back((*this)[i].integer());
        return v;
    }
    std::vector<double> numbers() const {
        array();
        std::vector<double> v;
        for (std::size_t i = 0; i < j.size(); ++i) v.push_back((*this)[i].number());
        return v;
    }
};

// Pretty printing for hand editing: objects one key a line, arrays of numbers on one line
// (wrapped at about 100 columns), so a muscle reads as a few lines, not dozens.
void pretty(std::ostream& out, const json& j, int indent) {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    if (j.is_object()) {
        if (j.empty()) {
            out << "{}";
            return;
        }
        out << "{\n";
        std::size_t k = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++k) {
            out << pad << "  " << json(it.key()).dump() << ": ";
            pretty(out, it.value(), indent + 2);
            out << (k + 1 < j.size() ? ",\n" : "\n");
        }
        out << pad << "}";
    } else if (j.is_array()) {
        const bool scalars = std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_primitive(); });
        if (!scalars) {
            out << "[\n";
            for (std::size_t k = 0; k < j.size(); ++k) {
                out << pad << "  ";
                pretty(out, j[k], indent + 2);
                out << (k + 1 < j.size() ? ",\n" : "\n");
            }
            out << pad << "]";
            return;
        }
        out << "[";
        std::size_t col = static_cast<std::size_t>(indent) + 1;
        for (std::size_t k = 0; k < j.size(); ++k) {
            const std::string e = j[k].dump();
            if (k > 0) {
                if (col + e.size() + 2 > 100) {
                    out << ",\n" << pad << " ";
                    col = static_cast<std::size_t>(indent) + 1;
                } else {
                    out << ", ";
                    col += 2;
                }
            }
            out << e;
            col += e.size();
        }
        out << "]";
    } else {
        out << j.dump();
    }
}

json to_json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }
json to_json(const std::array<double, 2>& r) { return json::array({r[0], r[1]}); }

const char* side_name(Side s) {
    return s == Side::Left ? "left" : s == Side::Right ? "right" : "centre";
}
const char* lip_side_name(LipSide s) {
    return s == LipSide::Upper ? "upper" : s == LipSide::Lower ? "lower" : "both";
}

json sparse(const std::vector<int>& v, const std::vector<double>& w) {
    return json{{"vertices", v}, {"values", w}};
}

void check_index(const Field& f, int v, int n) {
    if (v < 0 || v >= n)
        f.fail("vertex index " + std::to_string(v) + " is out of range (the cut mesh has " +
               std::to_string(n) + " vertices)");
}

}  // namespace

std::array<double, 2> Rig::clamp(int actuator) const {
    if (actuator == kJawId) return jaw.clamp;
    if (actuator == kOrbicularisOrisId) return orbicularis.clamp;
    return linear[static_cast<std::size_t>(actuator - kFirstLinearId)].clamp;
}

void validate_rig(const Rig& rig, const std::string& where) {
    if (rig.linear.size() != kActuatorCount - kFirstLinearId)
        throw InvalidInput(where + ": muscles: expected 24 linear muscles, got " +
                           std::to_string(rig.linear.size()));
    for (std::size_t i = 0; i < rig.linear.size(); ++i) {
        const auto& m = rig.linear[i];
        const std::string f = where + ": muscles[" + std::to_string(i) + "] (" + m.name + ")";
        if (m.name != kActuatorNames[i + kFirstLinearId])
            throw InvalidInput(f + ".name: expected '" +
                               std::string(kActuatorNames[i + kFirstLinearId]) + "'");
        if (!(m.zone_deg > 0 && m.zone_deg < 90))
            throw InvalidInput(f + ".zone_deg: expected 0 < zone < 90, got " + std::to_string(m.zone_deg));
        const double len = glm::length(m.insertion - m.attachment);
        if (!(len > 0)) throw InvalidInput(f + ": attachment and insertion coincide");
        if (!(m.falloff_start_mm > 0))
            throw InvalidInput(f + ".falloff_start_mm: expected a positive length");
        if (!(m.falloff_finish_mm > m.falloff_start_mm))
            throw InvalidInput(f + ".falloff_finish_mm: expected more than falloff_start_mm (" +
                               std::to_string(m.falloff_start_mm) + ")");
        if (!(m.gain_mm >= 0)) throw InvalidInput(f + ".gain_mm: expected >= 0");
        // docs/model.md 2.3: R <= pi D / (2 Rs), so no vertex passes the attachment while
        // k * hi < 0.64 * Rs.
        if (m.gain_mm * m.clamp[1] >= 0.64 * m.falloff_start_mm)
            throw InvalidInput(f + ".gain_mm: gain * clamp max = " +
                               std::to_string(m.gain_mm * m.clamp[1]) +
                               " mm would carry skin past the attachment (must stay below 0.64 * "
                               "falloff_start_mm = " + std::to_string(0.64 * m.falloff_start_mm) + ")");
    }
    const auto& oo = rig.orbicularis;
    if (!(oo.semi_axes.x > 0 && oo.semi_axes.y > 0 && oo.semi_axes.z > 0))
        throw InvalidInput(where + ": orbicularis_oris.semi_axes: expected three positive lengths");
    if (!(oo.draw_gain >= 0) || oo.draw_gain * oo.clamp[1] > 1.0)
        throw InvalidInput(where + ": orbicularis_oris.draw_gain: draw_gain * clamp max must be in "
                                   "[0, 1] so no vertex crosses the centre");
    if (!(std::abs(oo.protrusion_tilt) <= kMaxProtrusionTilt))
        throw InvalidInput(where + ": orbicularis_oris.protrusion_tilt: expected -0.9 <= tilt <= 0.9 so every "
                                   "lip point moves forward");
    if (!(rig.jaw.clamp[0] >= -1.0 && rig.jaw.clamp[0] <= 0 && rig.jaw.clamp[1] > 0 &&
          rig.jaw.clamp[1] * rig.jaw.max_angle_deg <= 45))
        throw InvalidInput(where + ": jaw.clamp: expected [min, max] with -1 <= min <= 0 < max");
    if (!(rig.jaw.max_angle_deg > 0 && rig.jaw.max_angle_deg <= 45))
        throw InvalidInput(where + ": jaw.max_angle_deg: expected 0 < angle <= 45");
    if (!(glm::length(rig.jaw.axis) > 0.5))
        throw InvalidInput(where + ": jaw.axis: expected a unit vector");
    if (!(rig.face_scale_mm > 0)) throw InvalidInput(where + ": face_scale_mm: expected > 0");
    const int n = rig.original_vertex_count + static_cast<int>(rig.lip_cut.size());
    if (rig.labels.lower.size() != static_cast<std::size_t>(n))
        throw InvalidInput(where + ": vertex_labels: sized for a different mesh");
    validate_landmarks(rig.landmarks, n, where + ": landmarks");
}

Rig read_rig(const std::filesystem::path& path) {
    const std::string where = path.string();
    const json doc = jsonio::read_file(path, "rig file");
    Field root{doc, where + ":"};
    if (!doc.is_object()) root.fail("expected a JSON object");
    if (root["format"].string() != "oris-rig") root["format"].fail("expected \"oris-rig\"");
    Rig rig;
    rig.version = root["version"].integer();
    if (rig.version != kRigFormatVersion)
        root["version"].fail("version " + std::to_string(rig.version) + " is not supported (this oris reads " +
                             std::to_string(kRigFormatVersion) + ")");
    rig.id = root["id"].string();
    const Field mesh = root["mesh"];
    rig.mesh_path = mesh["path"].string();
    // an escaped \u0000 parses, and the file system would open the name cut at it
    if (rig.mesh_path.find('\0') != std::string::npos) mesh["path"].fail("holds a NUL byte ('" + show_bytes(rig.mesh_path) + "')");
    try {
        rig.unit = parse_unit(mesh["unit"].string());
    } catch (const InvalidInput& e) {
        mesh["unit"].fail(e.what());
    }
    rig.original_vertex_count = mesh["vertex_count"].integer();
    if (rig.original_vertex_count <= 0) mesh["vertex_count"].fail("expected a positive count");

    const Field cut = root["lip_cut"];
    cut.array();
    for (std::size_t i = 0; i < cut.size(); ++i) {
        LipCutVertex c;
        c.original = cut[i]["vertex"].integer();
        check_index(cut[i]["vertex"], c.original, rig.original_vertex_count);
        c.faces = cut[i]["faces"].indices();
        rig.lip_cut.push_back(std::move(c));
    }
    const int n = rig.original_vertex_count + static_cast<int>(rig.lip_cut.size());

    const Field lm = root["landmarks"];
    lm.array(lm68::kCount);
    for (int i = 0; i < lm68::kCount; ++i) rig.landmarks.vertex[static_cast<std::size_t>(i)] = lm[static_cast<std::size_t>(i)].integer();

    const Field line = root["lip_line"];
    rig.lip_line_upper = line["upper"].indices();
    rig.lip_line_lower = line["lower"].indices();
    for (std::size_t i = 0; i < rig.lip_line_upper.size(); ++i) check_index(line["upper"][i], rig.lip_line_upper[i], n);
    for (std::size_t i = 0; i < rig.lip_line_lower.size(); ++i) check_index(line["lower"][i], rig.lip_line_lower[i], n);

    const Field fr = root["frame"];
    rig.frame = Frame{fr["origin"].vec3(), fr["x"].vec3(), fr["y"].vec3(), fr["z"].vec3()};
    rig.face_scale_mm = root["face_scale_mm"].positive();

    const Field muscles = root["muscles"];
    muscles.array();
    std::set<std::string> seen;
    std::vector<LinearMuscle> by_id(kActuatorCount - kFirstLinearId);
    std::vector<bool> have(by_id.size(), false);
    for (std::size_t i = 0; i < muscles.size(); ++i) {
        const Field m = muscles[i];
        LinearMuscle mu;
        mu.name = m["name"].string();
        const auto id = find_actuator(mu.name);
        if (!id || id->value < kFirstLinearId)
            m["name"].fail("unknown linear muscle '" + mu.name + "'");
        if (!seen.insert(mu.name).second) m["name"].fail("muscle '" + mu.name + "' appears twice");
        const std::string side = m["side"].string();
        if (side == "left") mu.side = Side::Left;
        else if (side == "right") mu.side = Side::Right;
        else m["side"].fail("expected \"left\" or \"right\", got \"" + side + "\"");
        mu.attachment = m["attachment"].vec3();
        mu.insertion = m["insertion"].vec3();
        mu.zone_deg = m["zone_deg"].positive();
        mu.falloff_start_mm = m["falloff_start_mm"].positive();
        mu.falloff_finish_mm = m["falloff_finish_mm"].positive();
        mu.gain_mm = m["gain_mm"].number();
        mu.clamp = m["clamp"].range();
        const std::string ls = m["lip_side"].string();
        if (ls == "upper") mu.lip_side = LipSide::Upper;
        else if (ls == "lower") mu.lip_side = LipSide::Lower;
        else if (ls == "both") mu.lip_side = LipSide::Both;
        else m["lip_side"].fail("expected \"upper\", \"lower\" or \"both\", got \"" + ls + "\"");
        const auto k = static_cast<std::size_t>(id->value - kFirstLinearId);
        by_id[k] = std::move(mu);
        have[k] = true;
    }
    for (std::size_t k = 0; k < have.size(); ++k)
        if (!have[k])
            muscles.fail("muscle '" + std::string(kActuatorNames[k + kFirstLinearId]) + "' is missing");
    rig.linear = std::move(by_id);

    const Field oo = root["orbicularis_oris"];
    rig.orbicularis.centre = oo["centre"].vec3();
    rig.orbicularis.semi_axes = oo["semi_axes"].vec3();
    rig.orbicularis.shield_mm = oo["shield_mm"].number();
    rig.orbicularis.draw_gain = oo["draw_gain"].number();
    rig.orbicularis.protrusion_mm = oo["protrusion_mm"].number();
    rig.orbicularis.clamp = oo["clamp"].range();
    // Fields added by later versions of the model (docs/model.md 3, 4) default to the old model.
    if (oo.has("plateau")) {
        rig.orbicularis.plateau = oo["plateau"].number();
        if (!(rig.orbicularis.plateau >= 0 && rig.orbicularis.plateau < 1))
            oo["plateau"].fail("expected 0 <= plateau < 1");
    }
    if (oo.has("protrusion_tilt")) {
        rig.orbicularis.protrusion_tilt = oo["protrusion_tilt"].number();
        if (!(std::abs(rig.orbicularis.protrusion_tilt) <= kMaxProtrusionTilt))
            oo["protrusion_tilt"].fail("expected -0.9 <= protrusion_tilt <= 0.9 (every lip point moves forward)");
    }

    const Field jaw = root["jaw"];
    rig.jaw.pivot = jaw["pivot"].vec3();
    rig.jaw.axis = jaw["axis"].vec3();
    rig.jaw.max_angle_deg = jaw["max_angle_deg"].number();
    rig.jaw.clamp = jaw["clamp"].range(-1.0);  // the jaw may close past rest (rig.h)
    if (rig.jaw.clamp[0] > 0 || rig.jaw.clamp[1] <= 0)
        jaw["clamp"].fail("expected [min <= 0, max > 0] (0 is the rest pose)");
    if (jaw.has("corner_weight")) {
        rig.jaw.corner_weight = jaw["corner_weight"].number();
        if (!(rig.jaw.corner_weight >= 0 && rig.jaw.corner_weight <= 1))
            jaw["corner_weight"].fail("expected a weight in [0, 1]");
    }
    if (jaw.has("narrowing_mm")) {
        rig.jaw.narrowing_mm = jaw["narrowing_mm"].number();
        rig.jaw.narrowing_radius_mm = jaw["narrowing_radius_mm"].number();
        if (!(rig.jaw.narrowing_mm >= 0)) jaw["narrowing_mm"].fail("expected a length >= 0");
        if (!(rig.jaw.narrowing_radius_mm > 0) && rig.jaw.narrowing_mm > 0)
            jaw["narrowing_radius_mm"].fail("expected a positive length when narrowing_mm > 0");
    }
    rig.jaw.weight_vertices = jaw["weights"]["vertices"].indices();
    rig.jaw.weight_values = jaw["weights"]["values"].numbers();
    if (rig.jaw.weight_vertices.size() != rig.jaw.weight_values.size())
        jaw["weights"].fail("vertices and values differ in length");
    for (std::size_t i = 0; i < rig.jaw.weight_vertices.size(); ++i) {
        check_index(jaw["weights"]["vertices"][i], rig.jaw.weight_vertices[i], n);
        const double w = rig.jaw.weight_values[i];
        if (!(w >= 0 && w <= 1)) jaw["weights"]["values"][i].fail("expected a weight in [0, 1]");
    }

    const Field lab = root["vertex_labels"];
    rig.labels.lower.assign(static_cast<std::size_t>(n), 0.0);
    rig.labels.excluded.assign(static_cast<std::size_t>(n), 0);
    rig.labels.region.assign(static_cast<std::size_t>(n), 0);
    {
        const auto v = lab["lower"]["vertices"].indices();
        const auto w = lab["lower"]["values"].numbers();
        if (v.size() != w.size()) lab["lower"].fail("vertices and values differ in length");
        for (std::size_t i = 0; i < v.size(); ++i) {
            check_index(lab["lower"]["vertices"][i], v[i], n);
            if (!(w[i] >= 0 && w[i] <= 1)) lab["lower"]["values"][i].fail("expected a weight in [0, 1]");
            rig.labels.lower[static_cast<std::size_t>(v[i])] = w[i];
        }
    }
    const auto flag = [&](const char* key, auto&& set) {
        const auto v = lab[key].indices();
        for (std::size_t i = 0; i < v.size(); ++i) {
            check_index(lab[key][i], v[i], n);
            set(static_cast<std::size_t>(v[i]));
        }
    };
    flag("excluded", [&](std::size_t v) { rig.labels.excluded[v] = 1; });
    flag("lip", [&](std::size_t v) { rig.labels.region[v] = 1; });
    flag("interior", [&](std::size_t v) { rig.labels.region[v] = 2; });
    flag("eye", [&](std::size_t v) { rig.labels.region[v] = 3; });

    validate_rig(rig, where);
    return rig;
}

void write_rig(const std::filesystem::path& path, const Rig& rig) {
    validate_rig(rig, path.string());
    json doc;
    doc["format"] = "oris-rig";
    doc["version"] = rig.version;
    doc["id"] = rig.id;
    doc["mesh"] = {{"path", rig.mesh_path}, {"unit", rig.unit.name}, {"vertex_count", rig.original_vertex_count}};
    doc["lip_cut"] = json::array();
    for (const auto& c : rig.lip_cut) doc["lip_cut"].push_back({{"vertex", c.original}, {"faces", c.faces}});
    doc["landmarks"] = rig.landmarks.vertex;
    doc["lip_line"] = {{"upper", rig.lip_line_upper}, {"lower", rig.lip_line_lower}};
    doc["frame"] = {{"origin", to_json(rig.frame.origin)},
                    {"x", to_json(rig.frame.x)},
                    {"y", to_json(rig.frame.y)},
                    {"z", to_json(rig.frame.z)}};
    doc["face_scale_mm"] = rig.face_scale_mm;
    doc["muscles"] = json::array();
    for (const auto& m : rig.linear)
        doc["muscles"].push_back({{"name", m.name},
                                  {"side", side_name(m.side)},
                                  {"attachment", to_json(m.attachment)},
                                  {"insertion", to_json(m.insertion)},
                                  {"zone_deg", m.zone_deg},
                                  {"falloff_start_mm", m.falloff_start_mm},
                                  {"falloff_finish_mm", m.falloff_finish_mm},
                                  {"gain_mm", m.gain_mm},
                                  {"clamp", to_json(m.clamp)},
                                  {"lip_side", lip_side_name(m.lip_side)}});
    const auto& oo = rig.orbicularis;
    doc["orbicularis_oris"] = {{"name", "orbicularis_oris"},
                               {"centre", to_json(oo.centre)},
                               {"semi_axes", to_json(oo.semi_axes)},
                               {"shield_mm", oo.shield_mm},
                               {"draw_gain", oo.draw_gain},
                               {"protrusion_mm", oo.protrusion_mm},
                               {"plateau", oo.plateau},
                               {"protrusion_tilt", oo.protrusion_tilt},
                               {"clamp", to_json(oo.clamp)}};
    doc["jaw"] = {{"name", "jaw"},
                  {"pivot", to_json(rig.jaw.pivot)},
                  {"axis", to_json(rig.jaw.axis)},
                  {"max_angle_deg", rig.jaw.max_angle_deg},
                  {"clamp", to_json(rig.jaw.clamp)},
                  {"corner_weight", rig.jaw.corner_weight},
                  {"narrowing_mm", rig.jaw.narrowing_mm},
                  {"narrowing_radius_mm", rig.jaw.narrowing_radius_mm},
                  {"weights", sparse(rig.jaw.weight_vertices, rig.jaw.weight_values)}};
    std::vector<int> lv, excl, lip, interior, eye;
    std::vector<double> lw;
    for (std::size_t v = 0; v < rig.labels.lower.size(); ++v) {
        if (rig.labels.lower[v] > 0) {
            lv.push_back(static_cast<int>(v));
            lw.push_back(rig.labels.lower[v]);
        }
        if (rig.labels.excluded[v]) excl.push_back(static_cast<int>(v));
        const int r = rig.labels.region[v];
        if (r == 1) lip.push_back(static_cast<int>(v));
        if (r == 2) interior.push_back(static_cast<int>(v));
        if (r == 3) eye.push_back(static_cast<int>(v));
    }
    doc["vertex_labels"] = {{"lower", sparse(lv, lw)},
                            {"excluded", excl},
                            {"lip", lip},
                            {"interior", interior},
                            {"eye", eye}};
    jsonio::check_utf8(doc, path.string());  // the id and mesh path may come from a file name
    write_file_atomically(path, [&](std::ostream& out) {
        pretty(out, doc, 0);
        out << '\n';
    });
}

Mesh apply_lip_cut(const Mesh& original, const Rig& rig) {
    if (original.vertex_count() != rig.original_vertex_count)
        throw InvalidInput(original.source + ": has " + std::to_string(original.vertex_count()) +
                           " vertices but the rig was made for " +
                           std::to_string(rig.original_vertex_count));
    Mesh m = original;
    for (const auto& c : rig.lip_cut) {
        const int copy = m.vertex_count();
        m.positions.push_back(m.positions[static_cast<std::size_t>(c.original)]);
        for (int f : c.faces) {
            if (f < 0 || f >= m.face_count())
                throw InvalidInput(original.source + ": lip cut names face " + std::to_string(f) +
                                   " but the mesh has " + std::to_string(m.face_count()));
            bool found = false;
            for (int& v : m.faces[static_cast<std::size_t>(f)])
                if (v == c.original) {
                    v = copy;
                    found = true;
                }
            if (!found)
                throw InvalidInput(original.source + ": lip cut: face " + std::to_string(f) +
                                   " does not use vertex " + std::to_string(c.original));
        }
    }
    return m;
}

RiggedFace load_rigged_face(const std::filesystem::path& rig_path) {
    RiggedFace rf;
    rf.rig = read_rig(rig_path);
    std::filesystem::path mp = rf.rig.mesh_path;
    if (mp.is_relative()) mp = rig_path.parent_path() / mp;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(mp, ec))
        throw IoError(rig_path.string() + ": mesh.path: " + mp.string() + ": no such mesh file");
    const Mesh original = read_mesh(mp, rf.rig.unit);
    rf.mesh = apply_lip_cut(original, rf.rig);
    return rf;
}

}  // namespace oris::rig
