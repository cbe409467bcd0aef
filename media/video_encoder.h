#pragma once
// H.264 MP4 writing for `oris animate` (front end; FFmpeg's libavcodec/libavformat with libx264),
// with an optional audio track decoded from any file FFmpeg reads (speech::decode_audio, at the
// file's own rate, downmixed to stereo when it has more channels) and encoded as AAC.

#include <filesystem>
#include <memory>
#include <optional>

#include "render/render.h"

namespace oris::media {

class VideoEncoder {
public:
    //! Opens `path` for writing frames of width x height (made even by cropping) at `fps`.
    //! \throw oris::IoError naming the file and the FFmpeg error (the audio file's too).
    VideoEncoder(const std::filesystem::path& path,
                 int width,
                 int height,
                 double fps,
                 const std::optional<std::filesystem::path>& audio);
    ~VideoEncoder();
    VideoEncoder(const VideoEncoder&) = delete;
    VideoEncoder& operator=(const VideoEncoder&) = delete;

    //! Encodes one RGB frame (same size as given to the constructor). \throw oris::IoError
    void add(const render::Image& frame);
    //! Flushes the encoders, muxes the audio and writes the trailer. \throw oris::IoError
    void finish();
    int frames() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace oris::media
