// Praat TextGrid, long and short text forms (UTF-8): reads interval tiers, a "phones" (or
// "segments") tier and a "words" tier when there are both; writes one "phones" tier.

#include <cctype>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"
#include "rig/vocab/limits.h"
#include "speech/formats/formats.h"

namespace oris::speech::formats {
namespace {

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

std::string write_textgrid_form(const PhonemeTimeline& tl, bool shrt) {
    std::ostringstream out;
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
    return out.str();
}

}  // namespace

RawTranscript read_textgrid(const std::string& text, const std::string& name) {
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
    // range first: casting a double beyond int's range is undefined behaviour
    if (!(tier_count_d >= 0 && tier_count_d <= 1e6))
        throw InvalidInput(where(name, tier_line) + ": number of tiers: expected a count");
    const int tier_count = static_cast<int>(tier_count_d);
    if (tier_count != tier_count_d)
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
        if (!(count_d >= 0 && count_d <= static_cast<double>(limit(Limit::TranscriptEntries))))
            throw InvalidInput(where(name, count_line) + ": expected an interval count of at most " +
                               std::to_string(limit(Limit::TranscriptEntries)) +
                               " (raise it with `oris --limit transcript-entries=N`)");
        const int count = static_cast<int>(count_d);
        if (count != count_d)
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

std::string write_textgrid(const PhonemeTimeline& timeline) { return write_textgrid_form(timeline, false); }
std::string write_textgrid_short(const PhonemeTimeline& timeline) {
    return write_textgrid_form(timeline, true);
}

}  // namespace oris::speech::formats
