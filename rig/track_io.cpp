#include "rig/track_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <limits>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"
#include "rig/vocab/text.h"

namespace oris {
namespace {

using nlohmann::ordered_json;

double finite(double v, const std::string& field) {
    if (!std::isfinite(v)) throw InvalidInput("lip track: " + field + ": not a finite number");
    return v;
}

template <class T>
T get(const nlohmann::json& j, const char* key, const std::string& where) {
    if (!j.contains(key)) throw InvalidInput(where + "." + key + ": missing");
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        // an integer that fits: a float or a huge integer is not cut down to one
        const auto& v = j.at(key);
        if (!v.is_number_integer() || v.template get<std::int64_t>() < std::numeric_limits<T>::min() ||
            v.template get<std::int64_t>() > std::numeric_limits<T>::max())
            throw InvalidInput(where + "." + key + ": expected an integer, got " + v.dump().substr(0, 40));
    }
    try {
        return j.at(key).get<T>();
    } catch (const nlohmann::json::exception&) {
        throw InvalidInput(where + "." + key + ": wrong type (" + j.at(key).dump().substr(0, 40) + ")");
    }
}

}  // namespace

void write_lip_track(const std::filesystem::path& path, const LipTrack& t) {
    const std::string ext = lower_extension(path);
    if (ext == ".tsv") {
        write_file_atomically(path, [&](std::ostream& out) {
            out << "time_s\tvalid\tconfidence";
            for (auto n : kLipDimNames) out << '\t' << n << "_mm";
            out << '\n' << std::setprecision(6) << std::fixed;
            for (const auto& f : t.frames) {
                out << finite(f.time_s, "time_s") << '\t' << (f.valid ? 1 : 0) << '\t' << f.confidence;
                for (int i = 0; i < kLipDimCount; ++i) {
                    const auto& v = f.mm.mm[static_cast<std::size_t>(i)];
                    out << '\t';
                    if (f.valid && v) out << finite(*v, "mm");  // empty cell: not observed / invalid
                }
                out << '\n';
            }
        });
        return;
    }
    if (ext != ".json") throw InvalidInput(path.string() + ": a lip track is written as .json or .tsv");
    ordered_json j;
    j["format"] = "oris-lip-track";
    j["version"] = t.version;
    j["source"] = t.source;
    j["profile"] = t.profile ? ordered_json(*t.profile) : ordered_json(nullptr);
    j["fps"] = finite(t.fps, "fps");
    j["width"] = t.width;
    j["height"] = t.height;
    j["mm_per_px"] = finite(t.mm_per_px, "mm_per_px");
    j["scale_source"] = t.scale_source;
    j["face_scale_px"] = finite(t.face_scale_px, "face_scale_px");
    j["neutral_mm"] = jsonio::lip_dims_to_json(t.neutral_mm, "lip track: neutral_mm");
    if (!t.neutral_method.empty()) j["neutral_method"] = t.neutral_method;
    if (!t.lip_refinement.empty()) j["lip_refinement"] = t.lip_refinement;
    if (!t.lip_closure.empty()) j["lip_closure"] = t.lip_closure;
    ordered_json frames = ordered_json::array();
    for (const auto& f : t.frames) {
        ordered_json fj;
        fj["index"] = f.index;
        fj["time_s"] = finite(f.time_s, "time_s");
        fj["valid"] = f.valid;
        fj["confidence"] = finite(f.confidence, "confidence");
        if (f.valid) {
            ordered_json pts = ordered_json::array();
            for (const auto& p : f.mouth_px) pts.push_back({finite(p.x, "mouth_px"), finite(p.y, "mouth_px")});
            fj["mouth_px"] = pts;
        } else {
            fj["mouth_px"] = nullptr;
        }
        if (f.head_pose) {
            const auto& h = *f.head_pose;
            fj["head_pose"] = {{"rotation", {h.rotation.x, h.rotation.y, h.rotation.z}},
                               {"translation_mm", {h.translation_mm.x, h.translation_mm.y, h.translation_mm.z}},
                               {"yaw_deg", h.yaw_deg},
                               {"pitch_deg", h.pitch_deg},
                               {"roll_deg", h.roll_deg}};
        } else {
            fj["head_pose"] = nullptr;
        }
        fj["px"] = jsonio::lip_dims_to_json(f.px, "lip track: px");
        fj["mm"] = jsonio::lip_dims_to_json(f.mm, "lip track: mm");
        fj["normalised"] = jsonio::lip_dims_to_json(f.normalised, "lip track: normalised");
        frames.push_back(std::move(fj));
    }
    j["frames"] = std::move(frames);
    jsonio::check_utf8(j, path.string());
    write_file_atomically(path, [&](std::ostream& out) { out << j.dump(1) << '\n'; });
}

