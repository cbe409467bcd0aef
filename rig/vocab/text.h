#pragma once
//! \file Small text helpers shared by every module.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string>
#include <string_view>

#include "rig/vocab/errors.h"

namespace oris {

//! ASCII lower case (file extensions, phone labels, keywords; not for prose).
inline std::string to_lower_ascii(std::string_view text) {
    std::string s(text);
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

//! The extension with its dot, lower case: "clip.MP4" -> ".mp4"; "" when there is none.
inline std::string lower_extension(const std::filesystem::path& path) {
    return to_lower_ascii(path.extension().string());
}

//! Calls `fn(line, number)` for every line of a stream (numbers from 1, the newline and a
//! trailing '\r' removed), as each line arrives. \throw oris::IoError "<name>: read failed" on a
//! read error; whatever `fn` throws.
template <class Fn>
void for_each_line(std::istream& in, std::string_view name, Fn&& fn) {
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        fn(line, ++number);
    }
    if (in.bad()) throw IoError(std::string(name) + ": read failed");
}

//! Calls `fn(line, number)` for every line of a text file, as the stream version does.
//! \throw oris::IoError "<path>: <cannot_open>" when it cannot be opened, "<path>: read failed"
//! on a read error; whatever `fn` throws.
template <class Fn>
void for_each_line(const std::filesystem::path& path, std::string_view cannot_open, Fn&& fn) {
    std::ifstream in(path);
    if (!in) throw IoError(path.string() + ": " + std::string(cannot_open));
    for_each_line(static_cast<std::istream&>(in), path.string(), std::forward<Fn>(fn));
}

}  // namespace oris
