#include "fit/lip_model.h"

#include <cmath>
#include <numbers>
#include <string>

#include "fit/detail/lip_eval.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"

namespace oris::fit {

LipModel make_lip_model(const rig::Deformer& deformer) {
    const rig::Rig& rig = deformer.rig();
    const auto& rest = deformer.rest();
    LipModel m;
    std::array<int, kMouthPointCount> vertex{};
    for (int k = 0; k < kMouthPointCount; ++k) {
        const int v = rig.landmarks[lm68::kMouthFirst + k];
        if (v < 0 || static_cast<std::size_t>(v) >= rest.size())
            throw InvalidInput(
                "rig " + rig.id + ": mouth landmark " + std::to_string(lm68::kMouthFirst + k) +
                " is missing or outside the mesh (vertex " + std::to_string(v) + ")");
        vertex[static_cast<std::size_t>(k)] = v;
        m.points[static_cast<std::size_t>(k)].rest = rest[static_cast<std::size_t>(v)];
    }
    // Restrict each linear speech function's sparse basis to the landmark vertices (several
    // landmarks may share a vertex, so every match is taken).
    for (int id = kJawId; id < kParamCount; ++id) {
        const auto& B = deformer.basis(id);
        for (std::size_t j = 0; j < B.vertex.size(); ++j)
            for (int k = 0; k < kMouthPointCount; ++k)
                if (B.vertex[j] == vertex[static_cast<std::size_t>(k)])
                    m.points[static_cast<std::size_t>(k)].basis[static_cast<std::size_t>(id)] =
                        B.displacement[j];
    }
    const auto& jaw = rig.jaw;
    for (std::size_t j = 0; j < jaw.weight_vertices.size(); ++j)
        for (int k = 0; k < kMouthPointCount; ++k)
            if (jaw.weight_vertices[j] == vertex[static_cast<std::size_t>(k)])
                m.points[static_cast<std::size_t>(k)].jaw_weight = jaw.weight_values[j];
    m.x = rig.frame.x;
    m.y = rig.frame.y;
    m.z = rig.frame.z;
    m.jaw_pivot = jaw.pivot;
    m.jaw_axis = glm::normalize(jaw.axis);
    m.jaw_max_rad = jaw.max_angle_deg * std::numbers::pi / 180;
    for (int i = 0; i < kParamCount; ++i) {
        const auto r = rig.clamp(i);
        m.lower[static_cast<std::size_t>(i)] = r[0];
        m.upper[static_cast<std::size_t>(i)] = r[1];
    }
    m.face_scale_mm = rig.face_scale_mm;
    m.neutral = lip_dimensions(m, std::array<double, kParamCount>{});
    return m;
}

LipModel with_fixed_actuators(const LipModel& model,
                              const rig::Deformer& deformer,
                              const Activations& a) {
    LipModel m = model;
    const auto clamped = deformer.clamped(a);
    const rig::Rig& rig = deformer.rig();
    for (auto& p : m.points) p.offset = glm::dvec3(0.0);
    for (int id = kParamCount; id < kActuatorCount; ++id) {
        const double c = clamped[id];
        if (c == 0) continue;
        const auto& B = deformer.basis(id);
        for (std::size_t j = 0; j < B.vertex.size(); ++j)
            for (int k = 0; k < kMouthPointCount; ++k)
                if (B.vertex[j] == rig.landmarks[lm68::kMouthFirst + k])
                    m.points[static_cast<std::size_t>(k)].offset += c * B.displacement[j];
    }
    return m;
}

std::array<glm::dvec3, kMouthPointCount> mouth_points(const LipModel& model,
                                                      const std::array<double, kParamCount>& c) {
    std::array<glm::dvec3, kMouthPointCount> out{};
    for (int k = 0; k < kMouthPointCount; ++k) {
        const auto p = detail::point(model, k, c.data());
        out[static_cast<std::size_t>(k)] = {p.x, p.y, p.z};
    }
    return out;
}

LipDimensions lip_dimensions(const LipModel& model, const std::array<double, kParamCount>& c) {
    std::array<double, kLipDimCount> v{};
    detail::dimensions(model, c.data(), v.data());
    LipDimensions d;
    for (int i = 0; i < kLipDimCount; ++i)
        d.mm[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(i)];
    return d;
}

std::array<double, kParamCount> speech_params(const Activations& a) {
    std::array<double, kParamCount> c{};
    for (int i = 0; i < kParamCount; ++i) c[static_cast<std::size_t>(i)] = a[i];
    return c;
}

Activations to_activations(const std::array<double, kParamCount>& c) {
    Activations a;
    for (int i = 0; i < kParamCount; ++i) a[i] = c[static_cast<std::size_t>(i)];
    return a;
}

}  // namespace oris::fit
