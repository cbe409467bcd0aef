#include "speech/pronouncing_dictionary.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"
#include "speech/labels.h"

namespace oris::speech {
namespace {

std::string normalise_word(std::string_view w) {
    std::size_t b = 0, e = w.size();
    auto punct = [](char c) { return std::ispunct(static_cast<unsigned char>(c)) && c != '\''; };
    while (b < e && punct(w[b])) ++b;
    while (e > b && punct(w[e - 1])) --e;
    return to_lower_ascii(w.substr(b, e - b));
}

std::vector<std::string> in_form(const std::vector<std::string>& phones, Stress stress) {
    if (stress == Stress::Keep) return phones;
    std::vector<std::string> out;
    out.reserve(phones.size());
    for (const auto& p : phones) out.push_back(plain_phone(p));
    return out;
}

}  // namespace

PronouncingDictionary PronouncingDictionary::read(const std::filesystem::path& path) {
    PronouncingDictionary d;
    for_each_line(path, "cannot read the pronouncing dictionary", [&](const std::string& line, int number) {
        std::istringstream s(line);
        std::string word, phone;
        if (!(s >> word) || word.rfind(";;;", 0) == 0) return;
        const std::string where = path.string() + ":" + std::to_string(number) + ": ";
        std::vector<std::string> phones;
        while (s >> phone) {
            if (phone == "#") break;  // comment to the end of the line
            if (!is_arpabet(phone)) throw InvalidInput(where + "'" + phone + "' is not an ARPAbet phone");
            phones.push_back(phone);
        }
        if (phones.empty()) throw InvalidInput(where + "entry '" + word + "' has no phone");
        // an alternate pronunciation "word(2)" (or a repeated entry) follows the first one
        const auto paren = word.back() == ')' ? word.rfind('(') : std::string::npos;
        const bool variant = paren != std::string::npos && paren > 0;
        d.entries_[normalise_word(variant ? word.substr(0, paren) : word)].push_back(std::move(phones));
    });
    if (d.entries_.empty()) throw InvalidInput(path.string() + ": no dictionary entries");
    return d;
}

const PronouncingDictionary& PronouncingDictionary::cmu() {
    static const PronouncingDictionary dict = read(kDefaultDictionaryPath);
    return dict;
}

std::optional<std::vector<std::string>> PronouncingDictionary::lookup(std::string_view word,
                                                                      Stress stress) const {
    const auto it = entries_.find(normalise_word(word));
    if (it == entries_.end()) return std::nullopt;
    return in_form(it->second.front(), stress);
}

std::vector<std::vector<std::string>> PronouncingDictionary::pronunciations(std::string_view word,
                                                                           Stress stress) const {
    std::vector<std::vector<std::string>> out;
    const auto it = entries_.find(normalise_word(word));
    if (it == entries_.end()) return out;
    for (const auto& p : it->second) {
        auto f = in_form(p, stress);
        if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(std::move(f));
    }
    return out;
}

}  // namespace oris::speech
