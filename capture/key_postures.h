#pragma once
//! \file Key postures: the extreme lip posture of each phone segment of a timed transcript,
//! pooled per phone into viseme targets (the targets.json that `oris fit` reads).
//!
//! targets.json: {"format": "oris-viseme-targets", "version": 1, "source": <video>,
//!   "phone_set": "arpabet", "face_scale_mm": <s in mm> | null,
//!   "targets": {"<phone>": {"mm": {<dims>}, "normalised": {<dims>}, "spread_mm": {<dims>},
//!                           "samples": n, "frames": [key frame indices]}, ...}}
//! Dimension objects are keyed by the names of rig/vocab/lip_dimensions.h; null = not observed.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "speech/labels.h"
#include "speech/phone_table.h"
#include "rig/vocab/lip_track.h"

namespace oris::capture {

//! Which frame of a segment is its key posture.
enum class KeyRule {
    MinOpenness,  //!< bilabials p b m (closure), labiodentals f v (lip on teeth)
    MaxOpenness,  //!< open vowels aa ae ah ao aw ay eh er
    MinWidth,     //!< rounded: w uw uh ow oy r sh zh ch jh
    MaxWidth,     //!< spread vowels iy ih ey y
    Middle,       //!< other consonants: the middle valid frame
};

//! The rule of a lip class (speech/phone_table.h).
KeyRule key_rule(speech::LipClass lip);
//! The rule for a lowercase ARPAbet phone (stress digits dropped): the rule of its DECtalk row's
//! lip class; Middle for a label that is not an ARPAbet phone.
KeyRule key_rule(const std::string& phone);

struct KeyPosture {
    speech::TimedLabel segment;
    std::optional<int> frame;  //!< index into the track's frames; empty when no valid frame lies in it
};

//! How far back into a preceding pause the key of a closure (MinOpenness: p b m f v) is looked
//! for. The closure of a stop after a pause is silent, so an aligner (and a word alignment such
//! as GRID's, cut into phones evenly) starts the segment at the release, when the lips are
//! already parting; the closure itself lies up to ~100 ms before it (on GRID's s1 clips the
//! tracked closure of utterance-initial "bin" is 2-3 frames before the word's start).
inline constexpr double kSilentClosureLeadS = 0.12;

//! One key frame per non-silence segment: among the valid frames whose time lies in
//! [start, end) (or the valid frame nearest the segment's middle when the segment is shorter
//! than a frame), the one the segment's rule picks. A closure segment that follows a pause ("sil")
//! or starts the transcript is searched from kSilentClosureLeadS before its start (not before the
//! pause's start).
std::vector<KeyPosture> key_postures(const LipTrack& track, const std::vector<speech::TimedLabel>& phones);

struct PhoneTarget {
    std::string phone;
    LipDimensions mean_mm, mean_normalised, spread_mm;  //!< spread: population standard deviation
    int samples = 0;
    std::vector<int> frames;
};

//! Pools key postures per phone (alphabetical order); segments without a key frame are left out.
std::vector<PhoneTarget> pool_targets(const LipTrack& track, const std::vector<KeyPosture>& keys);

//! Writes targets.json atomically. \throw oris::IoError when it cannot be written.
void write_targets(const std::filesystem::path& path, const LipTrack& track, const std::vector<PhoneTarget>& targets);

}  // namespace oris::capture
