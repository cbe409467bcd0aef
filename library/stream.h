#pragma once
//! \file The streaming animator: the animator of library/animate.h driven by events as they
//! arrive (docs/model.md 10, 11). Push timed phones (DECtalk codes, closed or still open), emotion
//! keys, or weight frames of a morph table; pull the contractions, the morph weights or the posed
//! vertices at any time t.
//!
//! Exactness: a pull at t <= final_until() equals the whole-transcript animator (animate_at over
//! timeline() and mood()) within 1e-9 (in the dynamics mode at the frame times n / fps, the steps
//! the whole-transcript animator integrates on); later pulls use what has arrived (the last key
//! held). final_until() trails the events by a latency that depends on the mode (README "Live
//! animation"): every pass reads only the keys near t, and the streaming animator keeps exactly
//! the state each needs (monotone-cubic tangents as they become final, the muscle dynamics on the
//! frame grid). An emotion key ramps from that emotion's previous key, so a pull between the two
//! made before the second arrived held the first: send a key at the ramp's start.
//!
//! One thread at a time: pulls are not const (they advance the dynamics), nothing is shared.

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "library/animate.h"
#include "library/morph_names.h"
#include "library/viseme_library.h"
#include "rig/eyelids.h"
#include "rig/mouth_parts.h"
#include "rig/deform.h"
#include "speech/transcript.h"

namespace oris::library {

class StreamAnimator {
public:
    //! \throw oris::InvalidInput from options.validate().
    StreamAnimator(VisemeLibrary lib, AnimateOptions options);
    ~StreamAnimator();
    StreamAnimator(StreamAnimator&&) noexcept;
    StreamAnimator& operator=(StreamAnimator&&) noexcept;

    //! A phone, DECtalk code, from start_s to end_s. Phones come in time order: start_s at or
    //! after the previous phone's end (a gap longer than speech::kGapFillS becomes silence, as
    //! transcripts do on reading); an open phone ends at start_s.
    //! \throw oris::InvalidInput naming the times (overlap, end < start, NaN, after finish()).
    void push_phone(double start_s, double end_s, int code);
    //! A phone whose end is not known yet: it ends where the next phone starts, or at finish().
    void push_phone(double start_s, int code);
    //! An emotion key: weight w_E (0..1) of emotion (kEmotionNames index) at t.
    //! \throw oris::InvalidInput for a bad emotion, weight or time.
    void push_emotion(double t, int emotion, double weight);
    //! A weight frame: `weights` of table.names at t (an OVRLipSync-style lip-sync frame); the
    //! speech is linear between frames. A stream takes phones or weight frames, not both.
    //! \throw oris::InvalidInput for a size mismatch, a weight outside [0, 1], time order, mixing.
    void push_weights(double t, const MorphTable& table, std::span<const double> weights);
    //! No phone will start before t (a heartbeat through silence lets final_until() advance).
    void advance_to(double t);
    //! The end of the stream: an open phone ends at end_s (default: its start); every pull is
    //! then final. \throw oris::InvalidInput when end_s is before the open phone's start.
    void finish(std::optional<double> end_s = std::nullopt);
    bool finished() const;

    //! Pulls at t <= final_until() are final (see the file comment); -infinity before any,
    //! +infinity after finish().
    double final_until() const;
    //! The latest time any event has reached (phone ends and starts, advance_to).
    double horizon() const;

    //! Muscle contractions at t (clamped to options.limits).
    Activations contractions(double t);
    //! The library entries the frame at t is blended from (docs/model.md 10): the speech keys'
    //! weights under the transition mode (interpolation: the two keys around t, linearly;
    //! coarticulation: the normalised dominance on the orbicularis oris; dynamics: the muscle
    //! dynamics applied to the keys' entries), pulled to a closure's entry within its window,
    //! times w_V; each emotion w_E * (1 - w_V * kappa).
    EntryWeights entry_weights(double t);
    //! entry_weights(t) on the names of `table` (out resized).
    void morph_weights(double t, const MorphTable& table, std::vector<double>& out);
    //! Posed vertices at t. \pre deformer is of the rig the library was made for.
    void pose(double t, const rig::Deformer& deformer, std::vector<glm::dvec3>& out);

    //! The channels that are not muscles at t, what `oris animate` writes beside the contractions
    //! (rig/eyelids.h, rig/mouth_parts.h): the eyelid and cheek channels of the mood with the
    //! blinks (options.blinks; eye_track's timing, the same seed the same blinks), the lip tuck
    //! and the tongue postures of the phones (speech_channel_track over the phones near t, equal
    //! to the whole-transcript animation's at t <= channels_final_until() within 1e-9).
    //! A stream of weight frames has no phones: its tuck and tongue are the frame's viseme weights
    //! times each viseme's (lip_tuck, tongue_posture), clamped.
    struct Channels {
        rig::EyeActivations face{};
        rig::TongueActivations tongue{};
    };
    Channels channels(double t);
    //! Pulls of channels(t) at t <= this are final: final_until(), and once three phone middles
    //! after t have arrived (the tongue and tuck tracks are monotone cubic in every mode, so in the
    //! linear and dynamics modes they can trail the muscles).
    double channels_final_until() const;

    //! What the whole-transcript animator would be given: the phones so far (closed, gaps
    //! filled) and the emotion track.
    const speech::PhonemeTimeline& timeline() const;
    const EmotionTrack& mood() const;
    const AnimateOptions& options() const;
    const VisemeLibrary& library() const;

private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace oris::library
