#include "library/viseme_library.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"

namespace oris::library {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kMaxContraction = 10.0;  // header contract: values beyond 10 are refused
// Muscles only pull (>= 0); the jaw may close past rest down to -1 (rig/rig.h, Jaw::clamp).
double min_contraction(int id) { return id == kJawId ? -1.0 : 0.0; }
std::string range_text(int id) { return id == kJawId ? "[-1, 10]" : "[0, 10]"; }
constexpr const char* kFormatName = "oris-viseme-library";

double finite_or_throw(double v, const std::string& where) {
    if (!std::isfinite(v)) throw InvalidInput(where + ": not a finite number");
    return v;
}

// ---- writing ---------------------------------------------------------------------------------

ordered_json entry_to_json(const LibraryEntry& e, const std::string& where) {
    ordered_json j = ordered_json::object();
    ordered_json c = ordered_json::object();
    for (int i = 0; i < kActuatorCount; ++i) {
        const double v = e.contractions[i];
        const std::string name(kActuatorNames[static_cast<std::size_t>(i)]);
        finite_or_throw(v, where + ".contractions." + name);
        if (v < min_contraction(i) || v > kMaxContraction)
            throw InvalidInput(where + ".contractions." + name + ": " + std::to_string(v) +
                               " outside " + range_text(i));
        if (v != 0.0) c[name] = v;
    }
    j["contractions"] = c;
    if (e.target_mm || e.target_normalised) {
        ordered_json t = ordered_json::object();
        if (e.target_mm) t["mm"] = jsonio::lip_dims_to_json(*e.target_mm, where + ".targets.mm");
        if (e.target_normalised)
            t["normalised"] = jsonio::lip_dims_to_json(*e.target_normalised, where + ".targets.normalised");
        j["targets"] = t;
    }
    if (e.provenance) {
        const Provenance& p = *e.provenance;
        ordered_json pj = ordered_json::object();
        pj["source"] = p.source;
        pj["frames"] = p.frames;
        pj["samples"] = p.samples;
        pj["spread_mm"] = jsonio::lip_dims_to_json(p.spread_mm, where + ".provenance.spread_mm");
        pj["fit_residual_mm"] =
            p.fit_residual_mm ? ordered_json(finite_or_throw(*p.fit_residual_mm,
                                                             where + ".provenance.fit_residual_mm"))
                              : ordered_json(nullptr);
        pj["method"] = p.method;
        if (!p.clips.empty()) pj["clips"] = p.clips;
        j["provenance"] = pj;
    }
    return j;
}

// ---- reading ---------------------------------------------------------------------------------

const json& member(const json& j, const char* key, const std::string& where) {
    if (!j.is_object() || !j.contains(key)) throw InvalidInput(where + "." + key + ": missing");
    return j.at(key);
}

double number(const json& j, const std::string& where) {
    if (!j.is_number()) throw InvalidInput(where + ": expected a number, got " + j.dump());
    return finite_or_throw(j.get<double>(), where);
}

std::vector<std::string> strings(const json& j, const std::string& where) {
    if (!j.is_array()) throw InvalidInput(where + ": expected an array of strings");
    std::vector<std::string> out;
    for (const auto& s : j) {
        if (!s.is_string()) throw InvalidInput(where + ": expected strings, got " + s.dump());
        out.push_back(s.get<std::string>());
    }
    return out;
}

std::string text_field(const json& j, const char* key, const std::string& where) {
    const json& v = member(j, key, where);
    if (!v.is_string()) throw InvalidInput(where + "." + key + ": expected a string");
    return v.get<std::string>();
}

int count_field(const json& j, const char* key, const std::string& where) {
    const json& v = member(j, key, where);
    if (!v.is_number_integer() || v.get<int>() < 0)
        throw InvalidInput(where + "." + key + ": expected an integer >= 0");
    return v.get<int>();
}

ordered_json build_to_json(const BuildRecord& b) {
    ordered_json clips = ordered_json::array();
    for (const auto& c : b.clips)
        clips.push_back({{"clip", c.clip}, {"talker", c.talker}, {"timings", c.timings}, {"frames", c.frames},
                         {"valid", c.valid}, {"segments", c.segments}, {"key_postures", c.key_postures},
                         {"status", c.status}});
    ordered_json cov = ordered_json::array();
    for (const auto& r : b.coverage)
        cov.push_back({{"code", r.code}, {"observed", r.observed}, {"labels", r.labels}, {"method", r.method},
                       {"residual_mm", r.residual_mm ? ordered_json(finite_or_throw(*r.residual_mm, "build.coverage." + r.code))
                                                     : ordered_json(nullptr)},
                       {"outliers", r.outliers}});
    return {{"clips", clips}, {"coverage", cov}};
}

BuildRecord build_from_json(const json& j) {
    if (!j.is_object()) throw InvalidInput("build: expected an object");
    BuildRecord b;
    const json& clips = member(j, "clips", "build");
    if (!clips.is_array()) throw InvalidInput("build.clips: expected an array");
    for (std::size_t i = 0; i < clips.size(); ++i) {
        const std::string w = "build.clips[" + std::to_string(i) + "]";
        const json& c = clips[i];
        b.clips.push_back({text_field(c, "clip", w), text_field(c, "talker", w), text_field(c, "timings", w),
                           count_field(c, "frames", w), count_field(c, "valid", w), count_field(c, "segments", w),
                           count_field(c, "key_postures", w), text_field(c, "status", w)});
    }
    const json& cov = member(j, "coverage", "build");
    if (!cov.is_array()) throw InvalidInput("build.coverage: expected an array");
    for (std::size_t i = 0; i < cov.size(); ++i) {
        const std::string w = "build.coverage[" + std::to_string(i) + "]";
        const json& r = cov[i];
        CoverageRow row;
        row.code = text_field(r, "code", w);
        if (viseme_index(row.code) < 0) throw InvalidInput(w + ".code: unknown DECtalk code '" + row.code + "'");
        row.observed = count_field(r, "observed", w);
        row.labels = strings(member(r, "labels", w), w + ".labels");
        row.method = text_field(r, "method", w);
        const json& res = member(r, "residual_mm", w);
        if (!res.is_null()) row.residual_mm = number(res, w + ".residual_mm");
        row.outliers = count_field(r, "outliers", w);
        b.coverage.push_back(std::move(row));
    }
    return b;
}

LibraryEntry entry_from_json(const json& j, const std::string& where) {
    if (!j.is_object()) throw InvalidInput(where + ": expected an object");
    for (auto it = j.begin(); it != j.end(); ++it)
        if (it.key() != "contractions" && it.key() != "targets" && it.key() != "provenance")
            throw InvalidInput(where + "." + it.key() +
                               ": unknown field (expected contractions, targets, provenance)");
    LibraryEntry e;
    const json& c = member(j, "contractions", where);
    if (!c.is_object()) throw InvalidInput(where + ".contractions: expected an object");
    for (auto it = c.begin(); it != c.end(); ++it) {
        const std::string w = where + ".contractions." + it.key();
        const auto id = find_actuator(it.key());
        if (!id) throw InvalidInput(w + ": unknown muscle");
        const double v = number(it.value(), w);
        if (v < min_contraction(id->value) || v > kMaxContraction)
            throw InvalidInput(w + ": " + it.value().dump() + " outside " + range_text(id->value));
        e.contractions[id->value] = v;
    }
    if (j.contains("targets")) {
        const json& t = j.at("targets");
        const std::string w = where + ".targets";
        if (!t.is_object()) throw InvalidInput(w + ": expected an object");
        for (auto it = t.begin(); it != t.end(); ++it)
            if (it.key() != "mm" && it.key() != "normalised")
                throw InvalidInput(w + "." + it.key() +
                                   ": unknown field (expected mm, normalised)");
        if (t.contains("mm")) e.target_mm = jsonio::lip_dims_from_json(t.at("mm"), w + ".mm");
        if (t.contains("normalised"))
            e.target_normalised = jsonio::lip_dims_from_json(t.at("normalised"), w + ".normalised");
    }
    if (j.contains("provenance")) {
        const json& p = j.at("provenance");
        const std::string w = where + ".provenance";
        if (!p.is_object()) throw InvalidInput(w + ": expected an object");
        Provenance pr;
        if (p.contains("source")) {
            if (!p.at("source").is_string()) throw InvalidInput(w + ".source: expected a string");
            pr.source = p.at("source").get<std::string>();
        }
        if (p.contains("frames")) {
            const json& f = p.at("frames");
            if (!f.is_array()) throw InvalidInput(w + ".frames: expected an array of integers");
            for (std::size_t i = 0; i < f.size(); ++i) {
                if (!f[i].is_number_integer())
                    throw InvalidInput(w + ".frames[" + std::to_string(i) +
                                       "]: expected an integer");
                pr.frames.push_back(f[i].get<int>());
            }
        }
        if (p.contains("samples")) {
            if (!p.at("samples").is_number_integer() || p.at("samples").get<int>() < 0)
                throw InvalidInput(w + ".samples: expected a non-negative integer");
            pr.samples = p.at("samples").get<int>();
        }
        if (p.contains("spread_mm"))
            pr.spread_mm = jsonio::lip_dims_from_json(p.at("spread_mm"), w + ".spread_mm");
        if (p.contains("fit_residual_mm") && !p.at("fit_residual_mm").is_null())
            pr.fit_residual_mm = number(p.at("fit_residual_mm"), w + ".fit_residual_mm");
        if (p.contains("method")) {
            if (!p.at("method").is_string()) throw InvalidInput(w + ".method: expected a string");
            pr.method = p.at("method").get<std::string>();
        }
        if (p.contains("clips")) pr.clips = strings(p.at("clips"), w + ".clips");
        e.provenance = pr;
    }
    return e;
}

}  // namespace

