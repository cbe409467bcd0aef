#include "fit/viseme_targets.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fit/fit_pose.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"

namespace oris::fit {
namespace {

// ordered: targets keep the file's order
using json = nlohmann::ordered_json;
using nlohmann::ordered_json;

LipDimensions dims_from(const json& j, const std::string& where) {
    return j.is_null() ? LipDimensions{} : jsonio::lip_dims_from_json(j, where);
}

}  // namespace

VisemeTargets read_viseme_targets(const std::filesystem::path& path) {
    const std::string file = path.string();
    json j = jsonio::read_document<json>(path, "viseme targets", "oris-viseme-targets");
    VisemeTargets t;
    if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
        throw InvalidInput(file + ": version: expected 1");
    t.version = 1;
    if (j.contains("source") && j["source"].is_string()) t.source = j["source"].get<std::string>();
    if (!j.contains("phone_set") || !j["phone_set"].is_string())
        throw InvalidInput(file + ": phone_set: expected a string (\"arpabet\", \"dectalk\", ...)");
    t.phone_set = j["phone_set"].get<std::string>();
    if (j.contains("face_scale_mm") && !j["face_scale_mm"].is_null()) {
        const auto& s = j["face_scale_mm"];
        if (!s.is_number() || !std::isfinite(s.get<double>()) || s.get<double>() <= 0)
            throw InvalidInput(file + ": face_scale_mm: expected a number > 0 or null, got " +
                               s.dump());
        t.face_scale_mm = s.get<double>();
    }
    if (!j.contains("targets") || !j["targets"].is_object())
        throw InvalidInput(file + ": targets: expected an object keyed by phone label");
    for (auto it = j["targets"].begin(); it != j["targets"].end(); ++it) {
        const std::string where = file + ": targets." + it.key();
        const json& e = it.value();
        if (!e.is_object()) throw InvalidInput(where + ": expected an object");
        for (auto k = e.begin(); k != e.end(); ++k)
            if (k.key() != "mm" && k.key() != "normalised" && k.key() != "spread_mm" &&
                k.key() != "samples" && k.key() != "frames" && k.key() != "observations" &&
                k.key() != "spread_normalised" && k.key() != "outliers")
                throw InvalidInput(where + "." + k.key() +
                                   ": unknown field (expected mm, normalised, spread_mm, "
                                   "samples, frames, observations, spread_normalised, outliers)");
        VisemeTarget v;
        v.label = it.key();
        v.mm = dims_from(e.value("mm", json()), where + ".mm");
        v.normalised = dims_from(e.value("normalised", json()), where + ".normalised");
        v.spread_mm = dims_from(e.value("spread_mm", json()), where + ".spread_mm");
        bool any_mm = false, any_norm = false;
        for (const auto& x : v.mm.mm) any_mm = any_mm || x.has_value();
        for (const auto& x : v.normalised.mm) any_norm = any_norm || x.has_value();
        if (!any_mm && !any_norm)
            throw InvalidInput(where + ": no dimension observed in mm or normalised");
        if (any_mm) check_target(v.mm, where + ".mm");
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto& s = v.spread_mm.mm[static_cast<std::size_t>(i)];
            if (s && *s < 0)
                throw InvalidInput(where + ".spread_mm." +
                                   std::string(kLipDimNames[static_cast<std::size_t>(i)]) +
                                   ": a spread cannot be negative");
        }
        if (e.contains("samples")) {
            if (!e["samples"].is_number_integer() || e["samples"].get<int>() < 0)
                throw InvalidInput(where + ".samples: expected an integer >= 0");
            v.samples = e["samples"].get<int>();
        }
        if (e.contains("frames")) {
            if (!e["frames"].is_array())
                throw InvalidInput(where + ".frames: expected an array of frame indices");
            for (const auto& f : e["frames"]) {
                if (!f.is_number_integer() || f.get<int>() < 0)
                    throw InvalidInput(where + ".frames: expected frame indices >= 0, got " +
                                       f.dump());
                v.frames.push_back(f.get<int>());
            }
        }
        v.spread_normalised = dims_from(e.value("spread_normalised", json()), where + ".spread_normalised");
        if (e.contains("observations")) {
            if (!e["observations"].is_array())
                throw InvalidInput(where + ".observations: expected an array");
            std::size_t n = 0;
            for (const auto& o : e["observations"]) {
                const std::string w = where + ".observations[" + std::to_string(n++) + "]";
                if (!o.is_object() || !o.contains("clip") || !o["clip"].is_string())
                    throw InvalidInput(w + ".clip: expected a string");
                if (!o.contains("frame") || !o["frame"].is_number_integer() || o["frame"].get<int>() < 0)
                    throw InvalidInput(w + ".frame: expected a frame index >= 0");
                TargetObservation ob;
                ob.clip = o["clip"].get<std::string>();
                ob.frame = o["frame"].get<int>();
                ob.mm = dims_from(o.value("mm", json()), w + ".mm");
                ob.normalised = dims_from(o.value("normalised", json()), w + ".normalised");
                v.observations.push_back(std::move(ob));
            }
        }
        if (e.contains("outliers")) {
            if (!e["outliers"].is_array()) throw InvalidInput(where + ".outliers: expected an array of strings");
            for (const auto& o : e["outliers"]) {
                if (!o.is_string()) throw InvalidInput(where + ".outliers: expected strings, got " + o.dump());
                v.outliers.push_back(o.get<std::string>());
            }
        }
        t.targets.push_back(std::move(v));
    }
    if (j.contains("sources")) {
        if (!j["sources"].is_array()) throw InvalidInput(file + ": sources: expected an array");
        std::size_t n = 0;
        for (const auto& s : j["sources"]) {
            const std::string w = file + ": sources[" + std::to_string(n++) + "]";
            if (!s.is_object() || !s.contains("clip") || !s["clip"].is_string())
                throw InvalidInput(w + ".clip: expected a string");
            TargetSource src;
            src.clip = s["clip"].get<std::string>();
            if (s.contains("talker") && s["talker"].is_string()) src.talker = s["talker"].get<std::string>();
            if (s.contains("face_scale_mm") && !s["face_scale_mm"].is_null()) {
                const auto& f = s["face_scale_mm"];
                if (!f.is_number() || !std::isfinite(f.get<double>()) || f.get<double>() <= 0)
                    throw InvalidInput(w + ".face_scale_mm: expected a number > 0 or null");
                src.face_scale_mm = f.get<double>();
            }
            t.sources.push_back(std::move(src));
        }
    }
    return t;
}

