#include "library/morph_targets.h"

#include <algorithm>
#include <cctype>

#include "library/eyes.h"
#include "library/posture.h"
#include "library/starter.h"
#include "library/tongue.h"
#include "rig/vocab/errors.h"

namespace oris::library {

int arkit_index(std::string_view name) {
    auto same = [&](std::string_view a) {
        if (a.size() != name.size()) return false;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(name[i])))
                return false;
        return true;
    };
    for (int i = 0; i < kArkitShapeCount; ++i)
        if (same(kArkitNames[static_cast<std::size_t>(i)])) return i;
    return -1;
}

NameSet parse_name_set(std::string_view name) {
    if (name == "dectalk") return NameSet::Dectalk;
    if (name == "oculus") return NameSet::Oculus;
    if (name == "arkit") return NameSet::Arkit;
    if (name == "all") return NameSet::All;
    throw InvalidInput("--names: '" + std::string(name) + "': expected dectalk, oculus, arkit or all");
}

std::vector<MorphEntry> dectalk_entries(const VisemeLibrary& lib, const rig::Rig& rig) {
    std::vector<MorphEntry> out;
    for (int code = 0; code < kVisemeCount; ++code) {
        rig::EyeActivations eyes{};
        eyes[rig::kLipTuck] = lip_tuck(code);
        out.push_back({std::string(kVisemeCodes[static_cast<std::size_t>(code)]),
                       posture(lib, rig, code, EmotionTrack{}, 1.0), eyes, tongue_posture(code)});
    }
    for (int e = 0; e < kEmotionCount; ++e) {
        EmotionTrack mood;
        mood.keys.push_back({0.0, e, 1.0});
        out.push_back({std::string(kEmotionNames[static_cast<std::size_t>(e)]), posture(lib, rig, 0, mood, 1.0),
                       emotion_eyes(e), {}});
    }
    return out;
}

std::vector<MorphEntry> oculus_entries(const VisemeLibrary& lib, const rig::Rig& rig) {
    std::vector<MorphEntry> out;
    const Limits limits = rig_limits(rig);
    for (int m = 0; m < speech::kMetaVisemeCount; ++m) {
        Activations sum;
        rig::EyeActivations eyes{};  // the lip tuck, the mean over the class like the muscles
        int n = 0;
        for (int code = 0; code < kVisemeCount; ++code) {
            if (speech::meta_viseme(code) != m) continue;
            const auto& c = lib.visemes[static_cast<std::size_t>(code)].contractions;
            for (int i = 0; i < kActuatorCount; ++i) sum[i] += c[i];
            eyes[rig::kLipTuck] += lip_tuck(code);
            ++n;
        }
        for (int i = 0; i < kActuatorCount; ++i) {
            const auto& r = limits.range[static_cast<std::size_t>(i)];
            sum[i] = n > 0 ? std::clamp(sum[i] / n, r[0], r[1]) : 0.0;
        }
        eyes[rig::kLipTuck] = n > 0 ? eyes[rig::kLipTuck] / n : 0.0;
        out.push_back({std::string(kOculusTargetNames[static_cast<std::size_t>(m)]), sum, eyes, {}});
    }
    return out;
}

std::vector<MorphEntry> named_entries(NameSet set, const VisemeLibrary& lib, const rig::Rig& rig) {
    if (set == NameSet::Arkit) throw InvalidInput("--names arkit: the ARKit shapes are fitted to scans, not taken from a library");
    std::vector<MorphEntry> out;
    if (set == NameSet::Dectalk || set == NameSet::All) out = dectalk_entries(lib, rig);
    if (set == NameSet::Oculus || set == NameSet::All)
        for (auto& e : oculus_entries(lib, rig)) out.push_back(std::move(e));
    return out;
}

std::vector<MorphEntry> muscle_entries(const rig::Rig& rig) {
    std::vector<MorphEntry> out;
    for (int id = 0; id < kActuatorCount; ++id) {
        MorphEntry e{std::string(kActuatorNames[static_cast<std::size_t>(id)]), {}, {}, {}};
        e.contractions[id] = rig.clamp(id)[1];
        out.push_back(e);
    }
    return out;
}

std::vector<MorphEntry> channel_entries() {
    std::vector<MorphEntry> out;
    for (int k = 0; k < rig::kEyeActuatorCount; ++k) {
        MorphEntry e{std::string(rig::kEyeActuatorNames[static_cast<std::size_t>(k)]), {}, {}, {}};
        e.eyes[static_cast<std::size_t>(k)] = 1.0;  // the top of kBlinkRange, kCheekRaiseRange, kLipTuckRange
        out.push_back(e);
    }
    for (int k = 0; k < rig::kTongueActuatorCount; ++k) {
        MorphEntry e{std::string(rig::kTongueActuatorNames[static_cast<std::size_t>(k)]), {}, {}, {}};
        e.tongue[static_cast<std::size_t>(k)] = 1.0;
        out.push_back(e);
    }
    return out;
}

}  // namespace oris::library