int emotion_index(std::string_view name) {
    for (int i = 0; i < kEmotionCount; ++i)
        if (kEmotionNames[static_cast<std::size_t>(i)] == name) return i;
    return -1;
}

VisemeLibrary parse_library(std::string_view text, const std::string& name) {
    const json j = jsonio::parse_text<json>(text, name);
    try {
        if (!j.is_object()) throw InvalidInput("expected a JSON object");
        const json& fmt = member(j, "format", "");
        if (!fmt.is_string() || fmt.get<std::string>() != kFormatName)
            throw InvalidInput("format: expected \"" + std::string(kFormatName) + "\"");
        const json& ver = member(j, "version", "");
        if (!ver.is_number_integer() || ver.get<int>() < 1 ||
            ver.get<int>() > kLibraryFormatVersion)
            throw InvalidInput("version: expected 1.." + std::to_string(kLibraryFormatVersion) +
                               ", got " + ver.dump());
        VisemeLibrary lib;
        lib.version = ver.get<int>();
        const json& rig = member(j, "rig", "");
        const json& id = member(rig, "id", "rig");
        if (!id.is_string()) throw InvalidInput("rig.id: expected a string");
        lib.rig_id = id.get<std::string>();
        lib.face_scale_mm = number(member(rig, "face_scale_mm", "rig"), "rig.face_scale_mm");
        if (lib.face_scale_mm <= 0) throw InvalidInput("rig.face_scale_mm: expected > 0");

        const json& vis = member(j, "visemes", "");
        if (!vis.is_object())
            throw InvalidInput("visemes: expected an object keyed by DECtalk code");
        for (auto it = vis.begin(); it != vis.end(); ++it)
            if (viseme_index(it.key()) < 0)
                throw InvalidInput("visemes." + it.key() + ": unknown DECtalk code");
        std::string missing;
        for (int i = 0; i < kVisemeCount; ++i) {
            const std::string code(kVisemeCodes[static_cast<std::size_t>(i)]);
            if (!vis.contains(code)) {
                missing += (missing.empty() ? "" : ", ") + code;
                continue;
            }
            lib.visemes[static_cast<std::size_t>(i)] =
                entry_from_json(vis.at(code), "visemes." + code);
        }
        if (!missing.empty()) throw InvalidInput("visemes: missing " + missing);

        const json& emo = member(j, "emotions", "");
        if (!emo.is_object()) throw InvalidInput("emotions: expected an object keyed by emotion");
        for (auto it = emo.begin(); it != emo.end(); ++it)
            if (emotion_index(it.key()) < 0)
                throw InvalidInput("emotions." + it.key() + ": unknown emotion");
        for (int i = 0; i < kEmotionCount; ++i) {
            const std::string en(kEmotionNames[static_cast<std::size_t>(i)]);
            if (!emo.contains(en))
                missing += (missing.empty() ? "" : ", ") + en;
            else
                lib.emotions[static_cast<std::size_t>(i)] =
                    entry_from_json(emo.at(en), "emotions." + en);
        }
        if (!missing.empty()) throw InvalidInput("emotions: missing " + missing);
        if (j.contains("build")) lib.build = build_from_json(j.at("build"));
        return lib;
    } catch (const InvalidInput& e) {
        std::string msg = e.what();
        if (!msg.empty() && msg[0] == '.') msg.erase(0, 1);
        throw InvalidInput(name + ": " + msg);
    }
}

