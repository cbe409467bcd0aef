#pragma once
//! \file A static posture from a viseme library (the paper's Figure 6), shared by `oris library
//! pose` and `oris pose --library`.

#include "library/animate.h"
#include "library/eyes.h"
#include "library/viseme_library.h"
#include "library/starter.h"
#include "rig/rig.h"

namespace oris::library {

//! Viseme `code` (0 = rest) blended with `mood` at one instant, with the animator's closure
//! protection and the rig's clamps.
Activations posture(const VisemeLibrary& lib,
                    const rig::Rig& rig,
                    int code,
                    const EmotionTrack& mood,
                    double speech_weight);

//! The face's channels (rig/eyelids.h) of the same posture: the mood's eyelid and cheek channels
//! (mixed_eyes at t = 0) and the viseme's lip tuck (lip_tuck, library/tongue.h) times
//! speech_weight, clamped to its range.
rig::EyeActivations posture_channels(int code, const EmotionTrack& mood, double speech_weight);

}  // namespace oris::library
