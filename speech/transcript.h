#pragma once
//! \file Timed phoneme transcripts: one PhonemeTimeline read from HTK/HTS .lab, Praat TextGrid
//! (long and short text forms), Montreal Forced Aligner JSON, Rhubarb Lip Sync TSV and JSON,
//! GRID .align and a plain `start end phoneme` TSV; word-level transcripts are expanded with a
//! CMU pronouncing dictionary, each word's time shared out over its phones.
//!
//! Times are seconds. Every phone carries its DECtalk code (kVisemeCodes index).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "speech/labels.h"
#include "speech/phonemes.h"
#include "speech/pronouncing_dictionary.h"

namespace oris::speech {

struct TimedPhone {
    double start_s = 0;
    double end_s = 0;   //!< >= start_s
    int code = 0;       //!< DECtalk code, 0 = silence
    std::string label;  //!< the label as read (a phone, or for Rhubarb a mouth shape)
};

//! Gaps between phones shorter than this are rounding, not silence (reading and streaming alike).
inline constexpr double kGapFillS = 1e-6;

//! Phones in time order, not overlapping; gaps are filled with silence (code 0) on reading.
struct PhonemeTimeline {
    std::vector<TimedPhone> phones;
    double end_s() const { return phones.empty() ? 0.0 : phones.back().end_s; }
};

enum class TranscriptFormat {
    HtkLab,         //!< `start end label` in 100 ns units (.lab)
    TextGrid,       //!< Praat TextGrid, long text form (reads the short form too)
    TextGridShort,  //!< Praat TextGrid, short text form (writing)
    MfaJson,     //!< Montreal Forced Aligner JSON: {"tiers": {"words"|"phones": {"entries": [[s, e,
                 //!< l]]}}}
    RhubarbTsv,  //!< Rhubarb Lip Sync TSV: `start<TAB>shape`, a cue lasting until the next
    RhubarbJson,  //!< Rhubarb Lip Sync JSON: {"mouthCues": [{"start", "end", "value"}]}
    GridAlign,    //!< GRID corpus .align: `start end word` in 1/25000 s
    Tsv,          //!< plain `start end phoneme`, seconds, whitespace separated, '#' comments
};

//! Format from a file name: .lab, .TextGrid, .json (MFA, or Rhubarb when it has "mouthCues":
//! decided on reading), .align, .tsv/.txt; `rhubarb.tsv` style names are not guessed (pass it).
//! \throw oris::InvalidInput for an unknown extension.
TranscriptFormat format_from_path(const std::filesystem::path& path);
//! "lab", "textgrid", "textgrid-short", "mfa", "rhubarb-tsv", "rhubarb-json", "align", "tsv".
//! \throw oris::InvalidInput otherwise.
TranscriptFormat parse_transcript_format(std::string_view name);

enum class TranscriptLevel { Auto, Phones, Words };

struct TranscriptOptions {
    std::optional<TranscriptFormat> format;  //!< default: from the file name
    std::optional<PhoneSet> phone_set;       //!< default: the first of Arpabet, Timit, Espeak,
                                             //!< Dectalk that knows every label
    TranscriptLevel level = TranscriptLevel::Auto;  //!< Auto: words when a label is not a phone
                                                    //!< (TextGrid/MFA: the phones tier if any)
    //! Needed for word-level input; default: the Debian pocketsphinx-en-us CMU dictionary.
    const PronouncingDictionary* dictionary = nullptr;
};

//! Reads a transcript. \throw oris::IoError (unreadable) / oris::InvalidInput naming the file and
//! line (`a.lab:3: end 1200000 before start 1500000`), or for JSON the field.
PhonemeTimeline read_transcript(const std::filesystem::path& path,
                                const TranscriptOptions& options = {});

//! The labels of a transcript as written, before any phone mapping: the phones tier (or the only
//! tier), or the words tier when there is no other; `words` says the file holds words (GRID
//! .align, a TextGrid or MFA file with only a words tier). Read by the same format readers as
//! read_transcript, with the same checks of the times. \throw as read_transcript; oris::InvalidInput
//! for Rhubarb mouth shapes, which are not phones.
struct TranscriptLabels {
    std::vector<TimedLabel> labels;
    bool words = false;
};
TranscriptLabels read_transcript_labels(const std::filesystem::path& path,
                                        std::optional<TranscriptFormat> format = {});

//! Parses transcript text; `name` prefixes error messages.
PhonemeTimeline parse_transcript(const std::string& text,
                                 const std::string& name,
                                 TranscriptFormat format,
                                 const TranscriptOptions& options = {});

//! Writes a timeline atomically; labels are DECtalk codes (Rhubarb formats: mouth shapes), so
//! read them back with phone_set = Dectalk (the TSV carries a `# phones: dectalk` line that
//! selects it). \throw oris::InvalidInput for non-finite times; oris::IoError.
void write_transcript(const std::filesystem::path& path,
                      const PhonemeTimeline& timeline,
                      TranscriptFormat format);
std::string format_transcript(const PhonemeTimeline& timeline, TranscriptFormat format);

//! Rhubarb's mouth shape (A-H, X) for a DECtalk code, and the DECtalk code standing for a shape.
char rhubarb_shape(int code);
std::optional<int> rhubarb_shape_code(std::string_view shape);

//! Builds a timeline from timed words with the timing policy (phone_boundaries, speech/labels.h):
//! the word's ARPAbet phones share its interval, vowels weighted kVowelShare; a DECtalk phone
//! merged from several ARPAbet phones (IH R -> ir, Y UW -> yu) spans the union of theirs. Pause
//! words give silence. \throw oris::InvalidInput naming the word for one the dictionary does not
//! have.
struct TimedWord {
    double start_s = 0, end_s = 0;
    std::string word;
    int line = 0;  //!< source line for messages, 0 if none
};
PhonemeTimeline expand_words(const std::vector<TimedWord>& words,
                             const PronouncingDictionary& dict,
                             const std::string& name);

}  // namespace oris::speech
