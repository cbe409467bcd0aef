#include "capture/key_postures.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"

namespace oris::capture {
namespace {

double value(const LipFrame& f, LipDim d) { return f.mm[d].value_or(0.0); }

}  // namespace

KeyRule key_rule(speech::LipClass lip) {
    using speech::LipClass;
    switch (lip) {
        case LipClass::Bilabial:
        case LipClass::Labiodental:
            return KeyRule::MinOpenness;
        case LipClass::Open:
        case LipClass::OpenFront:
        case LipClass::OpenRColoured:
        case LipClass::MidFront:
        case LipClass::RColoured:
        case LipClass::RoundedOpen:
            return KeyRule::MaxOpenness;
        case LipClass::Protruded:
        case LipClass::Rounded:
        case LipClass::RoundedClosing:
        case LipClass::RoundedCompound:
        case LipClass::Pursed:
            return KeyRule::MinWidth;
        case LipClass::Spread:
        case LipClass::SpreadMid:
            return KeyRule::MaxWidth;
        case LipClass::Silence:
        case LipClass::Schwa:
        case LipClass::Lateral:
        case LipClass::Tongue:
            return KeyRule::Middle;
    }
    return KeyRule::Middle;
}

KeyRule key_rule(const std::string& p) {
    const auto code = speech::arpabet_code(p);
    return code ? key_rule(speech::lip_class(*code)) : KeyRule::Middle;
}

std::vector<KeyPosture> key_postures(const LipTrack& track, const std::vector<speech::TimedLabel>& phones) {
    std::vector<KeyPosture> out;
    for (std::size_t i = 0; i < phones.size(); ++i) {
        const auto& seg = phones[i];
        if (seg.label == "sil") continue;
        KeyPosture k{seg, std::nullopt};
        const KeyRule rule = key_rule(seg.label);
        // A closure after a pause is made before its sound starts (the closure is silent, so an
        // aligner puts the segment's start at the release): look back into the pause for it.
        double from = seg.start_s;
        if (rule == KeyRule::MinOpenness && (i == 0 || phones[i - 1].label == "sil"))
            from = std::max(i == 0 ? 0.0 : phones[i - 1].start_s, seg.start_s - kSilentClosureLeadS);
        std::vector<int> inside;
        for (const auto& f : track.frames)
            if (f.valid && f.time_s >= from && f.time_s < seg.end_s) inside.push_back(f.index);
        if (inside.empty()) {  // shorter than a frame: the valid frame nearest its middle
            const double mid = 0.5 * (seg.start_s + seg.end_s);
            const double frame_s = track.fps > 0 ? 1.0 / track.fps : 0.04;
            for (const auto& f : track.frames)
                if (f.valid && std::abs(f.time_s - mid) <= 0.5 * frame_s + 1e-9) inside.push_back(f.index);
        }
        if (!inside.empty()) {
            const auto& fr = track.frames;
            auto by = [&](LipDim d, bool smallest) {
                return *std::min_element(inside.begin(), inside.end(), [&](int a, int b) {
                    const double va = value(fr[static_cast<std::size_t>(a)], d), vb = value(fr[static_cast<std::size_t>(b)], d);
                    return smallest ? va < vb : va > vb;
                });
            };
            switch (rule) {
                case KeyRule::MinOpenness: k.frame = by(LipDim::Openness, true); break;
                case KeyRule::MaxOpenness: k.frame = by(LipDim::Openness, false); break;
                case KeyRule::MinWidth: k.frame = by(LipDim::Width, true); break;
                case KeyRule::MaxWidth: k.frame = by(LipDim::Width, false); break;
                case KeyRule::Middle: k.frame = inside[inside.size() / 2]; break;
            }
        }
        out.push_back(k);
    }
    return out;
}

std::vector<PhoneTarget> pool_targets(const LipTrack& track, const std::vector<KeyPosture>& keys) {
    std::map<std::string, std::vector<int>> by_phone;
    for (const auto& k : keys)
        if (k.frame) by_phone[k.segment.label].push_back(*k.frame);
    std::vector<PhoneTarget> out;
    for (const auto& [phone, frames] : by_phone) {
        PhoneTarget t;
        t.phone = phone;
        t.frames = frames;
        t.samples = static_cast<int>(frames.size());
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto d = static_cast<std::size_t>(i);
            double sum = 0, sum_n = 0, sum2 = 0;
            int n = 0;
            for (int f : frames) {
                const auto& fr = track.frames[static_cast<std::size_t>(f)];
                if (!fr.mm.mm[d]) continue;
                sum += *fr.mm.mm[d];
                sum2 += *fr.mm.mm[d] * *fr.mm.mm[d];
                sum_n += fr.normalised.mm[d].value_or(0.0);
                ++n;
            }
            if (n == 0) continue;  // not observed (protrusion without a profile view)
            const double mean = sum / n;
            t.mean_mm.mm[d] = mean;
            t.mean_normalised.mm[d] = sum_n / n;
            t.spread_mm.mm[d] = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
        }
        out.push_back(std::move(t));
    }
    return out;
}

void write_targets(const std::filesystem::path& path, const LipTrack& track, const std::vector<PhoneTarget>& targets) {
    nlohmann::ordered_json j;
    j["format"] = "oris-viseme-targets";
    j["version"] = 1;
    j["source"] = track.source;
    j["phone_set"] = "arpabet";
    const double s_mm = track.face_scale_px * track.mm_per_px;
    const auto scale = s_mm > 0 && std::isfinite(s_mm) ? nlohmann::ordered_json(s_mm) : nlohmann::ordered_json();
    j["face_scale_mm"] = scale;
    // The clip and every key posture, so `oris pool` can pool clips exactly (fit/viseme_pool.h).
    j["sources"] = nlohmann::ordered_json::array({{{"clip", track.source}, {"talker", ""}, {"face_scale_mm", scale}}});
    nlohmann::ordered_json t = nlohmann::ordered_json::object();
    for (const auto& p : targets) {
        const std::string where = "targets." + p.phone;
        nlohmann::ordered_json obs = nlohmann::ordered_json::array();
        for (int f : p.frames) {
            const auto& fr = track.frames[static_cast<std::size_t>(f)];
            obs.push_back({{"clip", track.source},
                           {"frame", f},
                           {"mm", jsonio::lip_dims_to_json(fr.mm, where + ".observations.mm")},
                           {"normalised", jsonio::lip_dims_to_json(fr.normalised, where + ".observations.normalised")}});
        }
        t[p.phone] = {{"mm", jsonio::lip_dims_to_json(p.mean_mm, where + ".mm")},
                      {"normalised", jsonio::lip_dims_to_json(p.mean_normalised, where + ".normalised")},
                      {"spread_mm", jsonio::lip_dims_to_json(p.spread_mm, where + ".spread_mm")},
                      {"samples", p.samples},
                      {"frames", p.frames},
                      {"observations", obs}};
    }
    j["targets"] = t;
    jsonio::check_utf8(j, path.string());
    write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

}  // namespace oris::capture
