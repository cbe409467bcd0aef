// Montreal Forced Aligner JSON: {"start", "end", "tiers": {"words"|"phones": {"entries":
// [[start, end, label], ...]}}}. The JSON reader also recognises Rhubarb's mouth cues.

#include <cmath>
#include <nlohmann/json.hpp>

#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/text.h"
#include "speech/formats/formats.h"

namespace oris::speech::formats {

using nlohmann::json;
using nlohmann::ordered_json;

double json_number(const json& j, const std::string& at) {
    if (!j.is_number()) throw InvalidInput(at + ": expected a number, got " + j.dump());
    const double v = j.get<double>();
    if (!std::isfinite(v)) throw InvalidInput(at + ": not finite");
    return v;
}

std::string json_string(const json& j, const std::string& at) {
    if (!j.is_string()) throw InvalidInput(at + ": expected a string, got " + j.dump());
    return j.get<std::string>();
}

namespace {

std::vector<Raw> mfa_tier(const json& tier, const std::string& path, const std::string& name) {
    if (!tier.is_object() || !tier.contains("entries") || !tier.at("entries").is_array())
        throw InvalidInput(name + ": " + path +
                           ".entries: expected an array of [start, end, label]");
    std::vector<Raw> out;
    const json& e = tier.at("entries");
    for (std::size_t i = 0; i < e.size(); ++i) {
        const std::string at = name + ": " + path + ".entries[" + std::to_string(i) + "]";
        if (!e[i].is_array() || e[i].size() != 3)
            throw InvalidInput(at + ": expected [start, end, label]");
        Raw r;
        r.start = json_number(e[i][0], at + "[0]");
        r.end = json_number(e[i][1], at + "[1]");
        r.label = json_string(e[i][2], at + "[2]");
        r.field = path + ".entries[" + std::to_string(i) + "]";
        out.push_back(r);
    }
    return out;
}

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

RawTranscript read_json(const std::string& text, const std::string& name) {
    const json j = jsonio::parse_text<json>(text, name);
    if (j.is_object() && j.contains("mouthCues")) return read_rhubarb_cues(j, name);  // Rhubarb Lip Sync
    RawTranscript out;
    if (!j.is_object() || !j.contains("tiers") || !j.at("tiers").is_object())
        throw InvalidInput(name +
                           ": tiers: missing (expected MFA JSON with \"tiers\", or Rhubarb "
                           "JSON with \"mouthCues\")");
    const json& tiers = j.at("tiers");
    if (j.contains("end")) out.end = json_number(j.at("end"), name + ": end");
    for (auto it = tiers.begin(); it != tiers.end(); ++it) {
        const std::string k = to_lower_ascii(it.key());
        const std::string path = "tiers." + it.key();
        if (ends_with(k, "phones") || ends_with(k, "phone"))
            out.phones = mfa_tier(it.value(), path, name);
        else if (ends_with(k, "words") || ends_with(k, "word"))
            out.words = mfa_tier(it.value(), path, name);
    }
    if (out.phones.empty() && !out.words)
        throw InvalidInput(name + ": tiers: no \"phones\" or \"words\" tier");
    return out;
}

std::string write_mfa_json(const PhonemeTimeline& tl) {
    ordered_json j;
    j["start"] = 0.0;
    j["end"] = tl.end_s();
    ordered_json entries = ordered_json::array();
    for (const auto& p : tl.phones) entries.push_back({p.start_s, p.end_s, code_label(p.code)});
    j["tiers"] = {{"phones", {{"type", "interval"}, {"entries", entries}}}};
    return j.dump(2) + '\n';
}

}  // namespace oris::speech::formats
