#pragma once
//! \file Timed labels of capture transcripts (GRID .align word files, plain `start end label`
//! TSV), ARPAbet phone names, and the expansion from words to ARPAbet phones with the CMU
//! pronouncing dictionary.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "speech/phone_table.h"
#include "speech/phonemes.h"
#include "speech/pronouncing_dictionary.h"

namespace oris::speech {

//! One timed label, seconds.
struct TimedLabel {
    double start_s = 0, end_s = 0;
    std::string label;
};

//! Units of a GRID .align file: 1/1000 of a 25 fps video frame.
inline constexpr double kAlignTicksPerSecond = 25000.0;

//! The labels of a transcript (any format read_transcript reads, speech/transcript.h), lower
//! case. \throw oris::IoError when the file cannot be read; oris::InvalidInput naming file and line
//! for a malformed line, end < start, overlapping labels, or a transcript without labels.
std::vector<TimedLabel> read_timed_labels(const std::filesystem::path& path);

//! True for an ARPAbet phone, optionally with a stress digit (aa1, p, ng).
bool is_arpabet(const std::string& label);

//! Lowercase ARPAbet without the stress digit ("AH0" -> "ah").
std::string plain_phone(const std::string& phone);

//! The one word-to-phone timing policy (docs/model.md 8.2): a word's phones share its interval
//! (the dictionary gives no timing within a word), a vowel taking kVowelShare times a consonant's
//! share. Both `oris capture --transcript` (ARPAbet segments, expand_to_phones) and `oris animate`
//! (DECtalk phones, expand_words in speech/transcript.h, each phone merged from several ARPAbet
//! phones spanning their union) cut words with it, so their phone boundaries coincide.
inline constexpr double kVowelShare = 1.5;

//! The boundaries of a word's ARPAbet phones (with or without stress digits) under the timing
//! policy: phones.size() + 1 times from start_s to end_s (both exact).
std::vector<double> phone_boundaries(double start_s, double end_s, const std::vector<std::string>& phones);

//! Expands words into phones with the timing policy (phone_boundaries); silences stay, labelled
//! "sil".
//! \throw oris::InvalidInput naming the word (and its time) when it is not in the dictionary.
std::vector<TimedLabel> expand_to_phones(const std::vector<TimedLabel>& words, const PronouncingDictionary& dict);

//! Phones as they are: checks each is ARPAbet or silence, drops stress digits, silence -> "sil".
//! \throw oris::InvalidInput naming the label that is not a phone.
std::vector<TimedLabel> phones_as_given(const std::vector<TimedLabel>& labels);

//! What a transcript's labels are: Auto decides (words when the file holds words, as GRID .align
//! does, or when a label is neither an ARPAbet phone nor silence).
enum class LabelKind { Auto, Words, Phones };

//! The ARPAbet phone segments of a transcript, for key postures (`oris capture --transcript`):
//! read as read_timed_labels does, words expanded with the dictionary at `dictionary` (read only
//! for words), phones as given. \throw as read_timed_labels, expand_to_phones, phones_as_given.
std::vector<TimedLabel> read_phone_segments(const std::filesystem::path& path,
                                            LabelKind kind,
                                            const std::filesystem::path& dictionary);

}  // namespace oris::speech
