#include "library/posture.h"

#include "library/tongue.h"

namespace oris::library {

//! A static posture (the paper's Figure 6): viseme `code` (or rest) blended with `mood` at one
//! instant, with the animator's closure protection and clamps.
Activations posture(const VisemeLibrary& lib,
                    const rig::Rig& rig,
                    int code,
                    const EmotionTrack& mood,
                    double speech_weight) {
    Key k;
    k.code = code;
    k.target = lib.visemes[static_cast<std::size_t>(code)].contractions;
    AnimateOptions o;
    o.speech_weight = speech_weight;
    o.limits = rig_limits(rig);
    o.validate();
    const std::vector<Key> keys{k};
    const std::vector<double> times{0.0};
    return blend_emotion({k.target}, keys, times, mood, lib, o)[0];
}

rig::EyeActivations posture_channels(int code, const EmotionTrack& mood, double speech_weight) {
    auto eyes = mixed_eyes(mood.weights_at(0.0));
    eyes[rig::kLipTuck] = rig::clamp_eye(rig::kLipTuck, speech_weight * lip_tuck(code));
    return eyes;
}

}  // namespace oris::library
