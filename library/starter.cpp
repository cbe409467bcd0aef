#include "library/starter.h"

#include "library/lip_checks.h"

#include <string>

#include "rig/measure.h"
#include "rig/vocab/errors.h"

namespace oris::library {
namespace {

// Speech recipe, fractions of hi, both sides equal (docs/model.md 8.3 columns).
struct SpeechRow {
    double jaw, oo, risorius, zygomatic, levator, depressor, triangularis;
};

constexpr SpeechRow kSil{0, 0, 0, 0, 0, 0, 0};
constexpr SpeechRow kBilabial{0, 0.2, 0, 0, 0, 0, 0};
// f v: docs/model.md's 0.1 jaw drops the lower lip ~3 mm below the teeth line on the MakeHuman head;
// no jaw, levator 0.3 (upper lip up to bare the teeth), a little risorius.
constexpr SpeechRow kLabiodental{0, 0, 0.1, 0, 0.3, 0, 0};
// w uw uh: docs/model.md's 0.1-0.2 jaw takes the lower lip back more than the OO pushes it forward
// (jaw 0.15 = -1.3 mm protrusion on both faces); 0.05 keeps the net protrusion positive.
constexpr SpeechRow kW{0.05, 1.0, 0, 0, 0, 0, 0};
constexpr SpeechRow kUw{0.05, 0.9, 0, 0, 0, 0, 0};
constexpr SpeechRow kUh{0.08, 0.8, 0, 0, 0, 0, 0};
constexpr SpeechRow kOw{0.4, 0.6, 0, 0, 0.1, 0.1, 0};
constexpr SpeechRow kAo{0.5, 0.4, 0, 0, 0.1, 0.1, 0};
constexpr SpeechRow kAa{0.9, 0, 0.1, 0, 0.2, 0.3, 0};
constexpr SpeechRow kAh{0.7, 0, 0.1, 0, 0.2, 0.3, 0};
constexpr SpeechRow kAyOnset{0.8, 0, 0.1, 0, 0.2, 0.3, 0};
constexpr SpeechRow kAe{0.5, 0, 0.4, 0.1, 0.2, 0.2, 0};
constexpr SpeechRow kEh{0.45, 0, 0.4, 0.1, 0.2, 0.2, 0};
constexpr SpeechRow kIh{0.4, 0, 0.4, 0.1, 0.2, 0.2, 0};
constexpr SpeechRow kIy{0.15, 0, 0.7, 0.2, 0.1, 0.1, 0};
// schwa (not in the docs/model.md table): a relaxed, half-open ah.
constexpr SpeechRow kAx{0.3, 0, 0.1, 0, 0.1, 0.1, 0};
constexpr SpeechRow kR{0.2, 0.5, 0, 0, 0.1, 0, 0};
constexpr SpeechRow kPostalveolar{0.15, 0.5, 0, 0, 0.2, 0.2, 0};
constexpr SpeechRow kSibilant{0.1, 0, 0.3, 0, 0.1, 0.1, 0};
constexpr SpeechRow kDental{0.2, 0, 0.1, 0, 0.1, 0.1, 0};
constexpr SpeechRow kAlveolar{0.25, 0, 0.1, 0, 0, 0.1, 0};
constexpr SpeechRow kVelar{0.3, 0, 0.1, 0, 0, 0.1, 0};

SpeechRow blend(const SpeechRow& a, const SpeechRow& b) {
    return {(a.jaw + b.jaw) / 2,
            (a.oo + b.oo) / 2,
            (a.risorius + b.risorius) / 2,
            (a.zygomatic + b.zygomatic) / 2,
            (a.levator + b.levator) / 2,
            (a.depressor + b.depressor) / 2,
            (a.triangularis + b.triangularis) / 2};
}

SpeechRow speech_row(std::string_view c) {
    if (c == "_") return kSil;
    if (c == "p" || c == "b" || c == "m") return kBilabial;
    if (c == "f" || c == "v") return kLabiodental;
    if (c == "w") return kW;
    if (c == "uw") return kUw;
    if (c == "uh" || c == "ur") return kUh;  // ur: onset posture (docs/model.md 8.1 note)
    if (c == "ow" || c == "or") return kOw;
    if (c == "oy" || c == "ao") return kAo;  // oy: onset ao
    if (c == "aa" || c == "ar") return kAa;
    if (c == "ah") return kAh;
    if (c == "ay" || c == "aw") return kAyOnset;
    if (c == "ae") return kAe;
    if (c == "eh" || c == "er" || c == "ey") return kEh;
    if (c == "ih" || c == "ir") return kIh;
    if (c == "iy" || c == "y" || c == "ix") return kIy;
    if (c == "yu") return blend(kIy, kUw);  // onset and offset blended: it must look rounded
    if (c == "ax") return kAx;
    if (c == "r" || c == "rx" || c == "rr") return kR;
    if (c == "sh" || c == "zh" || c == "ch" || c == "jh") return kPostalveolar;
    if (c == "s" || c == "z") return kSibilant;
    if (c == "th" || c == "dh" || c == "dz") return kDental;  // dz: d dentalised before th
    if (c == "t" || c == "d" || c == "n" || c == "ll" || c == "lx" || c == "dx" || c == "tx" ||
        c == "el" || c == "en")
        return kAlveolar;
    if (c == "k" || c == "g" || c == "nx" || c == "hx" || c == "q") return kVelar;
    ORIS_CHECK(false, "no starter recipe for DECtalk code " + std::string(c));
    return kSil;
}

void both(Recipe& r, int left_id, double v) {
    r[static_cast<std::size_t>(left_id)] = v;
    r[static_cast<std::size_t>(mirror_actuator(left_id))] = v;
}

int id_of(std::string_view name) {
    const auto id = find_actuator(name);
    ORIS_CHECK(id.has_value(), "unknown actuator " + std::string(name));
    return id->value;
}

}  // namespace

Recipe viseme_recipe(int code) {
    ORIS_CHECK(code >= 0 && code < kVisemeCount, "viseme code out of range");
    const SpeechRow s = speech_row(kVisemeCodes[static_cast<std::size_t>(code)]);
    Recipe r{};
    r[kJawId] = s.jaw;
    r[kOrbicularisOrisId] = s.oo;
    both(r, id_of("risorius_l"), s.risorius);
    both(r, id_of("zygomatic_major_l"), s.zygomatic);
    both(r, id_of("levator_labii_superioris_l"), s.levator);
    both(r, id_of("depressor_labii_l"), s.depressor);
    both(r, id_of("triangularis_l"), s.triangularis);
    return r;
}

Recipe emotion_recipe(int index) {
    ORIS_CHECK(index >= 0 && index < kEmotionCount, "emotion index out of range");
    const std::string_view e = kEmotionNames[static_cast<std::size_t>(index)];
    Recipe r{};
    // Tuned so that each passes its FACS sign check (library/facs_check.h) on every bundled
    // face; the eyelid and cheek channels of each emotion are library/eyes.h's.
    if (e == "happiness") {  // AU 12 (+ AU 6 by the cheek raiser)
        both(r, id_of("zygomatic_major_l"), 0.9);
        both(r, id_of("risorius_l"), 0.1);
        both(r, id_of("frontalis_inner_l"), 0.15);
        r[kJawId] = 0.1;
    } else if (e == "sadness") {  // AU 1 + 4 + 15 + 17, lips slightly apart
        both(r, id_of("frontalis_inner_l"), 0.8);
        both(r, id_of("corrugator_l"), 0.3);
        both(r, id_of("triangularis_l"), 1.0);
        both(r, id_of("mentalis_l"), 0.3);
        r[kJawId] = 0.04;
    } else if (e == "fear") {  // AU 1 + 2 + 4 + 20 + 26 (+ AU 5 by the lids)
        both(r, id_of("frontalis_inner_l"), 1.0);
        both(r, id_of("frontalis_outer_l"), 0.5);
        both(r, id_of("corrugator_l"), 0.4);
        both(r, id_of("risorius_l"), 0.7);
        both(r, id_of("depressor_labii_l"), 0.2);
        r[kJawId] = 0.3;
    } else if (e == "surprise") {  // AU 1 + 2 + 26 (+ AU 5B by the lids)
        both(r, id_of("frontalis_inner_l"), 0.7);
        both(r, id_of("frontalis_middle_l"), 0.7);
        both(r, id_of("frontalis_outer_l"), 0.7);
        r[kJawId] = 0.5;
    } else if (e == "anger") {  // AU 4 + 17 + 23 (+ AU 5 + 7 by the lids)
        both(r, id_of("corrugator_l"), 1.0);
        r[kOrbicularisOrisId] = 0.5;
        both(r, id_of("triangularis_l"), 0.2);
        both(r, id_of("mentalis_l"), 0.4);
    } else if (e == "contempt") {  // one side only (AU 14 stand-in), the subject's left
        r[static_cast<std::size_t>(id_of("zygomatic_major_l"))] = 0.4;
        r[static_cast<std::size_t>(id_of("risorius_l"))] = 0.3;
    }
    return r;
}

Activations recipe_contractions(const Recipe& recipe, const rig::Rig& rig) {
    Activations a;
    for (int i = 0; i < kActuatorCount; ++i)
        a[i] = recipe[static_cast<std::size_t>(i)] * rig.clamp(i)[1];
    return a;
}

Limits rig_limits(const rig::Rig& rig) {
    Limits l;
    for (int i = 0; i < kActuatorCount; ++i) l.range[static_cast<std::size_t>(i)] = rig.clamp(i);
    return l;
}

VisemeLibrary starter_library(const rig::Deformer& deformer) {
    const rig::Rig& rig = deformer.rig();
    VisemeLibrary lib;
    lib.rig_id = rig.id;
    lib.face_scale_mm = rig.face_scale_mm;
    std::vector<glm::dvec3> posed;
    const auto rest = rig::measure_lips(rig, deformer.rest(), deformer.rest());
    const double rest_gap = *rest[LipDim::Openness];
    // The recipes assume a face that rests with its lips together. A face modelled with them
    // apart closes by the jaw's closing range (rig.h, Jaw::clamp): /p b m/ take the jaw to where
    // the gap shuts, /f v/ as far as brings the lower lip to the upper teeth line.
    auto close_jaw = [&](Activations& a, LipRequirement req) {
        const double lo = rig.clamp(kJawId)[0];
        if (req == LipRequirement::Closed) {
            a[kJawId] = lo;
        } else if (req == LipRequirement::TeethTuck) {
            const double teeth = kUpperTeethShowFraction * rig.face_scale_mm;
            auto gap = [&](double c) {  // > 0: inner lower lip below the teeth line
                Activations t = a;
                t[kJawId] = c;
                deformer.pose(t, posed);
                const auto d = rig::measure_lips(rig, posed, deformer.rest());
                return *d[LipDim::LowerDrop] + rest_gap - teeth;
            };
            if (gap(a[kJawId]) <= 0) return;
            double hi = a[kJawId], low = lo;  // gap(hi) > 0
            if (gap(low) > 0) {
                a[kJawId] = low;
                return;
            }
            for (int it = 0; it < 50; ++it) {
                const double mid = 0.5 * (low + hi);
                (gap(mid) > 0 ? hi : low) = mid;
            }
            a[kJawId] = low;  // gap(low) <= 0: at (within 1e-15 of) the teeth line
        }
    };
    auto make = [&](const Recipe& recipe, LipRequirement req) {
        LibraryEntry e;
        e.contractions = recipe_contractions(recipe, rig);
        close_jaw(e.contractions, req);
        deformer.pose(e.contractions, posed);
        const auto m = rig::measure_lips_full(rig, posed, deformer.rest());
        e.target_mm = m.mm;
        e.target_normalised = m.normalised;
        Provenance p;
        p.source = "hand-authored";
        p.method = "recipe";
        p.samples = 0;
        e.provenance = p;
        return e;
    };
    for (int v = 0; v < kVisemeCount; ++v)
        lib.visemes[static_cast<std::size_t>(v)] = make(viseme_recipe(v), lip_requirement(v));
    for (int e = 0; e < kEmotionCount; ++e)
        lib.emotions[static_cast<std::size_t>(e)] = make(emotion_recipe(e), LipRequirement::None);
    return lib;
}

}  // namespace oris::library
