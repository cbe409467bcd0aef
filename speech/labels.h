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

#include "speech/pronouncing_dictionary.h"

namespace oris::speech {

//! One timed label, seconds.
struct TimedLabel {
    double start_s = 0, end_s = 0;
    std::string label;
};

//! Units of a GRID .align file: 1/1000 of a 25 fps video frame.
inline constexpr double kAlignTicksPerSecond = 25000.0;

//! Reads a transcript, one `start end label` a line (spaces or tabs; blank lines and lines
//! starting with # skipped). `.align` files are in kAlignTicksPerSecond units, anything else in
//! seconds. Labels are lowercased. \throw oris::IoError when the file cannot be read;
//! oris::InvalidInput naming file and line for a malformed line, end < start, or times that go
//! backwards.
std::vector<TimedLabel> read_timed_labels(const std::filesystem::path& path);

//! True for the silence labels of GRID, TIMIT and Sphinx alignments: sil, sp, pau, h#, #.
bool is_silence(const std::string& label);

//! The 39 ARPAbet phones of the CMU dictionary (and of pocketsphinx's US-English model),
//! lowercase, without stress.
inline constexpr std::array<std::string_view, 39> kArpabetPhones = {
    "aa", "ae", "ah", "ao", "aw", "ay", "b",  "ch", "d", "dh", "eh", "er", "ey",
    "f",  "g",  "hh", "ih", "iy", "jh", "k",  "l",  "m", "n",  "ng", "ow", "oy",
    "p",  "r",  "s",  "sh", "t",  "th", "uh", "uw", "v", "w",  "y",  "z",  "zh"};

//! True for an ARPAbet phone, optionally with a stress digit (aa1, p, ng).
bool is_arpabet(const std::string& label);

//! Lowercase ARPAbet without the stress digit ("AH0" -> "ah").
std::string plain_phone(const std::string& phone);

//! Expands words into phones: each word's interval is shared equally among its phones (the
//! dictionary gives no timing within a word); silences stay, labelled "sil".
//! \throw oris::InvalidInput naming the word (and its time) when it is not in the dictionary.
std::vector<TimedLabel> expand_to_phones(const std::vector<TimedLabel>& words, const PronouncingDictionary& dict);

//! Phones as they are: checks each is ARPAbet or silence, drops stress digits, silence -> "sil".
//! \throw oris::InvalidInput naming the label that is not a phone.
std::vector<TimedLabel> phones_as_given(const std::vector<TimedLabel>& labels);

}  // namespace oris::speech
