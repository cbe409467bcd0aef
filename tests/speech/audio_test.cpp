// speech::decode_audio against the `ffmpeg` program: the 16 kHz mono samples are the bytes
// `ffmpeg -i FILE -vn -ac 1 -ar 16000 -f s16le -` writes (a recording inside a video, pocketsphinx's
// headerless .raw, an espeak-ng WAV at 22050 Hz), and the error contract of read_audio_16k.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rig/vocab/errors.h"
#include "speech/align.h"
#include "speech/audio.h"
#include "speech/synth.h"

namespace fs = std::filesystem;
using namespace oris;

namespace {

const fs::path kGrid = fs::path(ORIS_TEST_DATA_DIR) / "capture" / "swwp2s.mpg";
const fs::path kGoforward = "/usr/share/pocketsphinx/test/data/goforward.raw";

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// What the ffmpeg program writes for `path` as 16-bit little-endian at `rate` with `channels`.
std::vector<std::int16_t> ffmpeg_s16(const fs::path& path, int rate, int channels) {
    const std::string raw = path.extension() == ".raw" ? "-f s16le -ar 16000 -ac 1 " : "";
    const std::string cmd = "ffmpeg -nostdin -v error " + raw + "-i " + quoted(path.string()) +
                            " -vn -ac " + std::to_string(channels) + " -ar " +
                            std::to_string(rate) + " -f s16le -acodec pcm_s16le -";
    FILE* pipe = popen(cmd.c_str(), "r");
    EXPECT_NE(pipe, nullptr) << cmd;
    std::vector<std::int16_t> samples;
    if (!pipe) return samples;
    std::int16_t buf[8192];
    std::size_t n = 0;
    while ((n = std::fread(buf, sizeof buf[0], std::size(buf), pipe)) > 0)
        samples.insert(samples.end(), buf, buf + n);
    EXPECT_EQ(pclose(pipe), 0) << cmd;
    return samples;
}

// An espeak-ng WAV (22050 Hz mono): libespeak-ng's samples, as `espeak-ng -w` writes them.
struct EspeakWav {
    fs::path path = fs::temp_directory_path() /
                    ("oris-audio-test-" + std::to_string(::getpid()) + ".wav");
    EspeakWav() {
        const auto speech = speech::synthesise("Bob sat on the mat");
        speech::write_wav(path, speech.samples, speech.sample_rate);
    }
    ~EspeakWav() {
        std::error_code ignored;
        fs::remove(path, ignored);
    }
};

void expect_as_ffmpeg(const fs::path& path) {
    const auto want = ffmpeg_s16(path, 16000, 1);
    ASSERT_FALSE(want.empty()) << path;
    const auto got = speech::decode_audio(path, {.sample_rate = 16000, .channels = 1});
    EXPECT_EQ(got.sample_rate, 16000);
    EXPECT_EQ(got.channels, 1);
    EXPECT_TRUE(got.floats.empty());
    ASSERT_EQ(got.int16.size(), want.size()) << path;
    EXPECT_TRUE(got.int16 == want) << path << ": samples differ from the ffmpeg program's";
    EXPECT_TRUE(speech::read_audio_16k(path) == want) << path;
}

}  // namespace

TEST(DecodeAudio, SixteenKilohertzMonoIsWhatTheFfmpegProgramWrites) {
    expect_as_ffmpeg(kGrid);
    expect_as_ffmpeg(kGoforward);
    EspeakWav wav;
    expect_as_ffmpeg(wav.path);
}

TEST(DecodeAudio, TheFilesOwnRateAndChannelsAsFloats) {
    EspeakWav wav;
    const auto own = speech::decode_audio(wav.path, {.format = speech::SampleFormat::Float});
    EXPECT_EQ(own.sample_rate, 22050);
    EXPECT_EQ(own.channels, 1);
    EXPECT_TRUE(own.int16.empty());
    // 16-bit PCM as floats is exact: sample / 32768
    const auto want = ffmpeg_s16(wav.path, 22050, 1);
    ASSERT_EQ(own.floats.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i)
        ASSERT_EQ(own.floats[i], static_cast<float>(want[i]) / 32768.0f) << "sample " << i;
    EXPECT_EQ(own.frames(), want.size());
}

TEST(DecodeAudio, ErrorsNameTheFile) {
    const fs::path missing = "/nonexistent/oris-audio.wav";
    try {
        speech::decode_audio(missing);
        FAIL() << "no error for a missing file";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    }
    const fs::path text = fs::temp_directory_path() /
                          ("oris-audio-test-" + std::to_string(::getpid()) + ".txt");
    std::ofstream(text) << "not audio at all\n";
    try {
        speech::read_audio_16k(text);
        ADD_FAILURE() << "no error for a text file";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find(text.string()), std::string::npos) << e.what();
    }
    fs::remove(text);
}
