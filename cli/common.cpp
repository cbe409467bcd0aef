#include "cli/common.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "rig/measure.h"
#include "rig/vocab/errors.h"

#ifndef ORIS_SOURCE_DIR
#define ORIS_SOURCE_DIR "."
#endif

namespace oris::cli {

std::filesystem::path samples_dir() {
    if (const char* env = std::getenv("ORIS_SAMPLES")) return env;
    return std::filesystem::path(ORIS_SOURCE_DIR) / "samples";
}

Activations parse_set(const std::string& spec, const rig::Rig& rig) {
    Activations a;
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) continue;
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw InvalidInput("--set: '" + item + "': expected name=value");
        const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
        const auto id = find_actuator(name);
        if (!id) {
            std::string names;
            for (auto n : kActuatorNames) names += (names.empty() ? "" : ", ") + std::string(n);
            throw InvalidInput("--set: '" + name + "' is not a muscle (known: " + names + ")");
        }
        double v = 0;
        std::size_t used = 0;
        try {
            v = std::stod(value, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != value.size() || value.empty() || !std::isfinite(v))
            throw InvalidInput("--set: " + name + ": '" + value + "' is not a number");
        const auto r = rig.clamp(id->value);
        if (v < r[0] || v > r[1]) {
            std::ostringstream m;
            m << "--set: " << name << "=" << value << " is out of range [" << r[0] << ", " << r[1] << "]";
            throw InvalidInput(m.str());
        }
        a[id->value] = v;
    }
    return a;
}

nlohmann::ordered_json lip_json(const rig::Rig& rig,
                        const std::vector<glm::dvec3>& posed,
                        const std::vector<glm::dvec3>& rest) {
    const auto m = rig::measure_lips_full(rig, posed, rest);
    nlohmann::ordered_json mm, norm;
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        const std::string name(kLipDimNames[static_cast<std::size_t>(i)]);
        mm[name + "_mm"] = *m.mm[d];
        norm[name] = *m.normalised[d];
    }
    return {{"mm", mm}, {"normalised", norm}, {"face_scale_mm", rig.face_scale_mm}};
}

}  // namespace oris::cli