LipTrack read_lip_track(const std::filesystem::path& path) {
    const std::string where = path.string();
    if (lower_extension(path) != ".json")
        throw InvalidInput(where + ": read the JSON form of a lip track (TSV files are for spreadsheets)");
    nlohmann::json j = jsonio::read_document(path, "lip track", "oris-lip-track");
    LipTrack t;
    t.version = get<int>(j, "version", where);
    if (t.version != 1) throw InvalidInput(where + ": version " + std::to_string(t.version) + " is not supported");
    t.source = get<std::string>(j, "source", where);
    if (j.contains("profile") && !j["profile"].is_null()) t.profile = get<std::string>(j, "profile", where);
    t.fps = get<double>(j, "fps", where);
    t.width = get<int>(j, "width", where);
    t.height = get<int>(j, "height", where);
    t.mm_per_px = get<double>(j, "mm_per_px", where);
    t.scale_source = get<std::string>(j, "scale_source", where);
    t.face_scale_px = get<double>(j, "face_scale_px", where);
    if (!(t.fps > 0) || t.width <= 0 || t.height <= 0 || !(t.mm_per_px > 0))
        throw InvalidInput(where + ": fps, width, height and mm_per_px must be positive");
    t.neutral_mm = jsonio::lip_dims_from_json(j.at("neutral_mm"), where + ": neutral_mm");
    // Optional (recorded since capture could choose them).
    if (j.contains("neutral_method")) t.neutral_method = get<std::string>(j, "neutral_method", where);
    if (j.contains("lip_refinement")) t.lip_refinement = get<std::string>(j, "lip_refinement", where);
    if (j.contains("lip_closure")) t.lip_closure = get<std::string>(j, "lip_closure", where);
    if (!j.contains("frames") || !j["frames"].is_array()) throw InvalidInput(where + ": frames: expected an array");
    for (std::size_t i = 0; i < j["frames"].size(); ++i) {
        const auto& fj = j["frames"][i];
        const std::string fw = where + ": frames[" + std::to_string(i) + "]";
        LipFrame f;
        f.index = get<int>(fj, "index", fw);
        f.time_s = get<double>(fj, "time_s", fw);
        f.valid = get<bool>(fj, "valid", fw);
        f.confidence = get<double>(fj, "confidence", fw);
        if (fj.contains("mouth_px") && !fj["mouth_px"].is_null()) {
            const auto& pts = fj["mouth_px"];
            if (!pts.is_array() || pts.size() != kMouthPointCount)
                throw InvalidInput(fw + ".mouth_px: expected 20 [x, y] points");
            for (std::size_t k = 0; k < kMouthPointCount; ++k) {
                if (!pts[k].is_array() || pts[k].size() != 2 || !pts[k][0].is_number() || !pts[k][1].is_number())
                    throw InvalidInput(fw + ".mouth_px[" + std::to_string(k) + "]: expected [x, y]");
                f.mouth_px[k] = {pts[k][0].get<double>(), pts[k][1].get<double>()};
            }
        }
        if (fj.contains("head_pose") && !fj["head_pose"].is_null()) {
            const auto& h = fj["head_pose"];
            HeadPose hp;
            const auto r = get<std::vector<double>>(h, "rotation", fw + ".head_pose");
            const auto tr = get<std::vector<double>>(h, "translation_mm", fw + ".head_pose");
            if (r.size() != 3 || tr.size() != 3) throw InvalidInput(fw + ".head_pose: expected 3-vectors");
            hp.rotation = {r[0], r[1], r[2]};
            hp.translation_mm = {tr[0], tr[1], tr[2]};
            hp.yaw_deg = get<double>(h, "yaw_deg", fw + ".head_pose");
            hp.pitch_deg = get<double>(h, "pitch_deg", fw + ".head_pose");
            hp.roll_deg = get<double>(h, "roll_deg", fw + ".head_pose");
            f.head_pose = hp;
        }
        f.px = jsonio::lip_dims_from_json(fj.at("px"), fw + ".px");
        f.mm = jsonio::lip_dims_from_json(fj.at("mm"), fw + ".mm");
        f.normalised = jsonio::lip_dims_from_json(fj.at("normalised"), fw + ".normalised");
        t.frames.push_back(std::move(f));
    }
    return t;
}

}  // namespace oris
