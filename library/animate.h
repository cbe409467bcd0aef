#pragma once
//! \file The expressive speech animator (docs/model.md 10, 11) as a chain of pure passes:
//!
//!   keys   = key_visemes(timeline, lib)            one key per timed phoneme, at its middle (long pauses two)
//!   speech = speech_trajectory(keys, times, opt)   interpolation | coarticulation | dynamics
//!   speech = enforce_closures(speech, keys, ...)   /p b m/ and /f v/ reach their targets
//!   frames = blend_emotion(speech, mood, ...)      w_V*m_V + w_E*(1 - kappa)*m_E, then clamped
//!
//! Contractions are in the actuators' own units (clamp ranges of the rig, docs/model.md 5).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "speech/transcript.h"
#include "library/eyes.h"
#include "library/viseme_library.h"
#include "rig/mouth_parts.h"
#include "rig/vocab/muscles.h"

namespace oris::library {

//! Per-actuator clamp ranges [lo, hi]; default [0, 1].
struct Limits {
    std::array<std::array<double, 2>, kActuatorCount> range;
    Limits() { range.fill({0.0, 1.0}); }
};

//! A timed emotion track: piecewise-linear weight per emotion between its keys, held before the
//! first and after the last; emotions without keys have weight 0.
struct EmotionKey {
    double time_s = 0;
    int emotion = 0;    //!< kEmotionNames index
    double weight = 0;  //!< expression intensity w_E, 0..1
};
struct EmotionTrack {
    std::vector<EmotionKey> keys;
    //! Weight of each emotion at time t.
    std::array<double, kEmotionCount> weights_at(double t) const;
};

//! "happiness:0.6" (weight defaults to 1 when ":w" is omitted) as a constant track.
//! \throw oris::InvalidInput naming the emotion or weight.
EmotionTrack parse_emotion(std::string_view spec);
//! Timed track file: lines `time_s emotion weight` ('#' comments), e.g. `0.5 happiness 0.8`.
//! \throw oris::IoError / oris::InvalidInput naming file and line.
EmotionTrack read_emotion_track(const std::filesystem::path& path);

enum class TransitionMode {
    Interpolate,   //!< the paper: interpolation between key targets (docs/model.md 11.1)
    Coarticulate,  //!< Cohen-Massaro dominance functions (docs/model.md 11.2)
    Dynamics,      //!< critically damped second-order muscle dynamics (docs/model.md 11.1)
};
enum class Interpolation { Linear, MonotoneCubic };

//! \throw oris::InvalidInput for other names.
TransitionMode parse_transition_mode(std::string_view name);  //!< interpolate|coarticulate|dynamics
Interpolation parse_interpolation(std::string_view name);     //!< linear|cubic

//! Cohen-Massaro dominance D = alpha * exp(-theta * |tau|) (c = 1), per viseme and actuator.
struct DominanceTable {
    std::array<std::array<double, kActuatorCount>, kVisemeCount> alpha;
    std::array<double, kVisemeCount> theta_anticipation_per_s;  //!< tau >= 0 (before the centre)
    std::array<double, kVisemeCount> theta_carryover_per_s;     //!< tau < 0 (after it)
};
//! docs/model.md 11.2 project start: theta 35 /s (0.035 /ms: D falls to 5% at ~86 ms); alpha 1 for
//! PP, FF and rounded codes on ids 1-11, 0.2 for hx, ax and tongue consonants, 0.6 for other
//! vowels and consonants, 0.5 for silence.
DominanceTable default_dominance();

struct AnimateOptions {
    double fps = 30.0;
    TransitionMode mode = TransitionMode::Interpolate;
    Interpolation interpolation = Interpolation::MonotoneCubic;
    double speech_weight = 1.0;  //!< w_V
    DominanceTable dominance = default_dominance();
    //! Dynamics: natural angular frequency of the critically damped muscle (rad/s), and how far
    //! ahead of a segment its target is switched on (muscles start moving before the sound).
    double dynamics_omega_per_s = 50.0;
    double dynamics_lead_s = 0.04;
    //! /p b m/ and /f v/ targets are enforced on their critical actuators within this fraction of
    //! the segment around its centre (cosine window, flat for half a frame period at the key).
    double closure_window_fraction = 1.0;
    Limits limits;
    //! Spontaneous blinks on both eyes (library/eyes.h), on by default (`--no-blinks` turns them off).
    bool blinks = true;
    BlinkOptions blink;
    //! \throw oris::InvalidInput naming the field (fps <= 0, a weight outside [0, 1], ...).
    void validate() const;
};

//! One key per timed phoneme at t_start + duration / 2 (keys closer than 1e-9 s to the previous
//! are dropped); a pause longer than 2 x detail::kPauseReachS has two rest keys instead, that far
//! inside either end (docs/model.md 11.1). hx takes the next vowel's target, q holds the previous key's.
struct Key {
    double time_s = 0;
    double start_s = 0, end_s = 0;
    int code = 0;
    Activations target;
};
std::vector<Key> key_visemes(const speech::PhonemeTimeline& timeline, const VisemeLibrary& lib);

//! Speech contractions (no emotion) at each time, by the chosen transition mode.
std::vector<Activations> speech_trajectory(const std::vector<Key>& keys,
                                           const std::vector<double>& times,
                                           const AnimateOptions& options);

//! The actuators a closure needs exactly: /f v/ jaw and depressor labii (docs/model.md 10 names the
//! jaw; the depressor labii also drops the lower lip off the teeth); /p b m/ also the upper-lip
//! raisers (levator labii superioris, LLSAN), since anger's upper lip otherwise parts the lips.
//! And the window weight of a /p b m f v/ key at time t: 1 at the key, 0 outside its window.
bool is_closure_code(int code);
std::vector<int> closure_actuators(int code);
//! The window is 1 within `plateau_s` of the key (half a frame period, so that some frame shows
//! the closure however short the segment), then falls as a cosine to 0 at
//! max(fraction * duration / 2, 2 * plateau_s).
double closure_window(const Key& key, double t, double fraction, double plateau_s);

//! Pulls the critical actuators to the closure targets within each closure window.
void enforce_closures(std::vector<Activations>& speech,
                      const std::vector<Key>& keys,
                      const std::vector<double>& times,
                      double fraction,
                      double plateau_s);

//! m = clamp(w_V * m_V + sum_e w_E,e * (1 - w_V * kappa) * m_E,e) per actuator (docs/model.md 10),
//! kappa = the closure window on the closure's critical actuators, so an emotion cannot open a
//! required closure.
std::vector<Activations> blend_emotion(const std::vector<Activations>& speech,
                                       const std::vector<Key>& keys,
                                       const std::vector<double>& times,
                                       const EmotionTrack& mood,
                                       const VisemeLibrary& lib,
                                       const AnimateOptions& options);

struct AnimationFrame {
    double time_s = 0;
    Activations contractions;
    //! The face's channels (rig/eyelids.h): the emotions' eyelid and cheek channels (mixed_eyes),
    //! with the blinks closing both lids over them: blink = e + closure * (1 - e); and the
    //! speech's lip tuck (speech_channel_track, library/tongue.h).
    rig::EyeActivations eyes{};
    //! The tongue's postures (rig/mouth_parts.h), keyed and interpolated with the lip tuck in one
    //! pass (speech_channel_track, library/tongue.h).
    rig::TongueActivations tongue{};
};

//! The eye channels at t: the mood's (mixed_eyes), with the blinks starting at `starts` closing
//! both lids over them (eye_track's step at one time).
rig::EyeActivations eyes_at(const EmotionTrack& mood,
                            const AnimateOptions& options,
                            const std::vector<double>& starts,
                            double t);

//! The eye channels at each time of `times`: the mood's, and blinks if options.blinks (their
//! starts by blink_starts over the clip, which lasts until the last time plus one frame).
std::vector<rig::EyeActivations> eye_track(const EmotionTrack& mood,
                                           const AnimateOptions& options,
                                           const std::vector<double>& times);

//! Frames at n / fps for n = 0 .. ceil(end * fps) - 1 (at least one frame).
std::vector<double> frame_times(double duration_s, double fps);

//! The whole chain at the given times. \throw oris::InvalidInput from options.validate().
std::vector<AnimationFrame> animate_at(const speech::PhonemeTimeline& timeline,
                                       const VisemeLibrary& lib,
                                       const EmotionTrack& mood,
                                       const AnimateOptions& options,
                                       const std::vector<double>& times);
//! At frame_times(timeline.end_s(), options.fps).
std::vector<AnimationFrame> animate(const speech::PhonemeTimeline& timeline,
                                    const VisemeLibrary& lib,
                                    const EmotionTrack& mood,
                                    const AnimateOptions& options);

}  // namespace oris::library
