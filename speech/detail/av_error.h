#pragma once
//! \file FFmpeg's text for an error code. FFmpeg is private to the sources of speech (decoding)
//! and media (encoding); this internal header is the one place both take the text from.

#include <string>

extern "C" {
#include <libavutil/error.h>
}

namespace oris::detail {

inline std::string av_error(int code) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(code, buf, sizeof buf);
    return buf;
}

}  // namespace oris::detail
