#pragma once
//! \file Text from input files (names, paths) put into an HTML page: the one escaper every page
//! oris writes uses (the validation report, the .glb viewer), so a name like `<script>` shows as
//! text.

#include <string>
#include <string_view>

namespace oris {

//! `s` with `<`, `>`, `&`, `"` and `'` replaced by their character references: safe in element
//! content and in quoted attribute values.
inline std::string html_escape(std::string_view s) {
    std::string o;
    o.reserve(s.size());
    for (const char c : s) {
        switch (c) {
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '&': o += "&amp;"; break;
            case '"': o += "&quot;"; break;
            case '\'': o += "&#39;"; break;
            default: o += c;
        }
    }
    return o;
}

}  // namespace oris
