#pragma once
//! \file Standard base64 (RFC 4648, with '=' padding): the one encoder, for data URIs in the
//! self-contained HTML pages oris writes (author/report_html.h, gltf/viewer.h).

#include <cstdint>
#include <span>
#include <string>

namespace oris {

inline std::string base64(std::span<const std::uint8_t> in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < in.size(); i += 3) {
        const unsigned v = (unsigned(in[i]) << 16) | (i + 1 < in.size() ? unsigned(in[i + 1]) << 8 : 0u) |
                           (i + 2 < in.size() ? unsigned(in[i + 2]) : 0u);
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? k[v & 63] : '=';
    }
    return out;
}

}  // namespace oris
