// `oris rig calibrate`: the map file, the examples from a scan set, and the calibrated rig.

#include "author/calibrate.h"

#include <algorithm>

#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"

namespace oris::author {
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
