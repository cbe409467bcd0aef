#pragma once
//! \file The one audio decoder: any file FFmpeg's libraries read (WAV, MP3, the sound of a video),
//! converted with libswresample to the rate, channel count and sample format asked for. A
//! headerless `.raw` file is taken as 16 kHz mono 16-bit little-endian (pocketsphinx's test data).
//! libswresample runs with its defaults, as the `ffmpeg` program's aresample does, so the samples
//! are the ones `ffmpeg -i FILE -ac C -ar R -f s16le -` writes (tests/speech/audio_test.cpp).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace oris::speech {

enum class SampleFormat { Int16, Float };

struct AudioRequest {
    int sample_rate = 0;   //!< Hz; 0 = the file's own
    int channels = 0;      //!< 0 = the file's own (at most max_channels)
    int max_channels = 0;  //!< with channels 0: downmix a file with more channels to this many
    SampleFormat format = SampleFormat::Int16;
};

struct DecodedAudio {
    int sample_rate = 0;
    int channels = 0;
    //! Interleaved samples, in the requested format: int16 for SampleFormat::Int16, floats
    //! (full scale +-1) for SampleFormat::Float; the other vector is empty.
    std::vector<std::int16_t> int16;
    std::vector<float> floats;
    std::size_t frames() const {
        const std::size_t n = int16.empty() ? floats.size() : int16.size();
        return channels > 0 ? n / static_cast<std::size_t>(channels) : 0;
    }
};

//! Decodes the best audio stream of `path`.
//! \throw oris::IoError for a missing or unreadable file; oris::InvalidInput naming the file for
//! a format FFmpeg cannot decode or a file with no audio.
DecodedAudio decode_audio(const std::filesystem::path& path, const AudioRequest& request = {});

}  // namespace oris::speech
