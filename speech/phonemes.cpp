#include "speech/phonemes.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"

namespace oris::speech {
namespace {


std::string upper(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) {
        return static_cast<char>(std::toupper(c));
    });
    return out;
}

int code_of(std::string_view dectalk) {
    const int i = viseme_index(dectalk);
    ORIS_CHECK(i >= 0, "unknown DECtalk code in a phoneme table: " + std::string(dectalk));
    return i;
}


// ---- a common token form for ARPAbet and TIMIT, on which the context rules run -------------

// base: upper-case ARPAbet name, or one of the extras AX IX EL EN DX Q (already DECtalk-like);
// "SIL" for pauses.
struct Tok {
    std::string base;
    int stress = -1;  // CMU stress digit, -1 if none given
    int first = 0, last = 0;
};

bool tok_is_vowel(const Tok& t) {
    return is_arpabet_vowel(to_lower_ascii(t.base)) || t.base == "AX" || t.base == "IX" ||
           t.base == "EL" || t.base == "EN";
}

std::optional<Tok> arpabet_token(std::string_view label, int index) {
    std::string u = upper(label);
    Tok t;
    t.first = t.last = index;
    if (!u.empty() && std::isdigit(static_cast<unsigned char>(u.back()))) {
        t.stress = u.back() - '0';
        u.pop_back();
    }
    if (is_pause_label(to_lower_ascii(u))) {
        t.base = "SIL";
        return t;
    }
    if (!arpabet_code(to_lower_ascii(u))) return std::nullopt;
    t.base = u;
    return t;
}

// TIMIT label -> zero, one or two tokens. Closures are returned as "CL:<stop>".
std::optional<std::vector<Tok>> timit_tokens(std::string_view label, int index) {
    const std::string l = to_lower_ascii(label);
    if (is_pause_label(l)) return std::vector<Tok>{Tok{"SIL", -1, index, index}};
    for (const auto& n : kTimitNames) {
        if (n.name != l) continue;
        std::vector<Tok> out;
        std::string_view rest = n.tokens;
        while (!rest.empty()) {
            const auto sp = rest.find(' ');
            out.push_back(Tok{std::string(rest.substr(0, sp)), -1, index, index});
            rest = sp == std::string_view::npos ? std::string_view{} : rest.substr(sp + 1);
        }
        return out;
    }
    auto t = arpabet_token(l, index);
    if (!t || t->stress >= 0) return std::nullopt;  // TIMIT has no stress digits
    return std::vector<Tok>{*t};
}

// Context-free DECtalk code of a token.
int token_code(const Tok& t) {
    const std::string& b = t.base;
    if (b == "SIL") return 0;
    if (b == "AH" && t.stress == 0) return code_of("ax");
    if (b == "IH" && t.stress == 0) return code_of("ix");
    if (const auto c = arpabet_code(to_lower_ascii(b))) return *c;
    return code_of(to_lower_ascii(b));  // the extras AX IX EL EN DX Q are DECtalk names
}

