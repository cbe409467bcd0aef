#pragma once
//! \file A viseme library from a corpus of clips (`oris build`): the map (per clip: capture the
//! lips, phone timings, key postures -> one clip's targets), the reduce (fit/viseme_pool.h) and
//! the end (author/build.h: fit the twelve speech functions and the jaw, fill the codes no clip
//! covers, record the coverage). Deterministic: the same clips give the same library for any
//! number of jobs (results are gathered in input order and pooled by sorted observations).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "author/build.h"
#include "author/manifest.h"
#include "author/report_html.h"
#include "capture/capture.h"
#include "capture/key_postures.h"
#include "fit/viseme_pool.h"
#include "fit/viseme_targets.h"
#include "library/viseme_library.h"
#include "rig/rig_io.h"
#include "rig/vocab/lip_track.h"
#include "speech/align.h"

namespace oris::author {

//! The sentence a GRID file name spells ("swwp2s", "s1_bbas3a.mpg", "id2_vcd_swwp2s.mpg": its
//! last 6 letters before the extension): command, colour, preposition, letter, digit, adverb
//! ("set white with p two soon"); nullopt when the name does not follow GRID's grammar.
std::optional<std::string> grid_sentence(const std::filesystem::path& clip);

//! The talker a file name names ("s1_bbas3a.mpg" -> "s1"); "" when it names none.
std::string talker_from_name(const std::filesystem::path& clip);

//! Seconds spent per stage (summed over the clips for the map's stages).
struct StageTimes {
    double capture_s = 0, timings_s = 0, key_postures_s = 0, pool_s = 0, fit_s = 0, total_s = 0;
};

struct CorpusOptions {
    capture::CaptureOptions capture;
    speech::AlignOptions align;
    std::filesystem::path dictionary = speech::kDefaultDictionaryPath;  //!< for word transcripts
    bool recognise = true;  //!< phone recognition for a clip with no transcript, text or GRID name
    int jobs = 1;           //!< clips mapped in parallel (each job loads its own tracker)
    BuildOptions build;     //!< tolerance, the starter (base) and filling
    fit::PoolOptions pool;
};

//! The map's result for one clip.
struct ClipResult {
    ClipSpec spec;
    library::BuildClip record;                //!< status "used" or the warning
    std::optional<fit::VisemeTargets> targets;  //!< empty when the clip could not be used
    std::optional<LipTrack> track;            //!< kept for reports (mouth crops)
    std::vector<speech::TimedLabel> phones;   //!< the phone timings used
    std::vector<capture::KeyPosture> keys;
    StageTimes times;
    std::vector<std::string> notes;           //!< said about a used clip (e.g. low-confidence alignment)
};

//! One clip: capture, phone timings (its transcript; its text, or its GRID sentence, aligned
//! on its audio; phone recognition), key postures, its targets (with every observation).
//! \throw oris::Error (IoError, InvalidInput) naming the clip when it cannot be used.
ClipResult map_clip(capture::Capturer& capturer, const ClipSpec& spec, const CorpusOptions& options);

//! The targets of one clip from its track and key postures: every key posture an observation
//! (normalised by the clip's own neutral and face scale), pooled like any pool.
fit::VisemeTargets clip_targets(const LipTrack& track,
                                const std::vector<capture::KeyPosture>& keys,
                                const std::string& talker,
                                const fit::PoolOptions& options = {});

struct CorpusBuild {
    std::vector<ClipResult> clips;  //!< in input order
    fit::VisemeTargets pooled;
    BuildReport report;             //!< report.library carries the build record
    StageTimes times;               //!< map stages summed over clips; total = wall time
};

//! The whole build. Clips that cannot be used are warned about in their record and left out;
//! \throw oris::InvalidInput when no clip is usable.
CorpusBuild build_from_clips(const rig::RiggedFace& face,
                             const std::vector<ClipSpec>& clips,
                             const CorpusOptions& options);

//! Per observed viseme, up to `per_entry` of the video key frames it was pooled from (spread over
//! its observations), as mouth crops of `size` pixels, captioned "clip@frame": for the
//! validation report (validation_report_html).
std::map<std::string, EntryFrames> video_key_frames(const CorpusBuild& build, int per_entry, int size);

//! The coverage table of a built library (also kept in its build record).
std::vector<library::CoverageRow> coverage_table(const BuildReport& report, const fit::VisemeTargets& pooled);

}  // namespace oris::author
