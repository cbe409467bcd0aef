#include "library/lip_checks.h"

#include <algorithm>
#include <cstdio>

#include "library/viseme_library.h"
#include "speech/phone_table.h"
#include "rig/vocab/format.h"

namespace oris::library {

LipRequirement lip_requirement(int code) {
    using speech::LipClass;
    switch (speech::lip_class(code)) {
        case LipClass::Bilabial:
            return LipRequirement::Closed;
        case LipClass::Labiodental:
            return LipRequirement::TeethTuck;
        case LipClass::Protruded:
            return LipRequirement::RoundedProtruded;
        case LipClass::Rounded:
        case LipClass::RoundedClosing:
        case LipClass::RoundedOpen:
            return LipRequirement::Rounded;
        case LipClass::Open:
        case LipClass::OpenFront:
            return LipRequirement::Open;
        default:
            return LipRequirement::None;
    }
}

LipCheck check_lips(LipRequirement req,
                    const LipDimensions& mm,
                    const LipDimensions& rest_mm,
                    double s) {
    auto need = [&](LipDim d, const LipDimensions& x) -> std::optional<double> { return x[d]; };
    LipCheck out;
    switch (req) {
        case LipRequirement::None:
            out.pass = true;
            out.what = "no lip requirement";
            return out;
        case LipRequirement::Closed: {
            const auto h = need(LipDim::Openness, mm), h0 = need(LipDim::Openness, rest_mm);
            if (!h || !h0) break;
            out.pass = *h < kClosedOpennessMm;
            out.what = "openness " + fixed(*h, 2) + " mm < " + fixed(kClosedOpennessMm, 2) + " mm";
            return out;
        }
        case LipRequirement::TeethTuck: {
            const auto l = need(LipDim::LowerDrop, mm), h0 = need(LipDim::Openness, rest_mm),
                       u = need(LipDim::UpperRaise, mm);
            if (!l || !h0 || !u) break;
            // lower lip inner edge y66 = y66_rest - L; teeth line = y62_rest - t
            const double t = kUpperTeethShowFraction * s;
            const double gap = *l + *h0 - t;  // > 0: the lower lip is below the teeth line
            out.pass = gap <= 1e-9 && *u >= 0;
            out.what = "lower lip " + fixed(-gap, 2) + " mm above the teeth line (" + fixed(t, 2) +
                       " mm below the resting upper lip), upper lip raise " + fixed(*u, 2) + " mm";
            return out;
        }
        case LipRequirement::Rounded:
        case LipRequirement::RoundedProtruded: {
            const auto w = need(LipDim::Width, mm), w0 = need(LipDim::Width, rest_mm);
            const auto pr = need(
                req == LipRequirement::Rounded ? LipDim::ProtrusionUpper : LipDim::Protrusion, mm);
            if (!w || !w0 || !pr) break;
            const double narrowing = *w0 - *w;
            out.pass = narrowing >= kRoundedNarrowingFraction * s && *pr > 0;
            out.what = "width " + fixed(narrowing, 2) + " mm narrower (need " +
                       fixed(kRoundedNarrowingFraction * s, 2) + "), " +
                       (req == LipRequirement::Rounded ? "upper-lip protrusion " : "protrusion ") +
                       fixed(*pr, 2) + " mm (need > 0)";
            return out;
        }
        case LipRequirement::Open: {
            const auto h = need(LipDim::Openness, mm), h0 = need(LipDim::Openness, rest_mm);
            if (!h || !h0) break;
            out.pass = *h - *h0 >= kOpenVowelFraction * s;
            out.what = "openness " + fixed(*h - *h0, 2) + " mm above rest (need " +
                       fixed(kOpenVowelFraction * s, 2) + ")";
            return out;
        }
    }
    out.pass = false;
    out.what = "lip dimension missing";
    return out;
}

}  // namespace oris::library
