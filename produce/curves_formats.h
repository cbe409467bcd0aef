#pragma once
//! \file Curves for other tools (`--curves-format`): the animation's per-frame weights in the
//! layouts other lip-sync tools write, so what reads theirs reads ours.
//!
//! - oris: time_s, the contractions and lip dimensions (produce/animate_to_video.h write_curves);
//! - oculus: time_s, then one weight column per Oculus viseme (library::kOculusTargetNames), the
//!   weights of the two keys around each frame cross-fading linearly between the key times (the
//!   animator's keys, library::key_visemes: one per phone at its middle, two in a long pause), summing to 1 as
//!   OVRLipSync's viseme frame does;
//! - arkit: Live Link Face's CSV (Timecode, BlendShapeCount, the 52 blendshapes capitalised, then
//!   the head and eye rotations, here 0), the weights the non-negative least-squares fit of each
//!   frame's contractions to the ARKit shapes' contractions;
//! - rhubarb: Rhubarb Lip Sync's mouth cues (.json, or .tsv by extension): shapes A-F, G, H and X
//!   (speech::rhubarb_shape), cue times on Rhubarb's centisecond grid, repeated shapes merged into
//!   one cue, X for silence and after the last sound.

#include <array>
#include <filesystem>
#include <string_view>
#include <vector>

#include "library/animate.h"
#include "library/morph_targets.h"
#include "speech/transcript.h"

namespace oris::produce {

enum class CurvesFormat { Oris, Oculus, Arkit, Rhubarb };
//! \throw oris::InvalidInput for a name other than oris, oculus, arkit, rhubarb.
CurvesFormat parse_curves_format(std::string_view name);

using OculusWeights = std::array<double, speech::kMetaVisemeCount>;
//! The Oculus viseme weights at each time (see the file comment).
std::vector<OculusWeights> oculus_weights(const speech::PhonemeTimeline& timeline,
                                          const library::VisemeLibrary& lib,
                                          const std::vector<double>& times);
void write_oculus_curves(const std::filesystem::path& path,
                         const std::vector<double>& times,
                         const std::vector<OculusWeights>& weights);

//! Non-negative weights w (at most 1) minimising |sum_k w_k shapes_k - target|^2 over the
//! actuators, by projected coordinate descent to convergence.
std::vector<double> fit_weights(const Activations& target, const std::vector<library::MorphEntry>& shapes);

//! Live Link Face CSV. `shapes` are the ARKit targets available (names of library::kArkitNames);
//! the columns of the others are 0. Timecode HH:MM:SS:FF.mmm at `fps`.
void write_arkit_curves(const std::filesystem::path& path,
                        const std::vector<library::AnimationFrame>& frames,
                        const std::vector<library::MorphEntry>& shapes,
                        double fps);

//! Rhubarb mouth cues of a timeline (labels are the shapes, codes rhubarb_shape_code's).
speech::PhonemeTimeline rhubarb_cues(const speech::PhonemeTimeline& timeline);
//! Writes rhubarb_cues as Rhubarb JSON (.json) or TSV (other extensions), atomically.
void write_rhubarb_cues(const std::filesystem::path& path, const speech::PhonemeTimeline& timeline);

}  // namespace oris::produce
