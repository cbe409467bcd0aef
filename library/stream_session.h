#pragma once
//! \file `oris stream`'s protocol over the streaming animator: JSON lines of events in, one JSON
//! line of morph weights per frame out, so any language can drive a face through a pipe.
//!
//! Events, one JSON object a line, in time order ("t" never decreases; blank lines skipped):
//!   {"t": 0.42, "phone": "AA"}                 a phone (ARPAbet, else a DECtalk code); it lasts
//!   {"t": 0.42, "phone": "AA", "end": 0.5}     until the next phone, or "end" / "duration" s
//!   {"t": 0.42, "viseme": "viseme_PP"}         an Oculus viseme (or "PP", or a DECtalk code), as
//!                                              the phone standing for it (oculus_phone)
//!   {"t": 0.6, "emotion": "happiness", "weight": 0.5}
//!   {"t": 0.6, "weights": {"viseme_aa": 0.7, "viseme_PP": 0.2}}   a weight frame of the output
//!                                              table's names (absent names 0)
//!   {"t": 3.2, "end": true}                    the end (otherwise the end of the input)
//! Frames: {"t": 0.0333333333, "weights": {"viseme_sil": 0.12, ...}, "channels": {"blink_l": 0,
//! ..., "lip_tuck": 0, "tongue_tip_up": 0, ...}} (and "contractions" with the option; "channels"
//! unless turned off), at n / fps, each written once final (or, with a look-ahead L, once the events have
//! reached t + L), the rest at the end.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "library/morph_names.h"
#include "library/stream.h"
#include "speech/phonemes.h"

namespace oris::library {

struct StreamSessionOptions {
    MorphTable names = oculus_morphs();      //!< output weights' names (and input weight frames')
    std::optional<double> look_ahead_s;      //!< emit frame t once events reach t + this
    bool contractions = false;               //!< also write the contractions by actuator name
    //! write the channels that are not muscles (StreamAnimator::channels): eyelids, cheeks, lip
    //! tuck and tongue postures, by their morph-target names
    bool channels = true;
    speech::PhoneSet phone_set = speech::PhoneSet::Arpabet;  //!< phones' set (DECtalk codes always)
};

struct StreamSummary {
    long long events = 0, frames = 0;
    double end_s = 0;
    //! how far the events were ahead of each frame when it was written (horizon - t), seconds
    double mean_latency_s = 0, max_latency_s = 0;
    //! frames written before they were final (a look-ahead), and their largest weight change
    //! once every event had arrived
    long long provisional_frames = 0;
    double max_provisional_error = 0;
};

//! The DECtalk code standing for an Oculus viseme (index in speech::kMetaVisemeNames): the code
//! of the same name where there is one (PP -> p, aa -> aa, ih -> ih, RR -> r ...), else E -> eh,
//! oh -> ow, ou -> uw, sil -> _.
int oculus_phone(int meta_viseme);

class StreamSession {
public:
    using Emit = std::function<void(const std::string&)>;
    StreamSession(VisemeLibrary lib, AnimateOptions options, StreamSessionOptions session);

    //! One input line; writes the frames it finalises through `emit`.
    //! \throw oris::InvalidInput "<source>:<number>: <what>" for a bad event.
    void line(std::string_view text, int number, const std::string& source, const Emit& emit);
    //! End of input: writes the remaining frames.
    void end(const Emit& emit);
    StreamSummary summary() const { return summary_; }

private:
    void emit_ready(double until, const Emit& emit);
    std::string frame_line(double t);
    StreamAnimator animator_;
    StreamSessionOptions session_;
    double fps_;
    long long next_frame_ = 0;
    double last_t_ = 0;
    bool ended_ = false;
    double latency_sum_ = 0;
    StreamSummary summary_;
    std::vector<double> weights_;
    std::vector<std::pair<double, std::vector<double>>> provisional_;  // (t, weights written)
};

}  // namespace oris::library
