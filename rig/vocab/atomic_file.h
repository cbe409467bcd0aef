#pragma once
//! \file Atomic file writing: write to a temporary file beside the target, flush, check, rename.
//! A failed write leaves whatever the user had at `path` untouched.
//!
//! Every temporary file (the `<name>.<pid>-<n>.tmp` of a write, a TemporaryFile) is listed in a
//! process-wide registry while it exists; SIGINT, SIGTERM and SIGHUP remove the listed files
//! before the process dies of the signal, so Ctrl-C during a long command leaves the previous
//! output and no temporary behind. The temporary's name is unique per process and write, so two
//! processes writing the same output each rename a complete file and the last rename wins: one
//! complete file, never an interleaving. A writer killed outright (SIGKILL, power loss) leaves at
//! most a `.tmp` file, which no reader takes for the output.

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <system_error>

#include "rig/vocab/errors.h"

namespace oris {

namespace detail {

//! The registry of live temporary files: fixed slots the signal handler can walk without locks
//! or allocation (unlink() is async-signal-safe).
struct TemporaryRegistry {
    static constexpr std::size_t kSlots = 64;
    static constexpr std::size_t kPathBytes = 4096;
    struct Slot {
        std::atomic<bool> taken{false};
        std::atomic<bool> live{false};
        char path[kPathBytes] = {};
    };
    std::array<Slot, kSlots> slots;
    std::atomic<unsigned> counter{0};
};

inline TemporaryRegistry& temporary_registry() {
    static TemporaryRegistry registry;
    return registry;
}

inline void remove_temporaries_and_reraise(int sig) {
    for (auto& slot : temporary_registry().slots)
        if (slot.live.load()) ::unlink(slot.path);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

//! Installs the cleanup for SIGINT, SIGTERM and SIGHUP where the signal still has its default
//! action (a program's own handler is left alone).
inline void install_temporary_cleanup() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
            struct sigaction sa {};
            sa.sa_handler = remove_temporaries_and_reraise;
            sigemptyset(&sa.sa_mask);
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

//! Lists `path` as a live temporary until destroyed (then unlisted, not removed).
class RegisteredTemporary {
public:
    explicit RegisteredTemporary(const std::filesystem::path& path) {
        install_temporary_cleanup();
        const std::string p = std::filesystem::absolute(path).string();
        if (p.size() >= TemporaryRegistry::kPathBytes) return;  // not listed: removed on errors only
        for (auto& s : temporary_registry().slots) {
            bool expected = false;
            if (!s.taken.compare_exchange_strong(expected, true)) continue;
            std::memcpy(s.path, p.c_str(), p.size() + 1);
            s.live.store(true);
            slot_ = &s;
            return;
        }
    }
    ~RegisteredTemporary() {
        if (!slot_) return;
        slot_->live.store(false);
        slot_->taken.store(false);
    }
    RegisteredTemporary(const RegisteredTemporary&) = delete;
    RegisteredTemporary& operator=(const RegisteredTemporary&) = delete;

private:
    TemporaryRegistry::Slot* slot_ = nullptr;
};

//! `.<pid>-<n>.tmp`: unique per process and call.
inline std::string unique_tmp_suffix() {
    std::string s(".");  // appended piecewise: GCC 12 warns (-Wrestrict) on "." + std::string
    s += std::to_string(::getpid());
    s += '-';
    s += std::to_string(temporary_registry().counter++);
    s += ".tmp";
    return s;
}

}  // namespace detail

//! Writes a file through `writer`, atomically replacing `path`.
//! \throw IoError if the temporary file cannot be opened, written or renamed; the temporary file
//!        is removed and `path` keeps its previous content.
inline void write_file_atomically(const std::filesystem::path& path,
                                  const std::function<void(std::ostream&)>& writer,
                                  bool binary = false) {
    namespace fs = std::filesystem;
    fs::path tmp = path;
    tmp += detail::unique_tmp_suffix();
    const detail::RegisteredTemporary listed(tmp);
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
//! The temporary keeps the target's extension (`out.<pid>-<n>.tmp.png`) so format-by-extension
//! still works.
inline void replace_file_atomically(const std::filesystem::path& path,
                                    const std::function<void(const std::filesystem::path&)>& producer) {
    namespace fs = std::filesystem;
    fs::path tmp = path;
    tmp.replace_extension(detail::unique_tmp_suffix() + path.extension().string());
    const detail::RegisteredTemporary listed(tmp);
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
        : path_(std::filesystem::path(beside).replace_extension(suffix)), listed_(path_) {}
    ~TemporaryFile() {
        std::error_code ignored;
        std::filesystem::remove(path_, ignored);
    }
    TemporaryFile(const TemporaryFile&) = delete;
    TemporaryFile& operator=(const TemporaryFile&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    detail::RegisteredTemporary listed_;
};

}  // namespace oris
