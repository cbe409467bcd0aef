// Helpers shared by the transcript formats, and the `start end label` column reader and writer
// that HTK .lab, GRID .align and the plain TSV are made of.

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"
#include "speech/formats/formats.h"

namespace oris::speech::formats {
namespace {

bool looks_numeric(const std::string& tok) {
    if (tok.empty()) return false;
    char* end = nullptr;
    std::strtod(tok.c_str(), &end);
    return end && *end == '\0';
}

}  // namespace

std::string where(const std::string& name, int line) {
    return line > 0 ? name + ":" + std::to_string(line) : name;
}

std::string raw_where(const std::string& name, const Raw& r) {
    if (!r.field.empty()) return name + ": " + r.field;
    return where(name, r.line);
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

std::vector<std::string> split_ws(const std::string& line) {
    std::istringstream ss(line);
    std::vector<std::string> out;
    std::string t;
    while (ss >> t) out.push_back(t);
    return out;
}

void for_each_text_line(const std::string& text,
                        const std::function<void(const std::string&, int)>& fn) {
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        fn(line, ++n);
    }
}

std::string code_label(int code) {
    return code == 0 ? "sil" : std::string(kVisemeCodes[static_cast<std::size_t>(code)]);
}

RawTranscript read_columns(const std::string& text,
                           const std::string& name,
                           double unit_s,
                           bool allow_header) {
    RawTranscript out;
    bool first_data = true, done = false;
    for_each_text_line(text, [&](const std::string& line, int n) {
        if (done) return;
        const auto toks = split_ws(line);
        if (toks.empty()) return;
        if (toks[0][0] == '#') {
            // `# phones: dectalk` declares the phone set
            const std::string l = to_lower_ascii(line);
            const auto p = l.find("phones:");
            if (p != std::string::npos) {
                const auto rest = split_ws(l.substr(p + 7));
                if (!rest.empty()) {
                    try {
                        out.declared_set = parse_phone_set(rest[0]);
                    } catch (const InvalidInput& e) {  // name the file and line (fuzz_transcript_tsv)
                        throw InvalidInput(where(name, n) + ": " + e.what());
                    }
                }
            }
            return;
        }
        if (toks[0] == "///") {  // HTK multi-level label file: first level only
            done = true;
            return;
        }
        if (allow_header && first_data && !looks_numeric(toks[0])) {
            first_data = false;
            return;  // a header row such as `start end phoneme`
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
    });
    return out;
}

std::vector<TimedLabel> code_labels(const PhonemeTimeline& timeline) {
    std::vector<TimedLabel> out;
    for (const auto& p : timeline.phones) out.push_back({p.start_s, p.end_s, code_label(p.code)});
    return out;
}

std::string write_tick_columns(std::span<const TimedLabel> labels, double per_s) {
    std::ostringstream out;
    for (const auto& p : labels)
        out << std::llround(p.start_s * per_s) << ' ' << std::llround(p.end_s * per_s) << ' '
            << p.label << '\n';
    return out.str();
}

}  // namespace oris::speech::formats