VisemeLibrary read_library(const std::filesystem::path& path) {
    return parse_library(jsonio::read_whole_file(path, "viseme library"), path.string());
}

std::string library_to_json(const VisemeLibrary& lib) {
    if (!std::isfinite(lib.face_scale_mm) || lib.face_scale_mm <= 0)
        throw InvalidInput("library: rig.face_scale_mm: expected a finite value > 0");
    ordered_json j;
    j["format"] = kFormatName;
    j["version"] = kLibraryFormatVersion;
    j["rig"] = {{"id", lib.rig_id}, {"face_scale_mm", lib.face_scale_mm}};
    ordered_json vis = ordered_json::object();
    for (int i = 0; i < kVisemeCount; ++i) {
        const std::string code(kVisemeCodes[static_cast<std::size_t>(i)]);
        vis[code] = entry_to_json(lib.visemes[static_cast<std::size_t>(i)], "visemes." + code);
    }
    j["visemes"] = vis;
    ordered_json emo = ordered_json::object();
    for (int i = 0; i < kEmotionCount; ++i) {
        const std::string en(kEmotionNames[static_cast<std::size_t>(i)]);
        emo[en] = entry_to_json(lib.emotions[static_cast<std::size_t>(i)], "emotions." + en);
    }
    j["emotions"] = emo;
    if (lib.build) j["build"] = build_to_json(*lib.build);
    jsonio::check_utf8(j, "library");  // the rig id and the build's sources come from file names
    return j.dump(2) + "\n";
}

void write_library(const std::filesystem::path& path, const VisemeLibrary& lib) {
    std::string text;
    try {
        text = library_to_json(lib);  // validate everything before touching the file
    } catch (const InvalidInput& e) {
        throw InvalidInput(path.string() + ": " + e.what());
    }
    write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace oris::library
