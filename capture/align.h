#pragma once
//! \file Phoneme-level forced alignment of recorded speech with pocketsphinx (Debian's
//! 5prealpha and its US-English acoustic model): the expected phones come from the CMU
//! dictionary (capture/transcript.h), optional silences between words, and the audio is decoded
//! against that linear phone grammar; without a text, free phone recognition (allphone search
//! with the en-us phone language model).
//!
//! Times are seconds; pocketsphinx frames are 10 ms, so boundaries are multiples of 0.01 s.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "capture/transcript.h"

namespace oris::capture {

//! Sample rate pocketsphinx's en-us model expects, Hz.
inline constexpr int kAlignSampleRate = 16000;
//! pocketsphinx frame rate, frames per second.
inline constexpr double kAlignFrameRate = 100.0;

struct AlignOptions {
    std::filesystem::path model_dir = "/usr/share/pocketsphinx/model/en-us/en-us";
    std::filesystem::path dictionary = kDefaultDictionaryPath;
    std::filesystem::path phone_lm = "/usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin";
    bool optional_silences = true;  //!< allow a pause between any two words
};

struct Alignment {
    std::vector<TimedLabel> phones;  //!< ARPAbet, lowercase, no stress; pauses are "sil"
    std::vector<TimedLabel> words;   //!< the words of the text (empty for phone recognition)
    bool recognised = false;         //!< true: no text was given, phones were recognised
    double audio_s = 0;              //!< duration of the audio
    //! Share of the text's phones squeezed to pocketsphinx's minimum duration (3 frames, under
    //! kShortPhoneS): low for a text that matches the speech, high when the decoder has to force
    //! phones that are not there. 1 when the grammar could not be decoded at all.
    double short_phone_share = 0;
    //! short_phone_share above kLowConfidenceShortShare, or the grammar could not be decoded
    //! (then the phones are spread evenly over the audio).
    bool low_confidence = false;
};

//! A phone shorter than this is at the decoder's minimum duration (3 frames of 10 ms).
inline constexpr double kShortPhoneS = 0.035;
//! More than this share of minimum-duration phones is a low-confidence alignment: matching
//! espeak-ng, GRID and pocketsphinx test recordings measured 0.00-0.12, unrelated texts
//! 0.25-0.58 (see tests/capture/align_test.cpp).
inline constexpr double kLowConfidenceShortShare = 0.2;

//! Reads any audio FFmpeg can decode (through the `ffmpeg` program) as 16 kHz mono 16-bit; a
//! headerless `.raw` file is taken as 16 kHz mono 16-bit little-endian (pocketsphinx's test data).
//! \throw oris::IoError for a missing or unreadable file; oris::InvalidInput naming the file for
//! a format FFmpeg cannot decode or a file with no audio.
std::vector<std::int16_t> read_audio_16k(const std::filesystem::path& path);

//! Words of a text as the dictionary spells them: lowercase, punctuation other than inner
//! apostrophes removed.
std::vector<std::string> text_words(const std::string& text);

//! Aligns 16 kHz mono samples to `text` (nullopt: phone recognition).
//! \throw oris::InvalidInput naming every word missing from the dictionary, for empty text, for
//! audio shorter than 0.1 s or silent; oris::IoError when the model cannot be loaded.
Alignment align_samples(const std::vector<std::int16_t>& samples,
                        const std::optional<std::string>& text,
                        const AlignOptions& options = {});

//! read_audio_16k then align_samples; messages name the file.
Alignment align_audio(const std::filesystem::path& audio,
                      const std::optional<std::string>& text,
                      const AlignOptions& options = {});

}  // namespace oris::capture
