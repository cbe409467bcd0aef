#pragma once
//! \file Animate to video: one function behind `oris animate`, `oris say` and `oris sync`. A
//! phoneme timeline (+ emotion) goes through the viseme library to per-frame contractions
//! (library/animate.h); each frame is posed, its lips measured, and rendered into an H.264 MP4
//! (audio muxed), written as meshes, as a curves CSV and as a lip-trajectory plot, as requested.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "library/animate.h"
#include "library/morph_targets.h"
#include "produce/curves_formats.h"
#include "library/viseme_library.h"
#include "render/render.h"
#include "rig/mouth_parts.h"
#include "rig/rig_io.h"
#include "rig/vocab/lip_dimensions.h"
#include "speech/transcript.h"

namespace oris::produce {

//! The audio an MP4 carries: a file FFmpeg reads, or mono 16-bit PCM (synthesised speech), which
//! goes to the encoder as a temporary WAV beside the MP4 (`<name>.say.tmp.wav`), removed afterwards.
struct AudioTrack {
    std::filesystem::path file;
    std::vector<std::int16_t> samples;
    int sample_rate = 0;
};

struct VideoRequest {
    std::filesystem::path path;  //!< MP4 to write (H.264), replaced atomically
    int width = 640, height = 480;
    render::View view = render::View::Front;
    std::optional<AudioTrack> audio;
    //! Teeth, gums, tongue and eyes drawn in every frame (the tongue as library::animate keys it).
    std::optional<rig::MouthParts> parts;
};

//! The per-frame curves CSV: `time_s`, then the contractions (`oris animate`: the muscles, the
//! eyelid and cheek channels blink_l ... cheek_raise_r, the tongue postures tongue_tip_up ...
//! tongue_low) or not (`oris say`, `oris sync`), then the lip dimensions `<dimension>_mm` (empty
//! where a dimension is missing).
enum class CurveColumns { LipDimensions, ContractionsAndLipDimensions };

//! What to write; empty paths are not written.
struct AnimateOutputs {
    std::optional<VideoRequest> video;
    std::filesystem::path curves;
    CurveColumns curve_columns = CurveColumns::ContractionsAndLipDimensions;  //!< format oris
    CurvesFormat curves_format = CurvesFormat::Oris;  //!< produce/curves_formats.h
    std::vector<library::MorphEntry> arkit_shapes;    //!< format arkit: the shapes fitted to

    std::filesystem::path meshes;  //!< folder: frame_00000.obj, frame_00001.obj, ...
    std::filesystem::path plot;    //!< PNG of width and openness over time with the phonemes
    std::string plot_title;
    //! glTF binary: the face with `glb_targets` (at weight 0), one target per muscle, per eyelid
    //! and cheek channel and per tongue posture (library::channel_entries) and the jaw joint, and
    //! one animation driving the muscle weights (contraction / clamp maximum), the channels'
    //! (their contractions: blinks, the emotions' lids and cheeks, the tongue track) and the jaw
    //! joint's rotation at every frame; `audio` is written beside it as <name>.wav and named in
    //! asset.extras.audio.
    std::filesystem::path glb;
    std::vector<library::MorphEntry> glb_targets;
    std::optional<rig::MouthParts> glb_parts;  //!< drawn in the glb too (gltf::GlbRequest::parts)
    std::string glb_mesh_extras_json;  //!< gltf::GlbRequest::mesh_extras_json
    std::optional<AudioTrack> audio;
};

struct AnimateReport {
    std::size_t frames = 0;
    //! Per-frame lip dimensions of the posed face (mm).
    std::vector<LipDimensions> lips;
    //! The files and folders written, in the order video, meshes, curves, plot, glb, its audio.
    std::vector<std::string> written;
    //! The largest lip openness at the middle of a /p b m/ phone (none when the timeline has
    //! none, or its openness is not measured).
    std::optional<double> max_bilabial_openness_mm;
};

//! Animates `timeline` on `face` with `lib` and `mood` (options.limits are the rig's clamps) and
//! writes the requested outputs. Each file is written atomically: on failure no temporary file
//! is left and an existing output keeps its content.
//! \throw oris::InvalidInput / oris::IoError naming the option or file.
AnimateReport animate_to_video(const speech::PhonemeTimeline& timeline,
                               const library::VisemeLibrary& lib,
                               const rig::RiggedFace& face,
                               const library::EmotionTrack& mood,
                               library::AnimateOptions options,
                               const AnimateOutputs& outputs);

//! The .wav written beside a .glb animation: `speech.glb` -> `speech.wav`.
std::filesystem::path glb_audio_path(const std::filesystem::path& glb);

//! Writes the curves CSV of `frames` (their contractions, channels and tongue postures) with
//! their lip dimensions `lips` (one per frame), atomically.
void write_curves(const std::filesystem::path& path,
                  const std::vector<library::AnimationFrame>& frames,
                  const std::vector<LipDimensions>& lips,
                  CurveColumns columns);

//! The library at `path`, or when `path` is empty the hand-authored starter library of `face`.
library::VisemeLibrary library_or_starter(const std::filesystem::path& path,
                                          const rig::RiggedFace& face);

}  // namespace oris::produce
