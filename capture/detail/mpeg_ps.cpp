// MPEG program stream structure walk (ISO/IEC 11172-1 system layer, ISO/IEC 13818-1 2.5).

#include "capture/detail/mpeg_ps.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "rig/vocab/errors.h"

namespace oris::capture::detail {
namespace {

constexpr std::uint8_t kPackStart = 0xBA;
constexpr std::uint8_t kEndCode = 0xB9;
constexpr std::uint8_t kSystemHeader = 0xBB;  // codes 0xBB..0xFF carry a 16-bit length
constexpr std::size_t kMpeg1PackBytes = 12;   // 11172-1: '0010' SCR mux_rate, fixed size
constexpr std::size_t kMpeg2PackBytes = 14;   // 13818-1: '01' SCR ... + pack_stuffing_length
constexpr std::size_t kWindowBytes = 64 * 1024;  // the file is read in blocks of this size

}  // namespace

ProgramStreamCheck check_program_stream(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string() + ": cannot read");
    ProgramStreamCheck c;
    std::error_code ec;
    const std::uint64_t n = std::filesystem::file_size(path, ec);
    if (ec) throw IoError(path.string() + ": cannot read its size: " + ec.message());
    c.file_bytes = n;
    // Only the headers are used (at most 14 bytes a structure). They are served from a window of
    // the file read in blocks as the walk moves forward: a seek and a read for every header cost
    // ~2 % of a batch build's CPU (the stream's buffer is dropped and refilled at every seek).
    std::array<std::uint8_t, kMpeg2PackBytes> h{};
    std::vector<char> window(kWindowBytes);
    std::uint64_t window_at = 0, window_len = 0;
    auto read_at = [&](std::uint64_t at) {
        h.fill(0);
        const std::uint64_t want = std::min<std::uint64_t>(h.size(), n - at);
        if (at < window_at || at + want > window_at + window_len) {
            in.clear();
            in.seekg(static_cast<std::streamoff>(at));
            in.read(window.data(), static_cast<std::streamsize>(std::min<std::uint64_t>(window.size(), n - at)));
            window_at = at;
            window_len = static_cast<std::uint64_t>(std::max<std::streamsize>(in.gcount(), 0));
            if (window_len < want) throw IoError(path.string() + ": read error at byte " + std::to_string(at));
        }
        std::memcpy(h.data(), window.data() + (at - window_at), static_cast<std::size_t>(want));
        return want;
    };
    auto is_start_code = [&](std::uint64_t avail) { return avail >= 4 && h[0] == 0 && h[1] == 0 && h[2] == 1; };
    if (n < 4 || !is_start_code(read_at(0)) || h[3] != kPackStart) return c;  // NotProgramStream
    std::uint64_t i = 0;
    while (i < n) {
        const std::uint64_t avail = read_at(i);
        c.last_start = i;
        if (!is_start_code(avail)) {
            // "00 00 01" at the very end: a cut inside a start code. One or two zero bytes could
            // as well be padding after a complete stream, so they get no verdict (no false
            // alarm); anything else: lost sync.
            const bool cut = avail == 3 && h[0] == 0 && h[1] == 0 && h[2] == 1;
            c.verdict = cut ? ProgramStreamCheck::Verdict::Truncated : ProgramStreamCheck::Verdict::Unparsed;
            c.last_end = i + 4;
            c.last_code = -1;
            return c;
        }
        const std::uint8_t code = h[3];
        c.last_code = code;
        std::uint64_t len = 0;
        if (code == kEndCode) {
            c.verdict = ProgramStreamCheck::Verdict::Complete;
            c.last_end = i + 4;
            return c;
        }
        if (code == kPackStart) {
            if (avail < 5 || (h[4] >> 4) == 0x2) {
                len = kMpeg1PackBytes;  // (cut before the version bits: at least this long)
            } else if ((h[4] >> 6) == 0x1) {
                len = kMpeg2PackBytes + (avail >= kMpeg2PackBytes ? (h[kMpeg2PackBytes - 1] & 0x7u) : 0u);
            } else {
                c.verdict = ProgramStreamCheck::Verdict::Unparsed;
                return c;
            }
        } else if (code >= kSystemHeader) {
            len = 6 + (avail >= 6 ? (std::uint64_t{h[4]} << 8 | h[5]) : 0);
            if (code != kSystemHeader) ++c.packets;
        } else {  // an elementary-stream code where a system-layer structure must begin
            c.verdict = ProgramStreamCheck::Verdict::Unparsed;
            return c;
        }
        c.last_end = i + len;
        i += len;
    }
    c.verdict = i == n ? ProgramStreamCheck::Verdict::Complete : ProgramStreamCheck::Verdict::Truncated;
    return c;
}

std::string describe(const ProgramStreamCheck& c) {
    std::ostringstream s;
    s << "the MPEG program stream's last structure (start code 0x";
    if (c.last_code >= 0) {
        s << std::hex << std::uppercase << "000001" << c.last_code << std::dec;
    } else {
        s << "?";
    }
    s << ") at byte " << c.last_start << " states " << (c.last_end - c.last_start) << " bytes, the file ends after "
      << (c.file_bytes - c.last_start);
    return s.str();
}

}  // namespace oris::capture::detail
