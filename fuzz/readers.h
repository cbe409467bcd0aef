#pragma once
//! \file Every reader of a file (or option) a user hands oris, as the fuzz targets and the
//! fuzz regression test call it: one entry per reader, fed a path.
//!
//! The contract each reader is held to: it returns, or it throws oris::InvalidInput or
//! oris::IoError whose message names the file (or the option). Anything else (another exception,
//! a crash, a sanitizer report, a hang) is a defect.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace oris::fuzz {

struct Reader {
    std::string_view name;  //!< the fuzz target is fuzz_<name>
    std::string_view ext;   //!< the extension the input is written with (selects the format)
    //! Reads `path` (its contents, for an option parser); returns the name its messages contain.
    std::string (*read)(const std::filesystem::path& path);
    //! For an option parser, the option its error messages must name; "" for a file reader,
    //! whose messages must name the file.
    std::string_view option = {};
};

std::span<const Reader> readers();
const Reader* find_reader(std::string_view name);

//! Loads once what `reader` shares between inputs (the CMU dictionary of the transcript readers,
//! the sample rig of --set), so that one-time cost is not charged to the first input's timeout.
void warm_up(const Reader& reader);

enum class Outcome { Accepted, Refused };

//! Feeds `path` to `reader`. \throw std::logic_error describing the defect when the reader
//! throws anything but oris::InvalidInput / oris::IoError, or a message that does not name the
//! file.
Outcome feed(const Reader& reader, const std::filesystem::path& path);

}  // namespace oris::fuzz
