#pragma once
//! \file The tongue's postures and the lower-lip tuck per phoneme and over time. The four tongue
//! actuators (rig/mouth_parts.h) and the tuck are driven like the muscles: each viseme has a
//! target, the animator's keys interpolate them (monotone cubic between key centres), and their
//! contractions are written beside the muscles' (`tongue_*` and `lip_tuck` columns).

#include <vector>

#include "library/animate.h"
#include "rig/mouth_parts.h"
#include "speech/transcript.h"

namespace oris::library {

//! The tongue target of a DECtalk code: tip up for /l t d n/ and the alveolar stops and flaps
//! (and half way for /s z/ and the postalveolars), between the teeth for /th dh/, back raised for
//! /k g ng/, low for the open vowels, at rest otherwise. \pre 0 <= code < kVisemeCount
rig::TongueActivations tongue_posture(int code);

//! The lower-lip tuck (rig/eyelids.h kLipTuck, docs/model.md 6.8) of a DECtalk code: 1 for the
//! labiodentals /f v/, whose lower lip is drawn against the upper incisors, 0 otherwise.
//! \pre 0 <= code < kVisemeCount
double lip_tuck(int code);

//! The tongue's contractions and the lip tuck at each time of `times` for a timed phoneme
//! sequence: one key per phoneme at its middle (as the muscles' keys), interpolated, each channel
//! clamped to [0, 1]. The one definition of both tracks: library::animate's frames
//! (AnimationFrame::tongue, the tuck in AnimationFrame::eyes) and the stream's channels
//! (library/stream.h) are made by it.
struct SpeechChannels {
    rig::TongueActivations tongue{};
    double lip_tuck = 0;
};
std::vector<SpeechChannels> speech_channel_track(const speech::PhonemeTimeline& timeline,
                                                 const std::vector<double>& times);

}  // namespace oris::library
