#include "cli/common.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"

#ifndef ORIS_SOURCE_DIR
#define ORIS_SOURCE_DIR "."
#endif

namespace oris::cli {

std::filesystem::path samples_dir() {
    if (const char* env = std::getenv("ORIS_SAMPLES")) return env;
    // An installed program (P/bin/oris) finds the samples installed beside it (P/share/oris/samples);
    // the program in the build tree finds the source tree's.
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto installed = exe.parent_path().parent_path() / "share" / "oris" / "samples";
        if (std::filesystem::is_directory(installed, ec)) return installed;
    }
    return std::filesystem::path(ORIS_SOURCE_DIR) / "samples";
}

CLI::App& subcommand_group(CLI::App& app, const std::string& name, const std::string& description) {
    const auto same = app.get_subcommands([&](CLI::App* sub) { return sub->get_name() == name; });
    if (!same.empty()) return *same.front();
    CLI::App* group = app.add_subcommand(name, description);
    group->require_subcommand(1);
    return *group;
}

Activations parse_set(const std::string& spec, const rig::Rig& rig, Channels* channels) {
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
        const auto eye = std::find(rig::kEyeActuatorNames.begin(), rig::kEyeActuatorNames.end(), name);
        const auto tongue = std::find(rig::kTongueActuatorNames.begin(), rig::kTongueActuatorNames.end(), name);
        const bool is_eye = channels && eye != rig::kEyeActuatorNames.end();
        const bool is_tongue = channels && tongue != rig::kTongueActuatorNames.end();
        if (!id && !is_eye && !is_tongue) {
            std::string names;
            for (auto n : kActuatorNames) names += (names.empty() ? "" : ", ") + std::string(n);
            if (channels) {
                for (auto n : rig::kEyeActuatorNames) names += ", " + std::string(n);
                for (auto n : rig::kTongueActuatorNames) names += ", " + std::string(n);
            }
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
        const int k = is_eye ? static_cast<int>(eye - rig::kEyeActuatorNames.begin())
                             : static_cast<int>(tongue - rig::kTongueActuatorNames.begin());
        const std::array<double, 2> r = id         ? rig.clamp(id->value)
                                         : is_tongue ? std::array<double, 2>{0.0, 1.0}
                                         : k < rig::kCheekRaiseL ? rig::kBlinkRange
                                         : k == rig::kLipTuck    ? rig::kLipTuckRange
                                                                 : rig::kCheekRaiseRange;
        if (v < r[0] || v > r[1]) {
            throw InvalidInput("--set: " + name + "=" + value + " is out of range [" + general(r[0]) +
                               ", " + general(r[1]) + "]");
        }
        if (id) a[id->value] = v;
        else if (is_eye) channels->eyes[static_cast<std::size_t>(k)] = v;
        else channels->tongue[static_cast<std::size_t>(k)] = v;
    }
    return a;
}

nlohmann::ordered_json lip_mm_json(const LipDimensions& mm) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (int i = 0; i < kLipDimCount; ++i)
        j[std::string(kLipDimNames[static_cast<std::size_t>(i)]) + "_mm"] =
            *mm.mm[static_cast<std::size_t>(i)];
    return j;
}

nlohmann::ordered_json lip_json(const rig::LipMeasurement& lips, double face_scale_mm) {
    nlohmann::ordered_json norm;
    for (int i = 0; i < kLipDimCount; ++i)
        norm[std::string(kLipDimNames[static_cast<std::size_t>(i)])] =
            *lips.normalised.mm[static_cast<std::size_t>(i)];
    return {{"mm", lip_mm_json(lips.mm)}, {"normalised", norm}, {"face_scale_mm", face_scale_mm}};
}

nlohmann::ordered_json contractions_json(const Activations& a) {
    nlohmann::ordered_json set = nlohmann::ordered_json::object();
    for (int i = 0; i < kActuatorCount; ++i)
        if (a[i] != 0) set[std::string(kActuatorNames[static_cast<std::size_t>(i)])] = a[i];
    return set;
}

}  // namespace oris::cli
