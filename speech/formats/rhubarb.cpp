// Rhubarb Lip Sync mouth cues: TSV (`start<TAB>shape`, each cue lasting until the next) and JSON
// ({"mouthCues": [{"start", "end", "value"}]}); shapes A-H and X (docs/model.md 8.2).

#include <cctype>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "speech/formats/formats.h"

namespace oris::speech {
namespace formats {

using nlohmann::json;
using nlohmann::ordered_json;

RawTranscript read_rhubarb_tsv(const std::string& text, const std::string& name) {
    RawTranscript out;
    out.shapes = true;
    for_each_text_line(text, [&](const std::string& line, int n) {
        const auto toks = split_ws(line);
        if (toks.empty() || toks[0][0] == '#') return;
        const std::string at = where(name, n);
        if (toks.size() != 2)
            throw InvalidInput(at + ": expected 'start<TAB>shape', got '" + line + "'");
        Raw r;
        r.start = parse_number(toks[0], at, "start");
        r.label = toks[1];
        r.line = n;
        if (!out.phones.empty()) {
            if (r.start < out.phones.back().start)
                throw InvalidInput(at + ": start " + toks[0] + " before the previous cue's start");
            out.phones.back().end = r.start;
        }
        r.end = r.start;  // the last cue has no length; earlier ones last until the next
        out.phones.push_back(r);
    });
    return out;
}

std::string write_rhubarb_tsv(const PhonemeTimeline& tl) {
    std::ostringstream out;
    for (const auto& p : tl.phones) out << fixed(p.start_s, 6) << '\t' << rhubarb_shape(p.code) << '\n';
    if (!tl.phones.empty() && tl.phones.back().end_s > tl.phones.back().start_s)
        out << fixed(tl.phones.back().end_s, 6) << "\tX\n";
    return out.str();
}

RawTranscript read_rhubarb_cues(const json& j, const std::string& name) {
    RawTranscript out;
    out.shapes = true;
    const json& cues = j.at("mouthCues");
    if (!cues.is_array()) throw InvalidInput(name + ": mouthCues: expected an array");
    for (std::size_t i = 0; i < cues.size(); ++i) {
        const std::string f = "mouthCues[" + std::to_string(i) + "]";
        const std::string at = name + ": " + f;
        if (!cues[i].is_object()) throw InvalidInput(at + ": expected an object");
        for (const char* k : {"start", "end", "value"})
            if (!cues[i].contains(k)) throw InvalidInput(at + "." + k + ": missing");
        Raw r;
        r.start = json_number(cues[i].at("start"), at + ".start");
        r.end = json_number(cues[i].at("end"), at + ".end");
        r.label = json_string(cues[i].at("value"), at + ".value");
        r.field = f;
        out.phones.push_back(r);
    }
    return out;
}

std::string write_rhubarb_json(const PhonemeTimeline& tl) {
    ordered_json j;
    j["metadata"] = {{"soundFile", ""}, {"duration", tl.end_s()}};
    ordered_json cues = ordered_json::array();
    for (const auto& p : tl.phones)
        cues.push_back({{"start", p.start_s},
                        {"end", p.end_s},
                        {"value", std::string(1, rhubarb_shape(p.code))}});
    j["mouthCues"] = cues;
    return j.dump(2) + '\n';
}

}  // namespace formats

char rhubarb_shape(int code) {
    switch (lip_class(code)) {
        case LipClass::Silence:
            return 'X';
        case LipClass::Bilabial:
            return 'A';
        case LipClass::Labiodental:
            return 'G';
        case LipClass::Protruded:
        case LipClass::Rounded:
        case LipClass::RoundedCompound:
            return 'F';
        case LipClass::RoundedClosing:
        case LipClass::RoundedOpen:
        case LipClass::RColoured:
        case LipClass::Pursed:
            return 'E';
        case LipClass::Open:
        case LipClass::OpenRColoured:
            return 'D';
        case LipClass::OpenFront:
        case LipClass::MidFront:
        case LipClass::SpreadMid:
        case LipClass::Schwa:
            return 'C';
        case LipClass::Lateral:
            return 'H';
        case LipClass::Spread:
        case LipClass::Tongue:
            return 'B';  // slightly open, teeth together
    }
    return 'B';
}

std::optional<int> rhubarb_shape_code(std::string_view shape) {
    if (shape.size() != 1) return std::nullopt;
    switch (std::toupper(static_cast<unsigned char>(shape[0]))) {
        case 'A':
            return viseme_index("m");  // closed lips: M B P
        case 'B':
            return viseme_index("s");  // slightly open, clenched teeth: K S T EE
        case 'C':
            return viseme_index("eh");  // open: EH AE
        case 'D':
            return viseme_index("aa");  // wide open: AA
        case 'E':
            return viseme_index("ao");  // slightly rounded: AO ER
        case 'F':
            return viseme_index("uw");  // puckered: UW OW W
        case 'G':
            return viseme_index("f");  // upper teeth on the lower lip: F V
        case 'H':
            return viseme_index("ll");  // tongue raised: long L
        case 'X':
            return 0;  // idle
        default:
            return std::nullopt;
    }
}

}  // namespace oris::speech
