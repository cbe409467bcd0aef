#pragma once
//! \file The named morph targets of a face, the one place their names live: the DECtalk viseme
//! codes and emotions of a library, the 15 Oculus/Meta visemes in the names avatar pipelines use
//! (`viseme_sil` ... `viseme_U`), the 52 ARKit blendshape names in Live Link Face's column order,
//! and one target per muscle. Each target is a set of contractions; `oris export` poses it exactly
//! (gltf/glb.h), and anything that names morph weights (the curves formats, a streaming animator)
//! takes the names from here.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "library/viseme_library.h"
#include "rig/eyelids.h"
#include "rig/mouth_parts.h"
#include "rig/rig.h"
#include "rig/vocab/muscles.h"
#include "speech/phonemes.h"

namespace oris::library {

//! A named morph target: the contractions it poses, with the eyelid and cheek channels
//! (rig/eyelids.h) and the tongue postures (rig/mouth_parts.h) it sets.
struct MorphEntry {
    std::string name;
    Activations contractions;
    rig::EyeActivations eyes{};
    rig::TongueActivations tongue{};
};

//! The Oculus (OVRLipSync) viseme blendshape names, in speech::kMetaVisemeNames order.
inline constexpr std::array<std::string_view, speech::kMetaVisemeCount> kOculusTargetNames = {
    "viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD", "viseme_kk", "viseme_CH", "viseme_SS",
    "viseme_nn",  "viseme_RR", "viseme_aa", "viseme_E",  "viseme_I",  "viseme_O",  "viseme_U"};

//! The 52 ARKit blendshape names (ARFaceAnchor.BlendShapeLocation, lower camel case as in glTF
//! avatars and the ICT FaceKit), in the column order of Live Link Face's CSV.
inline constexpr int kArkitShapeCount = 52;
inline constexpr std::array<std::string_view, kArkitShapeCount> kArkitNames = {
    "eyeBlinkLeft",     "eyeLookDownLeft",   "eyeLookInLeft",     "eyeLookOutLeft",    "eyeLookUpLeft",
    "eyeSquintLeft",    "eyeWideLeft",       "eyeBlinkRight",     "eyeLookDownRight",  "eyeLookInRight",
    "eyeLookOutRight",  "eyeLookUpRight",    "eyeSquintRight",    "eyeWideRight",      "jawForward",
    "jawRight",         "jawLeft",           "jawOpen",           "mouthClose",        "mouthFunnel",
    "mouthPucker",      "mouthRight",        "mouthLeft",         "mouthSmileLeft",    "mouthSmileRight",
    "mouthFrownLeft",   "mouthFrownRight",   "mouthDimpleLeft",   "mouthDimpleRight",  "mouthStretchLeft",
    "mouthStretchRight", "mouthRollLower",   "mouthRollUpper",    "mouthShrugLower",   "mouthShrugUpper",
    "mouthPressLeft",   "mouthPressRight",   "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft",     "browDownRight",     "browInnerUp",       "browOuterUpLeft",
    "browOuterUpRight", "cheekPuff",         "cheekSquintLeft",   "cheekSquintRight",  "noseSneerLeft",
    "noseSneerRight",   "tongueOut"};

//! Index of an ARKit name (case-insensitive: Live Link Face capitalises the first letter) or -1.
int arkit_index(std::string_view name);

//! Which named targets `oris export` writes.
enum class NameSet { Dectalk, Oculus, Arkit, All };
//! \throw oris::InvalidInput for a name other than dectalk, oculus, arkit, all.
NameSet parse_name_set(std::string_view name);

//! The 56 visemes (named by DECtalk code) and the six emotions, each what
//! `oris pose --library --viseme CODE` (or `--emotion NAME`) poses: library::posture at speech
//! weight 1 with the viseme's tongue posture (library/tongue.h), emotions at weight 1 over the
//! rest viseme with their eyelid and cheek channels (library/eyes.h).
std::vector<MorphEntry> dectalk_entries(const VisemeLibrary& lib, const rig::Rig& rig);

//! The 15 Oculus visemes: each the mean of the contractions of the library visemes of that class
//! (speech::meta_viseme; hx and q, context-dependent, belong to none), clamped by the rig.
std::vector<MorphEntry> oculus_entries(const VisemeLibrary& lib, const rig::Rig& rig);

//! The library's entries of a name set: dectalk, oculus, or for all both (the ARKit shapes of
//! arkit and all are fitted to scans by author/arkit.h and added by the caller, not made from a
//! library): \throw oris::InvalidInput for NameSet::Arkit.
std::vector<MorphEntry> named_entries(NameSet set, const VisemeLibrary& lib, const rig::Rig& rig);

//! One target per actuator at full contraction (its clamp maximum), named as in the rig file.
std::vector<MorphEntry> muscle_entries(const rig::Rig& rig);

//! One target per eyelid and cheek channel (rig::kEyeActuatorNames: blink_l, blink_r,
//! cheek_raise_l, cheek_raise_r) and per tongue posture (rig::kTongueActuatorNames), each at its
//! range's maximum (1), in that order: exported beside the muscles like them.
std::vector<MorphEntry> channel_entries();
//! Where channel_entries() puts eye channel k and tongue posture k.
inline constexpr std::size_t channel_entry_of_eye(int k) { return static_cast<std::size_t>(k); }
inline constexpr std::size_t channel_entry_of_tongue(int k) {
    return static_cast<std::size_t>(rig::kEyeActuatorCount + k);
}

}  // namespace oris::library
