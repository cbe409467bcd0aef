#pragma once
//! \file The check every JSON writer makes before it writes: each string and key of the document
//! is UTF-8, the only text a JSON file can hold. A path, id or name from the command line or a
//! file name may not be (a Latin-1 file name); without the check nlohmann-json throws a bare
//! type_error.316 halfway through dump() (no output is written: writers write a temporary and
//! rename it, but the message named neither the file nor the field).

#include <string>

#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"  // nlohmann-json, which only json_io.h of the vocabulary includes
#include "rig/vocab/utf8.h"

namespace oris::jsonio {

//! \throw oris::InvalidInput "<where>: <field>: 'Jos\xE9.obj' is not UTF-8 text; a JSON file holds
//! UTF-8 only (rename the file, or pass UTF-8)" for the first string or key that is not UTF-8;
//! `field` is its path in the document ("mesh.path", "sources[2]").
template <typename Json>
void check_utf8(const Json& j, const std::string& where, const std::string& field = "") {
    auto fail = [&](const std::string& at, const std::string& text) {
        throw InvalidInput(where + ": " + (at.empty() ? std::string("(document)") : at) + ": '" + show_bytes(text) +
                           "' is not UTF-8 text; a JSON file holds UTF-8 only (rename the file, or pass UTF-8)");
    };
    if (j.is_string()) {
        const auto& s = j.template get_ref<const typename Json::string_t&>();
        if (!is_utf8(s)) fail(field, s);
    } else if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            const std::string at = field.empty() ? it.key() : field + "." + it.key();
            if (!is_utf8(it.key())) fail(field.empty() ? std::string("(a key)") : field + " (a key)", it.key());
            check_utf8(it.value(), where, at);
        }
    } else if (j.is_array()) {
        for (std::size_t i = 0; i < j.size(); ++i) check_utf8(j[i], where, field + "[" + std::to_string(i) + "]");
    }
}

}  // namespace oris::jsonio
