#include "speech/transcript.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "speech/phonemes.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"
#include "rig/vocab/format.h"

namespace oris::speech {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kGapFillS = 1e-6;  // gaps shorter than this are rounding, not silence
constexpr double kOverlapTolS = 1e-6;


std::string where(const std::string& name, int line) {
    return line > 0 ? name + ":" + std::to_string(line) : name;
}

// A timed label as read, before phone mapping.
struct Raw {
    double start = 0, end = 0;
    std::string label;
    int line = 0;
    std::string field;  // JSON field path, for messages
};

struct RawTranscript {
    std::vector<Raw> phones;                // a phones tier, or the only tier
    std::optional<std::vector<Raw>> words;  // a words tier, when the format has one
    bool only_tier_is_words = false;        // the single tier holds words (GRID)
    bool shapes = false;                    // labels are Rhubarb mouth shapes
    std::optional<PhoneSet> declared_set;   // a `# phones: X` line
    std::optional<double> end;              // the file's own end time (TextGrid xmax, MFA end)
};

std::string raw_where(const std::string& name, const Raw& r) {
    if (!r.field.empty()) return name + ": " + r.field;
    return where(name, r.line);
}

bool is_pause_word(std::string_view w) {
    const std::string l = to_lower_ascii(w);
    return l.empty() || l == "sil" || l == "sp" || l == "<sil>" || l == "sil>" || l == "pau" ||
           l == "<eps>" || l == "_" || l == "h#" || l == "spn" || l == "<unk>";
}

double parse_number(const std::string& tok, const std::string& at, const char* what) {
    try {
        std::size_t used = 0;
        const double v = std::stod(tok, &used);
        if (used != tok.size()) throw std::invalid_argument("trailing");
        if (!std::isfinite(v)) throw std::invalid_argument("not finite");
        return v;
    } catch (const std::exception&) {
        throw InvalidInput(at + ": " + what + ": expected a number, got '" + tok + "'");
    }
}

bool looks_numeric(const std::string& tok) {
    if (tok.empty()) return false;
    char* end = nullptr;
    std::strtod(tok.c_str(), &end);
    return end && *end == '\0';
}

std::vector<std::string> split_ws(const std::string& line) {
    std::istringstream ss(line);
    std::vector<std::string> out;
    std::string t;
    while (ss >> t) out.push_back(t);
    return out;
}

// ---- line formats: HTK .lab, GRID .align, plain TSV, Rhubarb TSV ----------------------------

RawTranscript parse_columns(const std::string& text,
                            const std::string& name,
                            double unit_s,
                            bool allow_header) {
    RawTranscript out;
    std::istringstream in(text);
    std::string line;
    int n = 0;
    bool first_data = true;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto toks = split_ws(line);
        if (toks.empty()) continue;
        if (toks[0][0] == '#') {
            // `# phones: dectalk` declares the phone set
            const std::string l = to_lower_ascii(line);
            const auto p = l.find("phones:");
            if (p != std::string::npos) {
                const auto rest = split_ws(l.substr(p + 7));
                if (!rest.empty()) out.declared_set = parse_phone_set(rest[0]);
            }
            continue;
        }
        if (toks[0] == "///") break;  // HTK multi-level label file: first level only
        if (allow_header && first_data && !looks_numeric(toks[0])) {
            first_data = false;
            continue;  // a header row such as `start end phoneme`
        }
        first_data = false;
        const std::string at = where(name, n);
        if (toks.size() < 3)
            throw InvalidInput(
                at + ": expected 'start end label', got '" + line + "'" +
                (toks.size() == 2 ? " (a Rhubarb TSV? pass the format rhubarb-tsv)" : ""));
        Raw r;
        r.start = parse_number(toks[0], at, "start") * unit_s;
        r.end = parse_number(toks[1], at, "end") * unit_s;
        r.label = toks[2];
        r.line = n;
        out.phones.push_back(r);
    }
    return out;
}

RawTranscript parse_rhubarb_tsv(const std::string& text, const std::string& name) {
    RawTranscript out;
    out.shapes = true;
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto toks = split_ws(line);
        if (toks.empty() || toks[0][0] == '#') continue;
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
    }
    return out;
}

