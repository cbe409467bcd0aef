#include "fit/activation_track_io.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <fstream>
#include <nlohmann/json.hpp>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"

namespace oris::fit {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

double finite(double v, const std::string& field) {
    if (!std::isfinite(v))
        throw InvalidInput("activation track: " + field + ": not a finite number");
    return v;
}

}  // namespace

void write_activation_track(const std::filesystem::path& path,
                            const TrackFit& fit,
                            const std::string& rig_id) {
    ordered_json j;
    j["format"] = "oris-activation-track";
    j["version"] = 1;
    j["rig"] = rig_id;
    j["source"] = fit.source;
    j["fps"] = finite(fit.fps, "fps");
    j["unit"] = fit.unit == TargetUnit::Normalised ? "normalised" : "mm";
    ordered_json names = ordered_json::array();
    for (int i = 0; i < kParamCount; ++i)
        names.push_back(std::string(kActuatorNames[static_cast<std::size_t>(i)]));
    j["actuators"] = names;
    j["report"] = {{"frames", fit.frames.size()},
                   {"fitted", fit.fitted},
                   {"skipped", fit.skipped},
                   {"usable", fit.usable},
                   {"iterations", fit.iterations},
                   {"final_cost", finite(fit.final_cost, "report.final_cost")},
                   {"time_ms", finite(fit.time_ms, "report.time_ms")},
                   {"max_residual_mm", finite(fit.max_residual_mm, "report.max_residual_mm")},
                   {"out_of_reach_frames", fit.out_of_reach_frames}};
    ordered_json frames = ordered_json::array();
    for (std::size_t n = 0; n < fit.frames.size(); ++n) {
        const auto& f = fit.frames[n];
        const std::string where = "frames[" + std::to_string(n) + "]";
        ordered_json fj = {{"index", f.index},
                           {"time_s", finite(f.time_s, where + ".time_s")},
                           {"fitted", f.fitted}};
        if (!f.fitted) {
            fj["skipped"] = f.skipped;
            frames.push_back(fj);
            continue;
        }
        ordered_json c = ordered_json::object();
        for (int i = 0; i < kParamCount; ++i)
            c[std::string(kActuatorNames[static_cast<std::size_t>(i)])] =
                finite(f.contractions[i], where + ".contractions");
        fj["contractions"] = c;
        ordered_json r = ordered_json::object();
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto& v = f.report.residual_mm.mm[static_cast<std::size_t>(i)];
            r[std::string(kLipDimNames[static_cast<std::size_t>(i)])] =
                v ? ordered_json(finite(*v, where + ".residual_mm")) : ordered_json(nullptr);
        }
        fj["residual_mm"] = r;
        fj["max_residual_mm"] = f.report.max_residual_mm();
        fj["usable"] = f.report.usable;
        fj["contour"] = f.used_contour;
        ordered_json miss = ordered_json::array();
        for (const auto& m : f.report.out_of_reach)
            miss.push_back({{"dim", std::string(kLipDimNames[static_cast<std::size_t>(m.dim)])},
                            {"residual_mm", m.residual_mm}});
        fj["out_of_reach"] = miss;
        frames.push_back(fj);
    }
    j["frames"] = frames;
    jsonio::check_utf8(j, path.string());
    const std::string text = j.dump(1) + "\n";
    write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

ActivationTrack read_activation_track(const std::filesystem::path& path) {
    const std::string file = path.string();
    json j = jsonio::read_document<json>(path, "activation track", "oris-activation-track");
    if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<std::int64_t>() != 1)
        throw InvalidInput(file + ": version: expected 1");
    ActivationTrack t;
    for (const auto& [key, field] : {std::pair{"rig", &t.rig_id}, std::pair{"source", &t.source}}) {
        if (!j.contains(key) || j[key].is_null()) continue;
        if (!j[key].is_string()) throw InvalidInput(file + ": " + key + ": expected a string");
        *field = j[key].get<std::string>();
    }
    if (!j.contains("fps") || !j["fps"].is_number() || !(j["fps"].get<double>() > 0))
        throw InvalidInput(file + ": fps: expected a number > 0");
    t.fps = j["fps"].get<double>();
    if (!j.contains("frames") || !j["frames"].is_array())
        throw InvalidInput(file + ": frames: expected an array");
    for (std::size_t n = 0; n < j["frames"].size(); ++n) {
        const json& f = j["frames"][n];
        const std::string where = file + ": frames[" + std::to_string(n) + "]";
        ActivationFrame af;
        if (!f.is_object() || !f.contains("index") || !f["index"].is_number_integer() ||
            f["index"].get<std::int64_t>() < 0 || f["index"].get<std::int64_t>() > std::numeric_limits<int>::max() ||
            !f.contains("time_s") || !f["time_s"].is_number() || !std::isfinite(f["time_s"].get<double>()) ||
            !f.contains("fitted") || !f["fitted"].is_boolean())
            throw InvalidInput(where + ": expected index (an integer >= 0), time_s (a number) and fitted (true/false)");
        af.index = f["index"].get<int>();
        af.time_s = f["time_s"].get<double>();
        af.fitted = f["fitted"].get<bool>();
        if (af.fitted) {
            if (!f.contains("contractions") || !f["contractions"].is_object())
                throw InvalidInput(where + ".contractions: expected an object");
            for (auto it = f["contractions"].begin(); it != f["contractions"].end(); ++it) {
                const auto id = find_actuator(it.key());
                if (!id)
                    throw InvalidInput(where + ".contractions." + it.key() + ": unknown muscle");
                if (!it.value().is_number() || !std::isfinite(it.value().get<double>()))
                    throw InvalidInput(where + ".contractions." + it.key() +
                                       ": expected a finite number");
                af.contractions[id->value] = it.value().get<double>();
            }
        }
        t.frames.push_back(af);
    }
    return t;
}

}  // namespace oris::fit
