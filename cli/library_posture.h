#pragma once
// A static posture from a viseme library (the paper's Figure 6), shared by `oris library pose`
// and `oris pose --library`.

#include <string>

#include "library/animate.h"
#include "library/viseme_library.h"
#include "rig/rig.h"

namespace oris::cli {

//! Viseme `code` (0 = rest) blended with `mood` at one instant, with the animator's closure
//! protection and the rig's clamps.
Activations posture(const library::VisemeLibrary& lib,
                    const rig::Rig& rig,
                    int code,
                    const library::EmotionTrack& mood,
                    double speech_weight);

//! A DECtalk code ("" = rest). \throw oris::InvalidInput naming the option.
int parse_viseme(const std::string& code);

}  // namespace oris::cli