// ---- JSON: MFA and Rhubarb -------------------------------------------------------------------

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

RawTranscript parse_json_transcript(const std::string& text, const std::string& name) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        throw IoError(name + ": not valid JSON: " + e.what());
    }
    RawTranscript out;
    if (j.is_object() && j.contains("mouthCues")) {  // Rhubarb Lip Sync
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

// ---- Praat TextGrid, long and short text forms -----------------------------------------------

struct GridToken {
    std::string text;
    bool is_string = false;
    int line = 0;
};

// Both forms reduce to the same value sequence once the long form's `key =` names and its
// `item [n]:` / `intervals [n]:` header lines are dropped: quoted strings, numbers and
// <exists>/<absent> flags. Anything else left on a line is kept as a value, so a malformed
// number is reported on its line.
std::vector<GridToken> textgrid_tokens(const std::string& text, const std::string& name) {
    std::vector<GridToken> out;
    int line = 1;
    std::size_t i = 0;
    const std::size_t n = text.size();
    // Praat writes UTF-8, or UTF-16 with a BOM: only UTF-8 is supported
    if (n >= 2 && ((unsigned char)text[0] == 0xFF || (unsigned char)text[0] == 0xFE))
        throw IoError(name + ": UTF-16 TextGrid files are not supported; save as UTF-8");
    if (n >= 3 && (unsigned char)text[0] == 0xEF) i = 3;  // UTF-8 BOM
    bool line_start = true;
    while (i < n) {
        if (line_start) {
            line_start = false;
            std::size_t e = text.find('\n', i);
            if (e == std::string::npos) e = n;
            std::size_t eq = std::string::npos, q = std::string::npos;
            bool in_str = false;
            for (std::size_t k = i; k < e; ++k) {
                if (text[k] == '"') {
                    in_str = !in_str;
                    if (q == std::string::npos) q = k;
                } else if (text[k] == '=' && !in_str) {
                    eq = k;
                }
            }
            std::size_t last = e;
            while (last > i && std::isspace(static_cast<unsigned char>(text[last - 1]))) --last;
            if (eq != std::string::npos) {
                i = eq + 1;  // `key = value`
            } else if (last > i && text[last - 1] == ':' && q == std::string::npos) {
                i = e;  // `item [1]:`, `intervals [2]:`
            } else {
                const std::size_t qm = text.find('?', i);
                if (qm != std::string::npos && qm < e && (q == std::string::npos || qm < q))
                    i = qm + 1;
            }
            continue;
        }
        const char c = text[i];
        if (c == '\n') {
            ++line;
            ++i;
            line_start = true;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
        } else if (c == '"') {
            GridToken t{"", true, line};
            ++i;
            while (true) {
                if (i >= n) throw InvalidInput(where(name, t.line) + ": unterminated string");
                if (text[i] == '"') {
                    if (i + 1 < n && text[i + 1] == '"') {  // "" is an escaped quote
                        t.text += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                if (text[i] == '\n') ++line;
                t.text += text[i++];
            }
            out.push_back(t);
        } else if (c == '!') {  // comment to the end of the line (short form)
            while (i < n && text[i] != '\n') ++i;
        } else {
            std::size_t e = i;
            while (e < n && !std::isspace(static_cast<unsigned char>(text[e]))) ++e;
            out.push_back({text.substr(i, e - i), false, line});
            i = e;
        }
    }
    return out;
}

RawTranscript parse_textgrid(const std::string& text, const std::string& name) {
    const auto toks = textgrid_tokens(text, name);
    std::size_t k = 0;
    auto next = [&](const char* what) -> const GridToken& {
        if (k >= toks.size())
            throw InvalidInput(name + ": unexpected end of file, expected " + std::string(what));
        return toks[k++];
    };
    auto str = [&](const char* what) {
        const auto& t = next(what);
        if (!t.is_string)
            throw InvalidInput(where(name, t.line) + ": expected " + what +
                               " (a quoted string), got " + t.text);
        return t.text;
    };
    auto num = [&](const char* what) {
        const auto& t = next(what);
        if (t.is_string)
            throw InvalidInput(where(name, t.line) + ": expected " + what + " (a number), got \"" +
                               t.text + "\"");
        return std::make_pair(parse_number(t.text, where(name, t.line), what), t.line);
    };
    if (str("\"ooTextFile\"") != "ooTextFile")
        throw InvalidInput(name + ":1: expected File type = \"ooTextFile\"");
    if (str("\"TextGrid\"") != "TextGrid")
        throw InvalidInput(name + ":2: expected Object class = \"TextGrid\"");
    num("xmin");
    const double file_end = num("xmax").first;
    const auto& flag = next("<exists>");
    if (flag.text != "<exists>") {
        RawTranscript empty;
        return empty;  // a TextGrid without tiers
    }
    const auto [tier_count_d, tier_line] = num("number of tiers");
    const int tier_count = static_cast<int>(tier_count_d);
    if (tier_count < 0 || tier_count != tier_count_d)
        throw InvalidInput(where(name, tier_line) + ": number of tiers: expected a count");
    RawTranscript out;
    out.end = file_end;
    std::optional<std::vector<Raw>> first_interval_tier;
    bool have_phones = false;
    for (int t = 0; t < tier_count; ++t) {
        const std::string cls = str("tier class");
        const std::string tier_name = to_lower_ascii(str("tier name"));
        num("tier xmin");
        num("tier xmax");
        const auto [count_d, count_line] = num("interval count");
        const int count = static_cast<int>(count_d);
        if (count < 0 || count != count_d)
            throw InvalidInput(where(name, count_line) + ": expected an interval count");
        std::vector<Raw> items;
        for (int i = 0; i < count; ++i) {
            if (cls == "IntervalTier") {
                const auto [a, line] = num("interval xmin");
                const auto [b, line_b] = num("interval xmax");
                (void)line_b;
                Raw r{a, b, str("interval text"), line, ""};
                items.push_back(r);
            } else if (cls == "TextTier") {
                num("point time");
                str("point mark");
            } else {
                throw InvalidInput(where(name, count_line) + ": unknown tier class \"" + cls +
                                   "\"");
            }
        }
        if (cls != "IntervalTier") continue;
        const bool phones = tier_name.find("phone") != std::string::npos ||
                            tier_name.find("segment") != std::string::npos;
        const bool words = tier_name.find("word") != std::string::npos;
        if (phones && !have_phones) {
            out.phones = items;
            have_phones = true;
        } else if (words && !out.words) {
            out.words = items;
        }
        if (!first_interval_tier) first_interval_tier = items;
    }
    if (!have_phones && !out.words && first_interval_tier) out.phones = *first_interval_tier;
    return out;
}

// ---- from raw labels to DECtalk phones -------------------------------------------------------

// The phone set that knows the most labels (ties: Arpabet, Timit, Espeak, Dectalk), with how
// many labels it knows and how many labels there are (pauses excluded).
struct SetVote {
    PhoneSet set = PhoneSet::Arpabet;
    std::size_t known = 0, total = 0;
    bool all() const { return known == total; }
};

SetVote vote_set(const std::vector<Raw>& raws) {
    SetVote best;
    bool first = true;
    for (PhoneSet s : {PhoneSet::Arpabet, PhoneSet::Timit, PhoneSet::Espeak, PhoneSet::Dectalk}) {
        SetVote v{s, 0, 0};
        for (const auto& r : raws) {
            if (is_pause_word(r.label)) continue;
            ++v.total;
            if (map_phone(r.label, s)) ++v.known;
        }
        if (first || v.known > best.known) best = v;
        first = false;
    }
    return best;
}

const char* set_name(PhoneSet s) {
    switch (s) {
        case PhoneSet::Arpabet:
            return "ARPAbet";
        case PhoneSet::Timit:
            return "TIMIT";
        case PhoneSet::Espeak:
            return "espeak-ng";
        case PhoneSet::Dectalk:
            return "DECtalk";
    }
    return "";
}

// Maps a run of raw phones (one word, or a stretch between pauses) and appends timed phones.
void map_run(const std::vector<Raw>& run,
             PhoneSet set,
             bool context,
             bool whole_word,
             std::vector<TimedPhone>& out) {
    if (run.empty()) return;
    std::vector<std::string> labels;
    for (const auto& r : run) labels.push_back(r.label);
    std::vector<MappedPhone> mapped;
    if (context) {
        mapped = map_word(labels, set, whole_word);
    } else {
        for (std::size_t i = 0; i < run.size(); ++i) {
            const auto c = map_phone(run[i].label, set);
            mapped.push_back({*c, static_cast<int>(i), static_cast<int>(i)});
        }
    }
    for (std::size_t i = 0; i < mapped.size();) {
        std::size_t j = i;  // outputs sharing the same inputs (a split) share its interval
        while (j < mapped.size() && mapped[j].first == mapped[i].first &&
               mapped[j].last == mapped[i].last)
            ++j;
        const Raw& a = run[static_cast<std::size_t>(mapped[i].first)];
        const Raw& b = run[static_cast<std::size_t>(mapped[i].last)];
        const double span = b.end - a.start;
        std::string label = a.label;
        for (int k = mapped[i].first + 1; k <= mapped[i].last; ++k)
            label += " " + run[static_cast<std::size_t>(k)].label;
        for (std::size_t m = i; m < j; ++m) {
            const double f0 = static_cast<double>(m - i) / static_cast<double>(j - i);
            const double f1 = static_cast<double>(m - i + 1) / static_cast<double>(j - i);
            out.push_back({a.start + f0 * span, a.start + f1 * span, mapped[m].code, label});
        }
        i = j;
    }
}

void check_times(const std::vector<Raw>& raws, const std::string& name) {
    for (std::size_t i = 0; i < raws.size(); ++i) {
        const Raw& r = raws[i];
        if (r.start < 0) throw InvalidInput(raw_where(name, r) + ": negative start time");
        if (r.end < r.start)
            throw InvalidInput(raw_where(name, r) + ": end " + std::to_string(r.end) +
                               " s before start " + std::to_string(r.start) + " s");
        if (i > 0 && r.start < raws[i - 1].end - kOverlapTolS)
            throw InvalidInput(raw_where(name, r) + ": starts at " + std::to_string(r.start) +
                               " s, before the previous one ends (" +
                               std::to_string(raws[i - 1].end) + " s)");
    }
}

PhonemeTimeline phones_from_raw(const std::vector<Raw>& raws,
                                const std::optional<std::vector<Raw>>& words,
                                std::optional<PhoneSet> set,
                                const std::string& name) {
    if (!set) set = vote_set(raws).set;  // the offending labels are reported below
    for (const auto& r : raws)
        if (!is_pause_word(r.label) && !map_phone(r.label, *set))
            throw InvalidInput(raw_where(name, r) + ": '" + r.label + "' is not a " +
                               set_name(*set) + " phone");
    PhonemeTimeline tl;
    const bool contextual = *set == PhoneSet::Arpabet || *set == PhoneSet::Timit;
    std::vector<Raw> run;
    std::size_t word_index = 0;
    auto flush = [&] {
        map_run(run, *set, contextual, words.has_value(), tl.phones);
        run.clear();
    };
    for (const auto& r : raws) {
        if (is_pause_word(r.label)) {
            flush();
            tl.phones.push_back({r.start, r.end, 0, r.label});
            continue;
        }
        if (words) {  // a word boundary ends a run
            while (word_index < words->size() &&
                   (*words)[word_index].end <= r.start + kOverlapTolS) {
                ++word_index;
                flush();
            }
        }
        run.push_back(r);
    }
    flush();
    return tl;
}

PhonemeTimeline shapes_from_raw(const std::vector<Raw>& raws, const std::string& name) {
    PhonemeTimeline tl;
    for (const auto& r : raws) {
        const auto c = rhubarb_shape_code(r.label);
        if (!c)
            throw InvalidInput(raw_where(name, r) + ": '" + r.label +
                               "' is not a Rhubarb mouth shape (A-H or X)");
        tl.phones.push_back({r.start, r.end, *c, r.label});
    }
    return tl;
}

void fill_gaps(PhonemeTimeline& tl, std::optional<double> file_end) {
    std::vector<TimedPhone> out;
    double t = 0;
    for (const auto& p : tl.phones) {
        if (p.start_s > t + kGapFillS) out.push_back({t, p.start_s, 0, ""});
        out.push_back(p);
        t = std::max(t, p.end_s);
    }
    if (file_end && *file_end > t + kGapFillS) out.push_back({t, *file_end, 0, ""});
    tl.phones = std::move(out);
}

std::vector<TimedWord> words_from_raw(const std::vector<Raw>& raws) {
    std::vector<TimedWord> w;
    for (const auto& r : raws) w.push_back({r.start, r.end, r.label, r.line});
    return w;
}

std::string code_label(int code) {
    return code == 0 ? "sil" : std::string(kVisemeCodes[static_cast<std::size_t>(code)]);
}

}  // namespace

TranscriptFormat format_from_path(const std::filesystem::path& path) {
    const std::string e = to_lower_ascii(path.extension().string());
    if (e == ".lab") return TranscriptFormat::HtkLab;
    if (e == ".textgrid") return TranscriptFormat::TextGrid;
    if (e == ".json") return TranscriptFormat::MfaJson;
    if (e == ".align") return TranscriptFormat::GridAlign;
    if (e == ".tsv" || e == ".txt") return TranscriptFormat::Tsv;
    throw InvalidInput(path.string() +
                       ": unknown transcript extension (expected .lab, .TextGrid, .json, .align, "
                       ".tsv or .txt; or pass the format)");
}

TranscriptFormat parse_transcript_format(std::string_view name) {
    const std::string l = to_lower_ascii(name);
    if (l == "lab" || l == "htk") return TranscriptFormat::HtkLab;
    if (l == "textgrid") return TranscriptFormat::TextGrid;
    if (l == "textgrid-short") return TranscriptFormat::TextGridShort;
    if (l == "mfa" || l == "mfa-json") return TranscriptFormat::MfaJson;
    if (l == "rhubarb-tsv") return TranscriptFormat::RhubarbTsv;
    if (l == "rhubarb-json" || l == "rhubarb") return TranscriptFormat::RhubarbJson;
    if (l == "align" || l == "grid") return TranscriptFormat::GridAlign;
    if (l == "tsv") return TranscriptFormat::Tsv;
    throw InvalidInput("transcript format \"" + std::string(name) +
                       "\": expected lab, textgrid, textgrid-short, mfa, rhubarb-tsv, "
                       "rhubarb-json, align or tsv");
}

char rhubarb_shape(int code) {
    if (code <= 0 || code >= kVisemeCount) return 'X';
    const std::string_view c = kVisemeCodes[static_cast<std::size_t>(code)];
    if (c == "p" || c == "b" || c == "m") return 'A';
    if (c == "f" || c == "v") return 'G';
    if (c == "uw" || c == "w" || c == "uh" || c == "ow" || c == "yu" || c == "ur" || c == "or")
        return 'F';
    if (c == "ao" || c == "oy" || c == "rr" || c == "r" || c == "rx" || c == "er" || c == "sh" ||
        c == "zh" || c == "ch" || c == "jh")
        return 'E';
    if (c == "aa" || c == "ah" || c == "ay" || c == "aw" || c == "ar") return 'D';
    if (c == "ae" || c == "eh" || c == "ey" || c == "ih" || c == "ax" || c == "ir") return 'C';
    if (c == "ll" || c == "lx" || c == "el") return 'H';
    return 'B';  // most consonants and ee: slightly open, teeth together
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

PhonemeTimeline expand_words(const std::vector<TimedWord>& words,
                             const PronouncingDictionary& dict,
                             const std::string& name) {
    PhonemeTimeline tl;
    for (const auto& w : words) {
        const std::string at = where(name, w.line);
        if (w.end_s < w.start_s)
            throw InvalidInput(at + ": word '" + w.word + "' ends before it starts");
        if (is_pause_word(w.word)) {
            tl.phones.push_back({w.start_s, w.end_s, 0, w.word});
            continue;
        }
        const auto phones = dict.lookup(w.word);
        if (!phones)
            throw InvalidInput(at + ": word '" + w.word + "' is not in the pronouncing dictionary");
        std::vector<MappedPhone> mapped;
        try {
            mapped = map_word(*phones, PhoneSet::Arpabet);
        } catch (const InvalidInput& e) {
            throw InvalidInput(at + ": word '" + w.word + "': " + e.what());
        }
        double total = 0;
        for (const auto& m : mapped) total += is_vowel(m.code) ? kVowelShare : 1.0;
        double t = w.start_s;
        for (std::size_t i = 0; i < mapped.size(); ++i) {
            const double share = (is_vowel(mapped[i].code) ? kVowelShare : 1.0) / total;
            const double end = i + 1 == mapped.size() ? w.end_s : t + share * (w.end_s - w.start_s);
            std::string label;
            for (int k = mapped[i].first; k <= mapped[i].last; ++k)
                label += (label.empty() ? "" : " ") + (*phones)[static_cast<std::size_t>(k)];
            tl.phones.push_back({t, end, mapped[i].code, label});
            t = end;
        }
    }
    return tl;
}

PhonemeTimeline parse_transcript(const std::string& text,
                                 const std::string& name,
                                 TranscriptFormat format,
                                 const TranscriptOptions& options) {
    RawTranscript raw;
    switch (format) {
        case TranscriptFormat::HtkLab:
            raw = parse_columns(text, name, 1e-7, false);
            break;
        case TranscriptFormat::GridAlign:
            raw = parse_columns(text, name, 1.0 / 25000.0, false);
            raw.only_tier_is_words = true;
            break;
        case TranscriptFormat::Tsv:
            raw = parse_columns(text, name, 1.0, true);
            break;
        case TranscriptFormat::RhubarbTsv:
            raw = parse_rhubarb_tsv(text, name);
            break;
        case TranscriptFormat::MfaJson:
        case TranscriptFormat::RhubarbJson:
            raw = parse_json_transcript(text, name);
            break;
        case TranscriptFormat::TextGrid:
        case TranscriptFormat::TextGridShort:
            raw = parse_textgrid(text, name);
            break;
    }
    check_times(raw.phones, name);
    if (raw.words) check_times(*raw.words, name);
    const std::optional<PhoneSet> set = options.phone_set ? options.phone_set : raw.declared_set;

    PhonemeTimeline tl;
    if (raw.shapes) {
        tl = shapes_from_raw(raw.phones, name);
    } else {
        bool as_words = options.level == TranscriptLevel::Words;
        const std::vector<Raw>* word_raws = nullptr;
        if (options.level == TranscriptLevel::Words) {
            word_raws = raw.words ? &*raw.words : &raw.phones;
        } else if (options.level == TranscriptLevel::Auto) {
            if (raw.phones.empty() && raw.words) {
                as_words = true;
                word_raws = &*raw.words;
            } else if (!raw.words) {
                // one tier: words if some label is no phone of the chosen (or any) set
                // mostly phones: a phone transcript (bad labels are reported as such)
                std::size_t known = 0, total = 0;
                if (set) {
                    for (const auto& r : raw.phones) {
                        if (is_pause_word(r.label)) continue;
                        ++total;
                        known += map_phone(r.label, *set).has_value();
                    }
                } else {
                    const SetVote v = vote_set(raw.phones);
                    known = v.known;
                    total = v.total;
                }
                const bool phones_ok = 2 * known >= total;
                if (!phones_ok || (raw.only_tier_is_words && !set)) {
                    as_words = true;
                    word_raws = &raw.phones;
                }
            }
        }
        if (as_words) {
            const PronouncingDictionary& dict =
                options.dictionary ? *options.dictionary : PronouncingDictionary::cmu();
            tl = expand_words(words_from_raw(*word_raws), dict, name);
        } else {
            tl = phones_from_raw(raw.phones, raw.words, set, name);
        }
    }
    fill_gaps(tl, raw.end);
    return tl;
}

PhonemeTimeline read_transcript(const std::filesystem::path& path,
                                const TranscriptOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string() + ": cannot open the transcript");
    std::ostringstream ss;
    ss << in.rdbuf();
    const TranscriptFormat f = options.format ? *options.format : format_from_path(path);
    return parse_transcript(ss.str(), path.string(), f, options);
}

std::string format_transcript(const PhonemeTimeline& tl, TranscriptFormat format) {
    for (std::size_t i = 0; i < tl.phones.size(); ++i)
        if (!std::isfinite(tl.phones[i].start_s) || !std::isfinite(tl.phones[i].end_s))
            throw InvalidInput("phone " + std::to_string(i + 1) + ": time is not finite");
    std::ostringstream out;
    switch (format) {
        case TranscriptFormat::HtkLab:
        case TranscriptFormat::GridAlign: {
            const double per_s = format == TranscriptFormat::HtkLab ? 1e7 : 25000.0;
            for (const auto& p : tl.phones)
                out << std::llround(p.start_s * per_s) << ' ' << std::llround(p.end_s * per_s)
                    << ' ' << code_label(p.code) << '\n';
            break;
        }
        case TranscriptFormat::Tsv:
            out << "# phones: dectalk\n# start_s\tend_s\tphoneme\n";
            for (const auto& p : tl.phones)
                out << fixed(p.start_s, 6) << '\t' << fixed(p.end_s, 6) << '\t'
                    << code_label(p.code) << '\n';
            break;
        case TranscriptFormat::RhubarbTsv:
            for (const auto& p : tl.phones)
                out << fixed(p.start_s, 6) << '\t' << rhubarb_shape(p.code) << '\n';
            if (!tl.phones.empty() && tl.phones.back().end_s > tl.phones.back().start_s)
                out << fixed(tl.phones.back().end_s, 6) << "\tX\n";
            break;
        case TranscriptFormat::RhubarbJson: {
            ordered_json j;
            j["metadata"] = {{"soundFile", ""}, {"duration", tl.end_s()}};
            ordered_json cues = ordered_json::array();
            for (const auto& p : tl.phones)
                cues.push_back({{"start", p.start_s},
                                {"end", p.end_s},
                                {"value", std::string(1, rhubarb_shape(p.code))}});
            j["mouthCues"] = cues;
            out << j.dump(2) << '\n';
            break;
        }
        case TranscriptFormat::MfaJson: {
            ordered_json j;
            j["start"] = 0.0;
            j["end"] = tl.end_s();
            ordered_json entries = ordered_json::array();
            for (const auto& p : tl.phones)
                entries.push_back({p.start_s, p.end_s, code_label(p.code)});
            j["tiers"] = {{"phones", {{"type", "interval"}, {"entries", entries}}}};
            out << j.dump(2) << '\n';
            break;
        }
        case TranscriptFormat::TextGrid:
        case TranscriptFormat::TextGridShort: {
            const bool shrt = format == TranscriptFormat::TextGridShort;
            const double end = tl.end_s();
            const std::size_t n = tl.phones.size();
            auto q =
                [](int code) {  // built with append: GCC 12 -Wrestrict false positive on operator+
                    std::string r(1, '"');
                    if (code != 0) r.append(code_label(code));
                    r.push_back('"');
                    return r;
                };
            out << "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
            if (shrt) {
                out << "0\n"
                    << fixed(end, 6) << "\n<exists>\n1\n\"IntervalTier\"\n\"phones\"\n0\n"
                    << fixed(end, 6) << '\n'
                    << n << '\n';
                for (const auto& p : tl.phones)
                    out << fixed(p.start_s, 6) << '\n'
                        << fixed(p.end_s, 6) << '\n'
                        << q(p.code) << '\n';
            } else {
                out << "xmin = 0 \nxmax = " << fixed(end, 6)
                    << " \ntiers? <exists> \nsize = 1 \nitem []: \n"
                    << "    item [1]:\n        class = \"IntervalTier\" \n        name = "
                       "\"phones\" \n"
                    << "        xmin = 0 \n        xmax = " << fixed(end, 6) << " \n"
                    << "        intervals: size = " << n << " \n";
                for (std::size_t i = 0; i < n; ++i) {
                    const auto& p = tl.phones[i];
                    out << "        intervals [" << i + 1 << "]:\n"
                        << "            xmin = " << fixed(p.start_s, 6) << " \n"
                        << "            xmax = " << fixed(p.end_s, 6) << " \n"
                        << "            text = " << q(p.code) << " \n";
                }
            }
            break;
        }
    }
    return out.str();
}

void write_transcript(const std::filesystem::path& path,
                      const PhonemeTimeline& tl,
                      TranscriptFormat format) {
    std::string text;
    try {
        text = format_transcript(tl, format);
    } catch (const InvalidInput& e) {
        throw InvalidInput(path.string() + ": " + e.what());
    }
    write_file_atomically(path, [&](std::ostream& o) { o << text; });
}

}  // namespace oris::speech
