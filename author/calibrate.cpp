// `oris rig calibrate`: the map file, the examples from a scan set, and the calibrated rig.

#include "author/calibrate.h"

#include <algorithm>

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

std::vector<ShapeRecipe> arkit_shape_map(const rig::Rig& rig) {
    // Each ARKit shape is a full (100 %) target: its muscle held at full contraction; the funnel
    // is the sphincter with the lips free to open (docs/model.md 6.6).
    auto full = [&](const std::string& shape, const std::string& muscle) {
        ShapeRecipe r;
        r.shape = shape;
        for (int id : match_actuators(muscle, "arkit map")) r.held.emplace_back(id, rig.clamp(id)[1]);
        return r;
    };
    std::vector<ShapeRecipe> m = {full("jawOpen", "jaw"), full("mouthPucker", "orbicularis_oris"),
                                  full("mouthShrugLower", "mentalis")};
    ShapeRecipe funnel = full("mouthFunnel", "orbicularis_oris");
    for (const char* f : {"jaw", "depressor_labii", "levator_labii_superioris"})
        for (int id : match_actuators(f, "arkit map")) funnel.free.push_back(id);
    m.push_back(funnel);
    const std::pair<const char*, const char*> sided[] = {
        {"mouthSmile", "zygomatic_major"},   {"mouthStretch", "risorius"},
        {"mouthLowerDown", "depressor_labii"}, {"mouthUpperUp", "levator_labii_superioris"},
        {"mouthFrown", "triangularis"},      {"noseSneer", "levator_labii_alaeque_nasi"},
        {"browInnerUp", "frontalis_inner"},  {"browOuterUp", "frontalis_outer"},
        {"browDown", "corrugator"}};
    for (const auto& [shape, muscle] : sided) {
        m.push_back(full(std::string(shape) + "_L", std::string(muscle) + "_l"));
        m.push_back(full(std::string(shape) + "_R", std::string(muscle) + "_r"));
    }
    return m;
}

Calibration calibrate_on_shapes(const rig::RiggedFace& face,
                                const ScanSet& set,
                                const std::vector<ShapeRecipe>& map,
                                const fit::CalibrationOptions& options) {
    std::vector<fit::CalibrationExample> examples;
    Calibration out;
    for (const auto& r : map) {
        const ScanShape* s = set.find(r.shape);
        if (!s)
            throw InvalidInput("shape map: '" + r.shape + "' is not a shape in " + set.dir.string() +
                               " (nor an _L/_R pair there)");
        fit::CalibrationExample ex;
        ex.name = r.shape;
        for (int k = 0; k < lm68::kCount; ++k)
            if (face.rig.landmarks.has(k))
                ex.landmarks[static_cast<std::size_t>(k)] = s->positions[static_cast<std::size_t>(face.rig.landmarks[k])];
        for (const auto& [id, c] : r.held) ex.held[static_cast<std::size_t>(id)] = c;
        ex.free = r.free;
        examples.push_back(std::move(ex));
        out.shapes.push_back(r.shape);
    }
    if (examples.empty()) throw InvalidInput("shape map: no shapes");
    const rig::Deformer deformer(face.rig, face.mesh);
    out.result = fit::calibrate_rig(deformer, examples, options);
    out.rig = fit::adjusted_rig(face.rig, face.mesh, out.result.adjustment);
    return out;
}

}  // namespace oris::author
