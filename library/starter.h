#pragma once
//! \file The hand-authored starter library (docs/model.md 7.3 emotion recipes, 8.3 viseme recipes):
//! contractions given as fractions of each muscle's clamp maximum, equal on both sides unless a
//! recipe says otherwise, with the lip dimensions each entry produces on the rig stored as its
//! targets (provenance method "recipe").

#include <string_view>

#include "library/animate.h"
#include "library/viseme_library.h"
#include "rig/deform.h"
#include "rig/rig.h"

namespace oris::library {

//! A recipe: fraction of hi per actuator (all 26; pairs already expanded to both sides).
using Recipe = std::array<double, kActuatorCount>;

//! The viseme recipe of a DECtalk code (0..55), docs/model.md 8.3 as tuned for the bundled rigs
//! (the tuning is listed in library/README.md). \pre 0 <= code < kVisemeCount
Recipe viseme_recipe(int code);
//! The emotion recipe of an emotion index (kEmotionNames order), docs/model.md 7.3. Contempt is
//! one-sided, on the subject's left. \pre 0 <= index < kEmotionCount
Recipe emotion_recipe(int index);

//! Contractions of a recipe on a rig: fraction * clamp max of each actuator.
Activations recipe_contractions(const Recipe& recipe, const rig::Rig& rig);

//! The clamp ranges of a rig's actuators, for the animator's final clamp.
Limits rig_limits(const rig::Rig& rig);

//! The starter library of a rig: every viseme and emotion from its recipe, with target lip
//! dimensions (mm and normalised) measured by posing the rig; provenance source "hand-authored",
//! method "recipe".
//! \pre deformer was built for `rig`.
VisemeLibrary starter_library(const rig::Deformer& deformer);

}  // namespace oris::library
