#pragma once
//! \file The viseme library: 56 visemes (DECtalk phoneme codes 0-55, docs/model.md 8.1, silence
//! included) and six emotions, each an entry of named muscle contractions for one rig, optionally
//! with its target lip dimensions and where it came from.
//!
//! File format (JSON, versioned): {"format": "oris-viseme-library", "version": 1,
//!   "rig": {"id": ..., "face_scale_mm": ...},
//!   "visemes": {"_": {...}, "iy": {...}, ... all 56 codes},
//!   "emotions": {"sadness": {...}, "fear", "contempt", "surprise", "happiness", "anger"}}
//! Entry: {"contractions": {"jaw": 0.3, "orbicularis_oris": 0.5, ...}   (absent = 0)
//!         "targets": {"mm": {"width": ..., ...}, "normalised": {...}}   (optional; dims as in
//!                    rig/vocab/lip_dimensions.h, null = not observed)
//!         "provenance": {"source": "clip.mpg", "frames": [..], "samples": n,
//!                        "spread_mm": {...}, "fit_residual_mm": x, "method": "...",
//!                        "clips": [clip of each frame]}  (optional; clips only when pooled)}
//! Optional "build" (a corpus build, `oris build`): {"clips": [{"clip", "talker", "timings",
//!   "frames", "valid", "segments", "key_postures", "status"}], "coverage": [{"code", "observed",
//!   "labels", "method", "residual_mm", "outliers"}]}.

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/vocab/lip_dimensions.h"
#include "rig/vocab/muscles.h"
#include "speech/phonemes.h"

namespace oris::library {

inline constexpr int kLibraryFormatVersion = 1;
// The visemes are the DECtalk phoneme codes of the phone table (speech/phonemes.h).
using speech::kVisemeCount;
inline constexpr int kEmotionCount = 6;
using speech::kVisemeCodes;
using speech::viseme_index;
inline constexpr std::array<std::string_view, kEmotionCount> kEmotionNames = {
    "sadness", "fear", "contempt", "surprise", "happiness", "anger"};

struct Provenance {
    std::string source;                //!< clip (or "hand-authored", "refit of X")
    std::vector<int> frames;           //!< key frames the entry was measured on
    int samples = 0;                   //!< how many segments were pooled
    LipDimensions spread_mm;           //!< standard deviation per dimension over the samples
    std::optional<double> fit_residual_mm;
    std::string method;                //!< e.g. "fit", "refit", "recipe docs/model.md 8.3"
    std::vector<std::string> clips;    //!< pooled entries: the clip of each frame (else empty)
};

struct LibraryEntry {
    Activations contractions;                 //!< all 26 actuators; visemes use ids 0-11
    std::optional<LipDimensions> target_mm;   //!< lip dimensions this entry should produce
    std::optional<LipDimensions> target_normalised;
    std::optional<Provenance> provenance;
};

//! One clip of a corpus build and what became of it.
struct BuildClip {
    std::string clip;
    std::string talker;   //!< "" = not known
    std::string timings;  //!< where its phone timings came from (or "" when it was not used)
    int frames = 0, valid = 0, segments = 0, key_postures = 0;
    std::string status;   //!< "used", or the warning that left it out
};

//! One viseme of the coverage table.
struct CoverageRow {
    std::string code;
    int observed = 0;                  //!< key postures pooled for it
    std::vector<std::string> labels;   //!< the phone labels pooled into it
    std::string method;                //!< the entry's provenance method (observed, filled, rest)
    std::optional<double> residual_mm; //!< worst fit residual
    int outliers = 0;
};

//! How `oris build` made a library: its clips and the coverage table.
struct BuildRecord {
    std::vector<BuildClip> clips;
    std::vector<CoverageRow> coverage;  //!< in DECtalk code order
};

struct VisemeLibrary {
    int version = kLibraryFormatVersion;
    std::string rig_id;
    double face_scale_mm = 0;
    std::array<LibraryEntry, kVisemeCount> visemes{};
    std::array<LibraryEntry, kEmotionCount> emotions{};
    std::optional<BuildRecord> build;
};

//! Index of an emotion name or -1.
int emotion_index(std::string_view name);

//! Reads and checks a library: unknown muscles, missing visemes or emotions, bad values (NaN,
//! negative (the jaw: below -1, its closing range), beyond 10) are reported with the entry name.
//! \throw oris::IoError (unreadable, bad JSON) / oris::InvalidInput (`lib.json: visemes.aa.contractions.jaww: unknown muscle`)
VisemeLibrary read_library(const std::filesystem::path& path);

//! Writes atomically. \throw oris::InvalidInput for a non-finite value; oris::IoError.
void write_library(const std::filesystem::path& path, const VisemeLibrary& lib);

//! Parses library JSON text; `name` (a file name) prefixes every error message.
//! \throw oris::IoError (bad JSON) / oris::InvalidInput, as read_library.
VisemeLibrary parse_library(std::string_view text, const std::string& name);

//! The library as JSON text, exactly what write_library writes.
//! \throw oris::InvalidInput for a non-finite or out-of-range value, naming the entry.
std::string library_to_json(const VisemeLibrary& lib);

}  // namespace oris::library
