#pragma once
//! \file JSON documents and lip dimensions as every oris file format reads and writes them.
//! The one vocabulary header over a library besides std and GLM: nlohmann-json, header-only
//! like GLM, so capture (which must not see rig's libraries) can share it.
//!
//! One place for the checks each format shares: the file opens, parses, is an object carrying
//! the expected "format" tag; lip-dimension objects name known dimensions, hold finite numbers or
//! null (not observed), and no non-finite value is ever written.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "rig/vocab/errors.h"
#include "rig/vocab/limits.h"
#include "rig/vocab/lip_dimensions.h"

namespace oris::jsonio {

//! \throw oris::InvalidInput "<name>: JSON nested deeper than N levels" when arrays and objects in
//! `text` nest deeper than the json-depth limit (rig/vocab/limits.h): a parsed document that deep
//! would overflow the stack when copied, printed or freed.
inline void check_json_depth(std::string_view text, const std::string& name) {
    const auto max_depth = limit(Limit::JsonDepth);
    std::int64_t depth = 0;
    bool in_string = false, escaped = false;
    for (const char c : text) {
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                throw InvalidInput(name + ": JSON nested deeper than " + std::to_string(max_depth) +
                                   " levels (raise it with `oris --limit json-depth=N`)");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

//! Parses JSON text; `name` (the file) prefixes every error.
//! \throw oris::IoError "<name>: not valid JSON: ..."; oris::InvalidInput for too deep a document.
template <typename Json = nlohmann::json>
Json parse_text(std::string_view text, const std::string& name) {
    check_json_depth(text, name);
    try {
        return Json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw IoError(name + ": not valid JSON: " + e.what());
    }
}

//! The whole of `path` as bytes. `what` names the kind of file in the error ("rig file").
//! \throw oris::IoError "<path>: cannot open <what>"; oris::InvalidInput above the file-bytes limit.
inline std::string read_whole_file(const std::filesystem::path& path, std::string_view what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string() + ": cannot open " + std::string(what));
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) check_limit(Limit::FileBytes, static_cast<double>(size), path.string());
    std::string text;
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
        text.append(buf, static_cast<std::size_t>(in.gcount()));
        check_limit(Limit::FileBytes, static_cast<double>(text.size()), path.string());
    }
    if (in.bad()) throw IoError(path.string() + ": read failed");
    return text;
}

//! Parses `path`. `what` names the kind of file in the error ("rig file", "lip track").
//! \throw oris::IoError "<path>: cannot open <what>" or "<path>: not valid JSON: ..."; oris::InvalidInput
//!        for a document nested deeper than the json-depth limit or larger than the file-bytes limit.
template <typename Json = nlohmann::json>
Json read_file(const std::filesystem::path& path, std::string_view what) {
    return parse_text<Json>(read_whole_file(path, what), path.string());
}

//! read_file() of a document that must be an object whose "format" is `format`.
//! \throw oris::InvalidInput "<path>: format: expected \"<format>\"" otherwise.
template <typename Json = nlohmann::json>
Json read_document(const std::filesystem::path& path, std::string_view what, std::string_view format) {
    Json j = read_file<Json>(path, what);
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() ||
        j["format"].template get<std::string>() != format)
        throw InvalidInput(path.string() + ": format: expected \"" + std::string(format) + "\"");
    return j;
}

//! {"width": 51.2, ..., "upper_protrusion": null}: every dimension in MODEL order, null where
//! not observed. \throw oris::InvalidInput "<where>.<dim>: not a finite number" for NaN or inf.
inline nlohmann::ordered_json lip_dims_to_json(const LipDimensions& d, const std::string& where) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (int i = 0; i < kLipDimCount; ++i) {
        const std::string name(kLipDimNames[static_cast<std::size_t>(i)]);
        const auto& v = d.mm[static_cast<std::size_t>(i)];
        if (v && !std::isfinite(*v)) throw InvalidInput(where + "." + name + ": not a finite number");
        j[name] = v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
    }
    return j;
}

//! The inverse of lip_dims_to_json(); dimensions may be left out or null (not observed).
//! \throw oris::InvalidInput naming `where` and the field: not an object, an unknown dimension,
//! a value that is not a finite number.
template <typename Json>
LipDimensions lip_dims_from_json(const Json& j, const std::string& where) {
    if (!j.is_object()) throw InvalidInput(where + ": expected an object of lip dimensions");
    LipDimensions d;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const auto dim = find_lip_dim(it.key());
        if (!dim) throw InvalidInput(where + "." + it.key() + ": unknown lip dimension");
        if (it.value().is_null()) continue;
        if (!it.value().is_number())
            throw InvalidInput(where + "." + it.key() + ": expected a number or null, got " +
                               it.value().dump());
        const double v = it.value().template get<double>();
        if (!std::isfinite(v)) throw InvalidInput(where + "." + it.key() + ": not a finite number");
        d[*dim] = v;
    }
    return d;
}

}  // namespace oris::jsonio
