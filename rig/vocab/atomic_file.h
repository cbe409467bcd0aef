#pragma once
//! \file Atomic file writing: write to `name.tmp` beside the target, flush, check, rename.
//! A failed write leaves whatever the user had at `path` untouched.

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <system_error>

#include "rig/vocab/errors.h"

namespace oris {

//! Writes a file through `writer`, atomically replacing `path`.
//! \throw IoError if the temporary file cannot be opened, written or renamed; the temporary file
//!        is removed and `path` keeps its previous content.
inline void write_file_atomically(const std::filesystem::path& path,
                                  const std::function<void(std::ostream&)>& writer,
                                  bool binary = false) {
    namespace fs = std::filesystem;
    fs::path tmp = path;
    tmp += ".tmp";
    try {
        {
            std::ofstream out(tmp, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                                          : std::ios::out | std::ios::trunc);
            if (!out) throw IoError(path.string() + ": cannot open for writing");
            writer(out);
            out.flush();
            if (!out) throw IoError(path.string() + ": write failed");
        }
        std::error_code ec;
        fs::rename(tmp, path, ec);
        if (ec) throw IoError(path.string() + ": cannot rename temporary file: " + ec.message());
    } catch (...) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw;
    }
}

//! Atomically replaces `path` with a file produced by `producer(tmp_path)`: for writers (OpenCV,
//! OpenMesh, FFmpeg) that want a path rather than a stream. The producer must create tmp_path.
//! The temporary keeps the target's extension (`out.tmp.png`) so format-by-extension still works.
inline void replace_file_atomically(const std::filesystem::path& path,
                                    const std::function<void(const std::filesystem::path&)>& producer) {
    namespace fs = std::filesystem;
    fs::path tmp = path;
    tmp.replace_extension(".tmp" + path.extension().string());
    try {
        producer(tmp);
        std::error_code ec;
        if (!fs::exists(tmp, ec)) throw IoError(path.string() + ": writer produced no file");
        fs::rename(tmp, path, ec);
        if (ec) throw IoError(path.string() + ": cannot rename temporary file: " + ec.message());
    } catch (...) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw;
    }
}

//! A scratch file beside an output (e.g. audio handed to an encoder by path), removed when this
//! object goes out of scope, whether the work using it succeeded or threw.
class TemporaryFile {
public:
    //! The path `beside` with its extension replaced by `suffix` (e.g. ".audio.tmp.wav").
    TemporaryFile(const std::filesystem::path& beside, const std::string& suffix)
        : path_(std::filesystem::path(beside).replace_extension(suffix)) {}
    ~TemporaryFile() {
        std::error_code ignored;
        std::filesystem::remove(path_, ignored);
    }
    TemporaryFile(const TemporaryFile&) = delete;
    TemporaryFile& operator=(const TemporaryFile&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace oris