std::vector<MappedPhone> apply_context(const std::vector<Tok>& toks, bool word_level) {
    std::vector<MappedPhone> out;
    const std::size_t n = toks.size();
    auto vowel_at = [&](std::size_t i) { return i < n && tok_is_vowel(toks[i]); };
    for (std::size_t i = 0; i < n; ++i) {
        const Tok& t = toks[i];
        const Tok* next = i + 1 < n ? &toks[i + 1] : nullptr;
        // Y UW in one syllable -> yu
        if (t.base == "Y" && next && next->base == "UW") {
            out.push_back({code_of("yu"), t.first, next->last});
            ++i;
            continue;
        }
        // vowel + R with no vowel after -> r-coloured vowel
        if (next && next->base == "R" && !vowel_at(i + 2)) {
            const char* merged = nullptr;
            if (t.base == "IH")
                merged = "ir";
            else if (t.base == "EH")
                merged = "er";
            else if (t.base == "AA")
                merged = "ar";
            else if (t.base == "AO" || t.base == "OW")
                merged = "or";
            else if (t.base == "UH")
                merged = "ur";
            if (merged) {
                out.push_back({code_of(merged), t.first, next->last});
                ++i;
                continue;
            }
        }
        // word-final AH0 L / AH0 N -> el / en
        if (word_level && next && i + 2 == n && (next->base == "L" || next->base == "N") &&
            ((t.base == "AH" && t.stress == 0) || t.base == "AX")) {
            out.push_back({code_of(next->base == "L" ? "el" : "en"), t.first, next->last});
            ++i;
            continue;
        }
        const bool after_vowel = i > 0 && tok_is_vowel(toks[i - 1]);
        if (t.base == "R" && after_vowel && !vowel_at(i + 1)) {
            out.push_back({code_of("rx"), t.first, t.last});
            continue;
        }
        if (t.base == "L" && after_vowel && !vowel_at(i + 1)) {
            out.push_back({code_of("lx"), t.first, t.last});
            continue;
        }
        if (t.base == "D" && next && (next->base == "TH" || next->base == "DH")) {
            out.push_back({code_of("dz"), t.first, t.last});
            continue;
        }
        out.push_back({token_code(t), t.first, t.last});
    }
    return out;
}

// ---- espeak-ng en-us mnemonics ---------------------------------------------------------------

bool is_espeak_mark(char c) {
    return c == '\'' || c == ',' || c == '%' || c == '=' || c == ';' || c == ' ' || c == '|';
}

std::optional<int> espeak_exact(std::string_view name) {
    for (const auto& e : kEspeakNames)
        if (e.name == name) return code_of(e.code);
    return std::nullopt;
}

}  // namespace

bool is_pause_label(std::string_view label) {
    const std::string l = to_lower_ascii(label);
    return std::find(kPauseLabels.begin(), kPauseLabels.end(), l) != kPauseLabels.end();
}

PhoneSet parse_phone_set(std::string_view name) {
    const std::string l = to_lower_ascii(name);
    if (l == "arpabet" || l == "cmu") return PhoneSet::Arpabet;
    if (l == "timit") return PhoneSet::Timit;
    if (l == "espeak" || l == "espeak-ng") return PhoneSet::Espeak;
    if (l == "dectalk") return PhoneSet::Dectalk;
    throw InvalidInput("phone set \"" + std::string(name) +
                       "\": expected arpabet, timit, espeak or dectalk");
}

std::optional<int> map_phone(std::string_view label, PhoneSet set) {
    switch (set) {
        case PhoneSet::Arpabet: {
            const auto t = arpabet_token(label, 0);
            if (!t) return std::nullopt;
            return token_code(*t);
        }
        case PhoneSet::Timit: {
            const auto toks = timit_tokens(label, 0);
            if (!toks) return std::nullopt;
            if (toks->empty()) return 0;  // epi: a short silence
            const Tok& t = toks->back();  // em -> m, the visible part
            if (t.base.rfind("CL:", 0) == 0) return code_of(to_lower_ascii(t.base.substr(3)));
            return token_code(t);
        }
        case PhoneSet::Espeak: {
            std::string s;
            for (char c : label)
                if (!is_espeak_mark(c)) s += c;
            return espeak_exact(s);
        }
        case PhoneSet::Dectalk: {
            const std::string l = to_lower_ascii(label);
            if (is_pause_label(l)) return 0;
            const int i = viseme_index(l);
            if (i < 0) return std::nullopt;
            return i;
        }
    }
    return std::nullopt;
}

