#pragma once
//! \file UTF-8 well-formedness, for text read from files that goes on into JSON outputs.

#include <cstddef>
#include <string>
#include <string_view>

namespace oris {

//! The length of the well-formed UTF-8 sequence starting at text[i] (1-4 bytes; no overlong
//! forms, surrogates or code points past U+10FFFF), or 0 when the bytes there are not one.
inline std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t n;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c < 0x80) n = 0;
    else if (c >= 0xC2 && c <= 0xDF) n = 1;
    else if (c == 0xE0) n = 2, lo = 0xA0;
    else if (c == 0xED) n = 2, hi = 0x9F;
    else if (c >= 0xE1 && c <= 0xEF) n = 2;
    else if (c == 0xF0) n = 3, lo = 0x90;
    else if (c == 0xF4) n = 3, hi = 0x8F;
    else if (c >= 0xF1 && c <= 0xF3) n = 3;
    else return 0;
    if (text.size() - i - 1 < n) return 0;
    for (std::size_t k = 1; k <= n; ++k) {
        const auto b = static_cast<unsigned char>(text[i + k]);
        if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return 0;
    }
    return n + 1;
}

//! Whether `text` is well-formed UTF-8: what a JSON output can hold as a string.
inline bool is_utf8(std::string_view text) {
    for (std::size_t i = 0; i < text.size();) {
        const std::size_t n = utf8_sequence_length(text, i);
        if (n == 0) return false;
        i += n;
    }
    return true;
}

//! `text` for an error message: well-formed UTF-8 as it is, every other byte (and NUL) as \xNN,
//! so the message itself is UTF-8 and shows which bytes were wrong; cut after about 80 bytes.
inline std::string show_bytes(std::string_view text) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        if (out.size() >= 80) return out + "...";
        const std::size_t n = text[i] == '\0' ? 0 : utf8_sequence_length(text, i);
        if (n == 0) {
            const auto b = static_cast<unsigned char>(text[i]);
            out += "\\x";
            out += kHex[b >> 4];
            out += kHex[b & 15];
            ++i;
        } else {
            out.append(text.substr(i, n));
            i += n;
        }
    }
    return out;
}

//! Empty when `text` is UTF-8 without a NUL byte; else what is wrong with it ("is not UTF-8 text
//! ('Jos\xE9')", "holds a NUL byte ('a\x00b')"), for a reader's message after the file, line and
//! field: the check every text reader whose strings go on into JSON outputs or paths makes.
inline std::string text_defect(std::string_view text) {
    if (!is_utf8(text)) return "is not UTF-8 text ('" + show_bytes(text) + "')";
    if (text.find('\0') != std::string_view::npos) return "holds a NUL byte ('" + show_bytes(text) + "')";
    return {};
}

}  // namespace oris
