#pragma once
//! \file Text-to-speech for `oris say` (front end): libespeak-ng synthesis that keeps the audio
//! samples and espeak's own word and phoneme events with their audio positions.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "speech/transcript.h"

namespace oris::speech {

struct SpeechOptions {
    std::string voice = "en-us";  //!< espeak-ng voice name
    int rate_wpm = 175;           //!< speaking rate, words per minute (espeak accepts 80-450)
};

//! One espeak phoneme event: the espeak-ng mnemonic and its start in the audio.
struct SynthPhone {
    double start_s = 0;
    std::string name;  //!< espeak-ng mnemonic as in `espeak-ng -x` ("aI", "t#"); "_" for pauses
};

//! One espeak word event: the word's characters in the input text and its start in the audio.
struct SynthWord {
    double start_s = 0;
    std::string text;                 //!< the word as written in the input
    std::vector<std::size_t> phones;  //!< indices into Synthesis::phones that belong to the word
};

struct Synthesis {
    int sample_rate = 0;                //!< Hz (22050 for espeak-ng's voices)
    std::vector<std::int16_t> samples;  //!< mono 16-bit PCM
    std::vector<SynthPhone> phones;     //!< in time order
    std::vector<SynthWord> words;       //!< in time order
    double duration_s() const {
        return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
    }
};

//! Synthesises UTF-8 `text`. Not thread-safe (libespeak-ng is a process-wide singleton, set up
//! on first use and shut down at exit).
//! \throw oris::InvalidInput for empty text, an unknown voice or a rate out of range;
//!        oris::IoError when espeak-ng cannot be initialised (its data missing).
Synthesis synthesise(const std::string& text, const SpeechOptions& options = {});

//! espeak-ng's own pronunciation of `text` (its dictionary, else its letter-to-sound rules) as
//! phoneme mnemonics, as `espeak-ng -x` prints them ("k'wIk"); clauses are joined by spaces.
//! Not thread-safe (see synthesise). Used by `oris align --g2p` through
//! espeak_to_arpabet.
//! \throw oris::InvalidInput for an unknown voice; oris::IoError when espeak-ng cannot start.
std::string espeak_phonemes(const std::string& text, const std::string& voice = "en-us");

//! The phoneme timeline of a synthesis: each phone lasts until the next one starts, the last
//! until the end of the audio (so timeline.end_s() == duration_s()); espeak names mapped to
//! DECtalk with map_phone(PhoneSet::Espeak), pauses and unknown marks to silence.
PhonemeTimeline synthesis_timeline(const Synthesis& synthesis);

//! Writes the samples as a 16-bit mono RIFF WAV, atomically. \throw oris::IoError
void write_wav(const std::filesystem::path& path,
               const std::vector<std::int16_t>& samples,
               int sample_rate);

}  // namespace oris::speech