std::vector<MappedPhone> map_word(std::span<const std::string> phones,
                                  PhoneSet set,
                                  bool whole_word) {
    auto unknown = [&](std::size_t i) {
        return InvalidInput("phone " + std::to_string(i + 1) + " \"" + phones[i] +
                            "\": not a known " +
                            (set == PhoneSet::Arpabet  ? "ARPAbet"
                             : set == PhoneSet::Timit  ? "TIMIT"
                             : set == PhoneSet::Espeak ? "espeak-ng"
                                                       : "DECtalk") +
                            " phoneme");
    };
    if (set == PhoneSet::Espeak || set == PhoneSet::Dectalk) {
        std::vector<MappedPhone> out;
        for (std::size_t i = 0; i < phones.size(); ++i) {
            const auto c = map_phone(phones[i], set);
            if (!c) throw unknown(i);
            out.push_back({*c, static_cast<int>(i), static_cast<int>(i)});
        }
        return out;
    }
    std::vector<Tok> toks;
    for (std::size_t i = 0; i < phones.size(); ++i) {
        const int idx = static_cast<int>(i);
        if (set == PhoneSet::Arpabet) {
            auto t = arpabet_token(phones[i], idx);
            if (!t) throw unknown(i);
            toks.push_back(*t);
        } else {
            auto ts = timit_tokens(phones[i], idx);
            if (!ts) throw unknown(i);
            for (auto& t : *ts) toks.push_back(t);
        }
    }
    if (set == PhoneSet::Timit) {
        // closures merge into the following stop; a closure without its release becomes the stop
        std::vector<Tok> merged;
        for (std::size_t i = 0; i < toks.size(); ++i) {
            if (toks[i].base.rfind("CL:", 0) != 0) {
                merged.push_back(toks[i]);
                continue;
            }
            const std::string stop = toks[i].base.substr(3);
            const bool released =
                i + 1 < toks.size() && (toks[i + 1].base == stop || toks[i + 1].base == "CH" ||
                                        toks[i + 1].base == "JH" || toks[i + 1].base == "DX");
            if (released) {
                toks[i + 1].first = toks[i].first;
            } else {
                Tok t = toks[i];
                t.base = stop;
                merged.push_back(t);
            }
        }
        toks = std::move(merged);
    }
    return apply_context(toks, whole_word && set == PhoneSet::Arpabet);
}

std::vector<int> espeak_to_dectalk(std::string_view s) {
    std::vector<int> out;
    std::size_t i = 0;
    while (i < s.size()) {
        if (is_espeak_mark(s[i])) {
            ++i;
            continue;
        }
        std::size_t best = 0;
        int code = -1;
        for (const auto& e : kEspeakNames) {
            const auto len = e.name.size();
            if (len > best && s.substr(i, len) == e.name) {
                best = len;
                code = code_of(e.code);
            }
        }
        if (best == 0)
            throw InvalidInput("espeak-ng phonemes \"" + std::string(s) + "\": character " +
                               std::to_string(i + 1) + " ('" + s[i] + "') starts no known phoneme");
        out.push_back(code);
        i += best;
    }
    return out;
}

bool is_vowel(int code) { return code >= 0 && code < kVisemeCount && phone_row(code).vowel; }

std::optional<char> perceptual_class(int code) {
    if (code < 0 || code >= kVisemeCount || phone_row(code).table2 == 0) return std::nullopt;
    return phone_row(code).table2;
}

std::optional<int> meta_viseme(int code) {
    if (code < 0 || code >= kVisemeCount) return std::nullopt;
    const std::string_view m = phone_row(code).meta;
    if (m.empty()) return std::nullopt;  // hx, q: context-dependent
    for (int i = 0; i < kMetaVisemeCount; ++i)
        if (kMetaVisemeNames[static_cast<std::size_t>(i)] == m) return i;
    return std::nullopt;
}

std::vector<int> meta_visemes(std::span<const int> codes) {
    std::vector<int> out(codes.size(), 0);
    const int hx = code_of("hx");
    for (std::size_t i = 0; i < codes.size(); ++i) {
        if (auto m = meta_viseme(codes[i])) {
            out[i] = *m;
        } else if (codes[i] == hx) {
            out[i] = 0;
            for (std::size_t j = i + 1; j < codes.size(); ++j)
                if (is_vowel(codes[j])) {
                    out[i] = meta_viseme(codes[j]).value_or(0);
                    break;
                }
        } else {
            out[i] = i > 0 ? out[i - 1] : 0;  // q: hold the previous posture
        }
    }
    return out;
}

}  // namespace oris::speech