void write_viseme_targets(const std::filesystem::path& path, const VisemeTargets& t) {
    ordered_json j;
    j["format"] = "oris-viseme-targets";
    j["version"] = 1;
    j["source"] = t.source;
    j["phone_set"] = t.phone_set;
    j["face_scale_mm"] = t.face_scale_mm ? ordered_json(*t.face_scale_mm) : ordered_json(nullptr);
    if (!t.sources.empty()) {
        ordered_json sources = ordered_json::array();
        for (const auto& s : t.sources)
            sources.push_back({{"clip", s.clip},
                               {"talker", s.talker},
                               {"face_scale_mm", s.face_scale_mm ? ordered_json(*s.face_scale_mm) : ordered_json(nullptr)}});
        j["sources"] = sources;
    }
    ordered_json targets = ordered_json::object();
    for (const auto& v : t.targets) {
        const std::string where = "targets." + v.label;
        ordered_json e = {{"mm", jsonio::lip_dims_to_json(v.mm, where + ".mm")},
                          {"normalised", jsonio::lip_dims_to_json(v.normalised, where + ".normalised")},
                          {"spread_mm", jsonio::lip_dims_to_json(v.spread_mm, where + ".spread_mm")},
                          {"samples", v.samples},
                          {"frames", v.frames}};
        if (!v.observations.empty()) {
            e["spread_normalised"] = jsonio::lip_dims_to_json(v.spread_normalised, where + ".spread_normalised");
            e["outliers"] = v.outliers;
            ordered_json obs = ordered_json::array();
            for (const auto& o : v.observations)
                obs.push_back({{"clip", o.clip},
                               {"frame", o.frame},
                               {"mm", jsonio::lip_dims_to_json(o.mm, where + ".observations.mm")},
                               {"normalised", jsonio::lip_dims_to_json(o.normalised, where + ".observations.normalised")}});
            e["observations"] = obs;
        }
        targets[v.label] = e;
    }
    j["targets"] = targets;
    jsonio::check_utf8(j, path.string());  // the sources are clips' paths
    const std::string text = j.dump(2) + "\n";
    write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

}  // namespace oris::fit
