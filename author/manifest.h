#pragma once
//! \file The clip manifest of `oris build --manifest` and `oris eval corpus --manifest`: its one
//! reader, apart from the corpus build so that the fuzz targets (fuzz/) read it without linking
//! capture, render or media.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace oris::author {

//! One clip of a corpus and what is known about its speech.
struct ClipSpec {
    std::filesystem::path video;
    std::optional<std::filesystem::path> transcript;  //!< any format oris reads
    std::optional<std::string> text;                  //!< what is said, aligned on the clip's audio
    std::string talker;                               //!< "" = from the file name or unknown
};

//! A manifest: one clip a line, tab-separated `video [transcript] [text] [talker]`; an empty
//! field or "-" is none; blank lines and lines starting with '#' are skipped, and a first line
//! whose first field is "video" (a header). Relative paths are from the manifest's folder.
//! \throw oris::IoError (unreadable) / oris::InvalidInput naming the file and line.
std::vector<ClipSpec> read_manifest(const std::filesystem::path& path);

}  // namespace oris::author
