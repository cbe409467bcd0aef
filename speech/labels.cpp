#include "speech/labels.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string_view>

#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"

namespace oris::speech {

bool is_silence(const std::string& label) {
    const std::string l = to_lower_ascii(label);
    return l == "sil" || l == "sp" || l == "pau" || l == "h#" || l == "#" || l == "<sil>";
}

std::string plain_phone(const std::string& phone) {
    std::string p = to_lower_ascii(phone);
    if (!p.empty() && std::isdigit(static_cast<unsigned char>(p.back()))) p.pop_back();
    return p;
}

bool is_arpabet(const std::string& label) {
    const std::string p = plain_phone(label);
    return std::find(kArpabetPhones.begin(), kArpabetPhones.end(), p) != kArpabetPhones.end();
}

std::vector<TimedLabel> read_timed_labels(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw IoError(path.string() + ": cannot read transcript");
    const bool align = path.extension() == ".align";
    const double unit = align ? 1.0 / kAlignTicksPerSecond : 1.0;
    std::vector<TimedLabel> out;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream s(line);
        double a = 0, b = 0;
        std::string label, extra;
        const std::string where = path.string() + ":" + std::to_string(number) + ": ";
        if (!(s >> a >> b >> label))
            throw InvalidInput(where + "expected `start end label`" +
                               (align ? " (times in 1/25000 s)" : " (times in seconds)") + ", got '" + line + "'");
        if (s >> extra) throw InvalidInput(where + "expected `start end label`, got more fields: '" + line + "'");
        if (!(b >= a)) throw InvalidInput(where + "end time before start time");
        TimedLabel t{a * unit, b * unit, to_lower_ascii(label)};
        if (!out.empty() && t.start_s + 1e-9 < out.back().start_s)
            throw InvalidInput(where + "times go backwards (labels must be in time order)");
        out.push_back(t);
    }
    if (out.empty()) throw InvalidInput(path.string() + ": transcript has no labels");
    return out;
}

std::vector<TimedLabel> expand_to_phones(const std::vector<TimedLabel>& words, const PronouncingDictionary& dict) {
    std::vector<TimedLabel> out;
    for (const auto& w : words) {
        if (is_silence(w.label)) {
            out.push_back({w.start_s, w.end_s, "sil"});
            continue;
        }
        const auto phones = dict.lookup(w.label, Stress::Drop);
        if (!phones) {
            std::ostringstream s;
            s << "transcript: word '" << w.label << "' at " << w.start_s << " s is not in the pronouncing dictionary";
            throw InvalidInput(s.str());
        }
        const double step = (w.end_s - w.start_s) / static_cast<double>(phones->size());
        for (std::size_t i = 0; i < phones->size(); ++i)
            out.push_back({w.start_s + step * static_cast<double>(i),
                           i + 1 == phones->size() ? w.end_s : w.start_s + step * static_cast<double>(i + 1),
                           (*phones)[i]});
    }
    return out;
}

std::vector<TimedLabel> phones_as_given(const std::vector<TimedLabel>& labels) {
    std::vector<TimedLabel> out;
    for (const auto& l : labels) {
        if (is_silence(l.label)) {
            out.push_back({l.start_s, l.end_s, "sil"});
            continue;
        }
        if (!is_arpabet(l.label))
            throw InvalidInput("transcript: '" + l.label + "' is not an ARPAbet phone (use a word transcript for words)");
        out.push_back({l.start_s, l.end_s, plain_phone(l.label)});
    }
    return out;
}

}  // namespace oris::speech
