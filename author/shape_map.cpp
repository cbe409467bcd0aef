// The shape map (author/shape_map.h).

#include "author/shape_map.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/json_io.h"

namespace oris::author {
namespace {

// Adds actuator `id` to a recipe, refusing one named twice.
void add_to(ShapeRecipe& r, int id, std::optional<double> held, const std::string& where) {
    const bool twice = std::find(r.free.begin(), r.free.end(), id) != r.free.end() ||
                       std::any_of(r.held.begin(), r.held.end(), [&](const auto& h) { return h.first == id; });
    if (twice)
        throw InvalidInput(where + ": " + std::string(kActuatorNames[static_cast<std::size_t>(id)]) + " named twice");
    if (held) r.held.emplace_back(id, *held);
    else r.free.push_back(id);
}

}  // namespace

std::vector<ShapeRecipe> read_shape_map(const std::filesystem::path& path, const rig::Rig& rig) {
    const auto doc = jsonio::read_document<nlohmann::ordered_json>(path, "shape map", "oris-shape-map");
    const std::string file = path.string();
    if (!doc.contains("version") || doc["version"] != 1)
        throw InvalidInput(file + ": version: expected 1");
    if (!doc.contains("shapes") || !doc["shapes"].is_object() || doc["shapes"].empty())
        throw InvalidInput(file + ": shapes: expected an object naming at least one shape");
    std::vector<ShapeRecipe> out;
    for (auto it = doc["shapes"].begin(); it != doc["shapes"].end(); ++it) {
        const std::string where = file + ": shapes." + it.key();
        if (!it.value().is_object() || it.value().empty())
            throw InvalidInput(where + ": expected an object of muscle: contraction (or \"free\")");
        ShapeRecipe r;
        r.shape = it.key();
        for (auto m = it.value().begin(); m != it.value().end(); ++m) {
            const std::string mw = where + "." + m.key();
            const auto ids = match_actuators(m.key(), mw);
            std::optional<double> held;
            if (m.value().is_string() && m.value() == "free") {
            } else if (m.value().is_number()) {
                held = m.value().get<double>();
            } else {
                throw InvalidInput(mw + ": expected a contraction or \"free\", got " + m.value().dump());
            }
            for (int id : ids) {
                if (held) {
                    const auto range = rig.clamp(id);
                    if (!(std::isfinite(*held) && *held >= range[0] && *held <= range[1]))
                        throw InvalidInput(mw + ": " + general(*held) + " is outside " +
                                           std::string(kActuatorNames[static_cast<std::size_t>(id)]) + "'s range [" +
                                           general(range[0]) + ", " + general(range[1]) + "]");
                }
                add_to(r, id, held, mw);
            }
        }
        out.push_back(std::move(r));
    }
    return out;
}

std::vector<int> match_actuators(const std::string& name, const std::string& where) {
    if (const auto id = find_actuator(name)) return {id->value};
    const auto l = find_actuator(name + "_l"), r = find_actuator(name + "_r");
    if (l && r) return {l->value, r->value};
    throw InvalidInput(where + ": '" + name + "' is not a muscle (an actuator name such as "
                       "'zygomatic_major_l', or a pair's base name such as 'zygomatic_major')");
}

}  // namespace oris::author
