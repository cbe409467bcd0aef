#pragma once
//! \file The transcript formats behind speech/transcript.h (internal to oris::speech): one file
//! per format, each a reader from text to timed labels (RawTranscript) and a writer from a
//! timeline to text, listed once in the registry (kTranscriptFormats, registry.cpp).

#include <array>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "speech/labels.h"
#include "speech/transcript.h"

namespace oris::speech::formats {

//! A timed label as read, before phone mapping.
struct Raw {
    double start = 0, end = 0;
    std::string label;
    int line = 0;       //!< source line, 0 if none
    std::string field;  //!< JSON field path, for messages
};

struct RawTranscript {
    std::vector<Raw> phones;                //!< a phones tier, or the only tier
    std::optional<std::vector<Raw>> words;  //!< a words tier, when the format has one
    bool only_tier_is_words = false;        //!< the single tier holds words (GRID)
    bool shapes = false;                    //!< labels are Rhubarb mouth shapes
    std::optional<PhoneSet> declared_set;   //!< a `# phones: X` line
    std::optional<double> end;              //!< the file's own end time (TextGrid xmax, MFA end)
};

//! One format: its names, the extensions that select it, how to read and write it.
struct FormatCodec {
    TranscriptFormat format;
    std::string_view name;  //!< the name parse_transcript_format takes first ("lab")
    std::array<std::string_view, 2> aliases;     //!< other names it takes ("" = none)
    std::array<std::string_view, 2> extensions;  //!< lower case, with the dot ("" = none)
    RawTranscript (*read)(const std::string& text, const std::string& name);
    std::string (*write)(const PhonemeTimeline& timeline);
};

//! Every format, in TranscriptFormat order.
std::span<const FormatCodec> transcript_formats();
const FormatCodec& codec(TranscriptFormat format);

// ---- helpers shared by the formats -----------------------------------------------------------

//! "name:line", or "name" when line is 0.
std::string where(const std::string& name, int line);
//! "name: field" for JSON labels, else where(name, line).
std::string raw_where(const std::string& name, const Raw& r);
//! A finite number. \throw oris::InvalidInput "<at>: <what>: expected a number, got '<tok>'".
double parse_number(const std::string& tok, const std::string& at, const char* what);
std::vector<std::string> split_ws(const std::string& line);
//! Calls fn(line, number) for every line of `text` (numbers from 1, a trailing '\r' removed):
//! the text form of for_each_line (rig/vocab/text.h), which read_transcript reads files with.
void for_each_text_line(const std::string& text,
                        const std::function<void(const std::string&, int)>& fn);
//! The label a writer gives a code: its DECtalk name, "sil" for silence.
std::string code_label(int code);

//! `start end label` lines (HTK .lab, GRID .align, plain TSV): times in units of unit_s; '#'
//! lines are comments (`# phones: X` declares the phone set); with allow_header a first line
//! whose first field is not a number is a header.
RawTranscript read_columns(const std::string& text,
                           const std::string& name,
                           double unit_s,
                           bool allow_header);
//! `start end label` lines with integer times in 1/per_s units (HTK, GRID).
std::string write_tick_columns(std::span<const TimedLabel> labels, double per_s);
std::vector<TimedLabel> code_labels(const PhonemeTimeline& timeline);

RawTranscript read_htk_lab(const std::string& text, const std::string& name);
std::string write_htk_lab(const PhonemeTimeline& timeline);
std::string write_htk_lab(std::span<const TimedLabel> labels);
RawTranscript read_grid_align(const std::string& text, const std::string& name);
std::string write_grid_align(const PhonemeTimeline& timeline);
RawTranscript read_tsv(const std::string& text, const std::string& name);
std::string write_tsv(const PhonemeTimeline& timeline);
RawTranscript read_rhubarb_tsv(const std::string& text, const std::string& name);
std::string write_rhubarb_tsv(const PhonemeTimeline& timeline);
//! Rhubarb JSON and MFA JSON are told apart by their content ("mouthCues" or "tiers").
RawTranscript read_json(const std::string& text, const std::string& name);
//! The mouthCues of Rhubarb JSON (j has them).
RawTranscript read_rhubarb_cues(const nlohmann::json& j, const std::string& name);
double json_number(const nlohmann::json& j, const std::string& at);
std::string json_string(const nlohmann::json& j, const std::string& at);
std::string write_rhubarb_json(const PhonemeTimeline& timeline);
std::string write_mfa_json(const PhonemeTimeline& timeline);
RawTranscript read_textgrid(const std::string& text, const std::string& name);
std::string write_textgrid(const PhonemeTimeline& timeline);
std::string write_textgrid_short(const PhonemeTimeline& timeline);

}  // namespace oris::speech::formats
