#pragma once
//! \file Phoneme-level forced alignment of recorded speech with pocketsphinx (Debian's
//! 5prealpha and its US-English acoustic model): the expected phones come from the CMU
//! dictionary (capture/transcript.h; every pronunciation of a word is an alternative), or for
//! words it lacks from a letter-to-sound function; optional silences go between words, and the
//! audio, with a faint fixed dither (kAlignDitherRms), is decoded against that phone grammar.
//! Without a text, free phone recognition (allphone search with the en-us phone language model).
//!
//! Times are seconds; pocketsphinx frames are 10 ms, so boundaries are multiples of 0.01 s.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "speech/labels.h"
#include "speech/transcript.h"

namespace oris::speech {

//! Sample rate pocketsphinx's en-us model expects, Hz.
inline constexpr int kAlignSampleRate = 16000;
//! pocketsphinx frame rate, frames per second.
inline constexpr double kAlignFrameRate = 100.0;

struct AlignOptions {
    std::filesystem::path model_dir = "/usr/share/pocketsphinx/model/en-us/en-us";
    std::filesystem::path dictionary = kDefaultDictionaryPath;
    std::filesystem::path phone_lm = "/usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin";
    bool optional_silences = true;  //!< allow a pause between any two words
    //! Offer every dictionary pronunciation of a word (`to`: t uw | t ih | t ah), not only the
    //! first: the decoder keeps the one spoken.
    bool alternate_pronunciations = true;
    //! Letter-to-sound for words missing from the dictionary (oris align --g2p: espeak-ng's, see
    //! espeak_to_arpabet). Returns lowercase ARPAbet phones; empty = no pronunciation. Unset:
    //! a missing word is an error.
    std::function<std::vector<std::string>(const std::string& word)> letter_to_sound;
};

//! RMS, in 16-bit sample units (-70 dBFS), of the fixed pseudo-random dither added to the audio
//! before decoding. Synthetic speech (espeak-ng) has stretches of exact digital zeros in pauses
//! and stop closures; their log energy is floored to a value no training recording has, and the
//! acoustic model then scores stop closures and weak consonants as pauses. Recordings have a
//! noise floor far above this, which buries it.
inline constexpr double kAlignDitherRms = 10.0;

struct Alignment {
    std::vector<TimedLabel> phones;  //!< ARPAbet, lowercase, no stress; pauses are "sil"
    std::vector<TimedLabel> words;   //!< the words of the text (empty for phone recognition)
    //! Words of the text not in the dictionary, pronounced by AlignOptions::letter_to_sound.
    std::vector<std::string> letter_to_sound_words;
    bool recognised = false;         //!< true: no text was given, phones were recognised
    double audio_s = 0;              //!< duration of the audio
    //! Share of the text's phones squeezed to pocketsphinx's minimum duration (3 frames, under
    //! kShortPhoneS): low for a text that matches the speech, high when the decoder has to force
    //! phones that are not there. 1 when the grammar could not be decoded at all.
    double short_phone_share = 0;
    //! Share of the loud frames (within kLoudFrameDb of the 95th percentile of frame energy) that
    //! the decoder labelled "sil": speech the text has no phones for.
    double silenced_speech_share = 0;
    //! short_phone_share + silenced_speech_share above kLowConfidenceScore, or the grammar could
    //! not be decoded (then the phones are spread evenly over the audio).
    bool low_confidence = false;
};

//! A phone shorter than this is at the decoder's minimum duration (3 frames of 10 ms).
inline constexpr double kShortPhoneS = 0.035;
//! A frame is loud (speech, not a pause) within this many dB of the audio's 95th percentile.
inline constexpr double kLoudFrameDb = 20.0;
//! Above this sum of short_phone_share and silenced_speech_share an alignment is low-confidence.
//! Measured (tests/capture/align_test.cpp, capture/README.md): matching texts on espeak-ng, GRID
//! and pocketsphinx recordings 0.00-0.28; unrelated or truncated texts 0.31-0.64.
inline constexpr double kLowConfidenceScore = 0.3;

//! Reads any audio FFmpeg can decode as 16 kHz mono 16-bit: decode_audio(path, {16000, 1})
//! (speech/audio.h); a headerless `.raw` file is taken as 16 kHz mono 16-bit little-endian
//! (pocketsphinx's test data).
//! \throw oris::IoError for a missing or unreadable file; oris::InvalidInput naming the file for
//! a format FFmpeg cannot decode or a file with no audio.
std::vector<std::int16_t> read_audio_16k(const std::filesystem::path& path);

//! Words of a text as the dictionary spells them: lowercase, punctuation other than inner
//! apostrophes removed.
std::vector<std::string> text_words(const std::string& text);

//! ARPAbet phones (lowercase, no stress) of espeak-ng phoneme mnemonics: one word's phoneme
//! string as espeak_TextToPhonemes / `espeak-ng -x` writes it ("k'wIk", "DI2; 'i:vnIN") or one
//! phoneme event name ("aI@"). Stress and boundary marks (' , % = ; _ ! | and a lone :) are
//! skipped. An
//! espeak phoneme may give several phones ("@L" -> ah l, "aI@" -> ay er); espeak's flap "t#" is
//! "t" and its glottal stop "?" is "t", as the CMU dictionary writes both.
//! \throw oris::InvalidInput naming the string and the character that is not an en-us phoneme.
std::vector<std::string> espeak_to_arpabet(std::string_view phonemes);

//! Aligns 16 kHz mono samples to `text` (nullopt: phone recognition).
//! \throw oris::InvalidInput naming every word missing from the dictionary (and, with
//! letter_to_sound, without a pronunciation from it), for empty text, for audio shorter than
//! 0.1 s or silent; oris::IoError when the model cannot be loaded.
Alignment align_samples(const std::vector<std::int16_t>& samples,
                        const std::optional<std::string>& text,
                        const AlignOptions& options = {});

//! read_audio_16k then align_samples; messages name the file.
Alignment align_audio(const std::filesystem::path& audio,
                      const std::optional<std::string>& text,
                      const AlignOptions& options = {});

//! espeak-ng's letter-to-sound as an AlignOptions::letter_to_sound (oris align --g2p): a word's
//! espeak_phonemes (speech/synth.h) in ARPAbet (espeak_to_arpabet). \throw oris::InvalidInput
//! "--g2p: "<word>": ..." for a phoneme oris does not know.
std::function<std::vector<std::string>(const std::string& word)> espeak_letter_to_sound();

//! An alignment as a PhonemeTimeline (DECtalk codes, each phone mapped alone) covering the whole
//! audio: gaps and the end of the audio are silence, overlaps are cut.
PhonemeTimeline alignment_timeline(const Alignment& a);

//! Writes the ARPAbet phone timings atomically: .lab in HTK 100 ns units, .tsv in seconds.
//! \throw oris::InvalidInput for another extension; oris::IoError.
void write_alignment(const std::filesystem::path& path, const Alignment& a);

//! "phone-recognition" (no text) or "forced-alignment".
std::string_view alignment_mode(const Alignment& a);

}  // namespace oris::speech
