#pragma once
//! \file Bounded resources: how much an input file may ask of oris. Every reader checks what a
//! file asks for (vertices, faces, JSON depth, transcript duration and entries, video frames and
//! resolution, string lengths) against one table and refuses more with an InvalidInput naming
//! the file, the quantity and the option that raises it (`oris --limit NAME=N ...`).
//!
//! The defaults are far above any face, clip or transcript oris is meant for (a 10-hour
//! transcript, a 5-million-vertex scan) and far below what would exhaust memory or time.

#include <cmath>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "rig/vocab/errors.h"

namespace oris {

enum class Limit {
    JsonDepth,          //!< nesting of arrays and objects in a JSON file
    FileBytes,          //!< size of a text or JSON file read whole
    MeshVertices,       //!< vertices of a mesh file
    MeshFaces,          //!< faces of a mesh file
    TranscriptSeconds,  //!< end time of a transcript entry (seconds)
    TranscriptEntries,  //!< labels in a transcript
    VideoFrames,        //!< frames of a video (read or written)
    VideoPixels,        //!< width or height of a video, in pixels
    StringBytes,        //!< one name or label read from a file
    Count
};

struct LimitInfo {
    std::string_view name;  //!< what --limit takes
    std::int64_t value;     //!< the default
    std::string_view what;  //!< for messages and --help
    std::int64_t ceiling = 0;  //!< the most --limit may set (0: no ceiling)
};

inline constexpr std::array<LimitInfo, static_cast<std::size_t>(Limit::Count)> kLimitDefaults{{
    // Parsed JSON is copied and freed recursively: far beyond 10,000 levels the stack overflows.
    {"json-depth", 100, "nesting depth of a JSON file", 10'000},
    {"file-bytes", std::int64_t{1} << 30, "bytes of a text or JSON file"},
    {"mesh-vertices", 5'000'000, "vertices of a mesh"},
    {"mesh-faces", 10'000'000, "faces of a mesh"},
    {"transcript-seconds", 36'000, "end time of a transcript, in seconds,"},
    {"transcript-entries", 1'000'000, "entries of a transcript"},
    {"video-frames", 2'000'000, "frames of a video"},
    {"video-pixels", 8192, "width or height of a video in pixels"},
    {"string-bytes", 4096, "bytes of one name or label"},
}};

namespace detail {
inline std::array<std::int64_t, static_cast<std::size_t>(Limit::Count)>& limit_values() {
    static std::array<std::int64_t, static_cast<std::size_t>(Limit::Count)> values = [] {
        std::array<std::int64_t, static_cast<std::size_t>(Limit::Count)> v{};
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = kLimitDefaults[i].value;
        return v;
    }();
    return values;
}
}  // namespace detail

//! The limit in force (the default unless set_limit() raised or lowered it).
inline std::int64_t limit(Limit which) {
    return detail::limit_values()[static_cast<std::size_t>(which)];
}

//! Sets a limit for the rest of the process (the front end's `--limit NAME=N`).
inline void set_limit(Limit which, std::int64_t value) {
    detail::limit_values()[static_cast<std::size_t>(which)] = value;
}

//! "NAME=N" as --limit takes it. \throw InvalidInput naming the known limits otherwise.
inline void set_limit_from_option(std::string_view spec) {
    const auto eq = spec.find('=');
    const std::string_view name = spec.substr(0, eq);
    for (std::size_t i = 0; i < kLimitDefaults.size(); ++i) {
        if (kLimitDefaults[i].name != name) continue;
        if (eq == std::string_view::npos) break;
        const std::string number(spec.substr(eq + 1));
        std::size_t used = 0;
        long long v = -1;
        try {
            v = std::stoll(number, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != number.size() || number.empty() || v <= 0)
            throw InvalidInput("--limit " + std::string(spec) + ": expected a positive integer");
        if (kLimitDefaults[i].ceiling > 0 && v > kLimitDefaults[i].ceiling)
            throw InvalidInput("--limit " + std::string(spec) + ": at most " +
                               std::to_string(kLimitDefaults[i].ceiling) + " is safe");
        set_limit(static_cast<Limit>(i), v);
        return;
    }
    std::string known;
    for (const auto& l : kLimitDefaults) known += (known.empty() ? "" : ", ") + std::string(l.name);
    throw InvalidInput("--limit " + std::string(spec) + ": expected NAME=N with NAME one of " + known);
}

//! \throw InvalidInput "<where>: <count> <what> exceeds the limit of <N> (raise it with
//! `oris --limit NAME=M`)" when `count` is above the limit.
inline void check_limit(Limit which, double count, const std::string& where) {
    const auto& info = kLimitDefaults[static_cast<std::size_t>(which)];
    const auto n = limit(which);
    if (std::isnan(count)) throw InvalidInput(where + ": " + std::string(info.what) + " is not a number");
    if (!(count <= static_cast<double>(n)))
        throw InvalidInput(where + ": " + std::string(info.what) + " is " +
                           (count > 1e15 ? std::string("too large") : std::to_string(static_cast<long long>(count))) +
                           ", above the limit of " + std::to_string(n) + " (raise it with `oris --limit " +
                           std::string(info.name) + "=N`)");
}

}  // namespace oris
