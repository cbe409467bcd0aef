#include "produce/curves_formats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"
#include "speech/phonemes.h"

namespace oris::produce {
namespace {

namespace fs = std::filesystem;

// Rhubarb writes its cue times on a 100 Hz grid.
constexpr double kRhubarbStepsPerS = 100.0;
// Projected coordinate descent: sweeps at most, and the change in a sweep counted as converged.
constexpr int kFitSweeps = 500;
constexpr double kFitConverged = 1e-12;
// Live Link Face's columns after the 52 blendshapes: head and eye rotations (written as 0).
constexpr std::array<std::string_view, 9> kLiveLinkRotations = {
    "HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
    "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};

double on_rhubarb_grid(double t) { return std::round(t * kRhubarbStepsPerS) / kRhubarbStepsPerS; }

}  // namespace

CurvesFormat parse_curves_format(std::string_view name) {
    if (name == "oris") return CurvesFormat::Oris;
    if (name == "oculus") return CurvesFormat::Oculus;
    if (name == "arkit") return CurvesFormat::Arkit;
    if (name == "rhubarb") return CurvesFormat::Rhubarb;
    throw InvalidInput("--curves-format: '" + std::string(name) + "': expected oris, oculus, arkit or rhubarb");
}

std::vector<OculusWeights> oculus_weights(const speech::PhonemeTimeline& timeline,
                                          const library::VisemeLibrary& lib,
                                          const std::vector<double>& times) {
    const auto keys = library::key_visemes(timeline, lib);
    std::vector<int> codes;
    for (const auto& k : keys) codes.push_back(k.code);
    const auto classes = speech::meta_visemes(codes);
    std::vector<OculusWeights> out;
    for (double t : times) {
        OculusWeights w{};
        if (keys.empty()) {
            w[0] = 1;
        } else if (t <= keys.front().time_s) {
            w[static_cast<std::size_t>(classes.front())] = 1;
        } else if (t >= keys.back().time_s) {
            w[static_cast<std::size_t>(classes.back())] = 1;
        } else {
            const auto next = std::upper_bound(keys.begin(), keys.end(), t,
                                               [](double x, const library::Key& k) { return x < k.time_s; });
            const auto k1 = static_cast<std::size_t>(next - keys.begin()), k0 = k1 - 1;
            const double a = (t - keys[k0].time_s) / (keys[k1].time_s - keys[k0].time_s);
            w[static_cast<std::size_t>(classes[k0])] += 1 - a;
            w[static_cast<std::size_t>(classes[k1])] += a;
        }
        out.push_back(w);
    }
    return out;
}

void write_oculus_curves(const fs::path& path, const std::vector<double>& times, const std::vector<OculusWeights>& weights) {
    write_file_atomically(path, [&](std::ostream& out) {
        out << "time_s";
        for (auto n : library::kOculusTargetNames) out << ',' << n;
        out << '\n';
        for (std::size_t i = 0; i < times.size(); ++i) {
            out << general(times[i]);
            for (double w : weights[i]) out << ',' << general(w);
            out << '\n';
        }
    });
}

std::vector<double> fit_weights(const Activations& target, const std::vector<library::MorphEntry>& shapes) {
    const std::size_t n = shapes.size();
    std::vector<double> w(n, 0.0), norm2(n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
        for (int i = 0; i < kActuatorCount; ++i) norm2[k] += shapes[k].contractions[i] * shapes[k].contractions[i];
    Activations r = target;  // residual target - sum w_k s_k
    for (int sweep = 0; sweep < kFitSweeps; ++sweep) {
        double change = 0;
        for (std::size_t k = 0; k < n; ++k) {
            if (norm2[k] <= 0) continue;
            double dot = 0;
            for (int i = 0; i < kActuatorCount; ++i) dot += shapes[k].contractions[i] * r[i];
            const double nw = std::clamp(w[k] + dot / norm2[k], 0.0, 1.0);
            const double d = nw - w[k];
            if (d == 0) continue;
            for (int i = 0; i < kActuatorCount; ++i) r[i] -= d * shapes[k].contractions[i];
            w[k] = nw;
            change += d * d;
        }
        if (change < kFitConverged) break;
    }
    return w;
}

void write_arkit_curves(const fs::path& path,
                        const std::vector<library::AnimationFrame>& frames,
                        const std::vector<library::MorphEntry>& shapes,
                        double fps) {
    std::vector<int> column;  // kArkitNames index of each shape
    for (const auto& s : shapes) {
        const int c = library::arkit_index(s.name);
        if (c < 0) throw InvalidInput("arkit curves: '" + s.name + "' is not an ARKit blendshape");
        column.push_back(c);
    }
    write_file_atomically(path, [&](std::ostream& out) {
        out << "Timecode,BlendShapeCount";
        for (auto n : library::kArkitNames) out << ',' << static_cast<char>(std::toupper(static_cast<unsigned char>(n[0]))) << n.substr(1);
        for (auto n : kLiveLinkRotations) out << ',' << n;
        out << '\n';
        const std::size_t count = library::kArkitNames.size() + kLiveLinkRotations.size();
        for (const auto& f : frames) {
            const auto w = fit_weights(f.contractions, shapes);
            std::array<double, library::kArkitShapeCount> row{};
            for (std::size_t k = 0; k < w.size(); ++k) row[static_cast<std::size_t>(column[k])] = w[k];
            // HH:MM:SS:FF.mmm, the frame's fraction in thousandths
            const double frame_pos = f.time_s * fps;
            const auto whole = static_cast<long>(std::floor(frame_pos + 1e-9));
            const long per_s = std::lround(fps);
            const long s = per_s > 0 ? whole / per_s : 0, ff = per_s > 0 ? whole % per_s : 0;
            const long ms = std::clamp(std::lround((frame_pos - static_cast<double>(whole)) * 1000), 0L, 999L);
            char tc[96];
            std::snprintf(tc, sizeof tc, "%02ld:%02ld:%02ld:%02ld.%03ld", s / 3600, (s / 60) % 60, s % 60, ff, ms);
            out << tc << ',' << count;
            for (double v : row) out << ',' << fixed(v, 6);
            for (std::size_t i = 0; i < kLiveLinkRotations.size(); ++i) out << ",0";
            out << '\n';
        }
    });
}

speech::PhonemeTimeline rhubarb_cues(const speech::PhonemeTimeline& timeline) {
    speech::PhonemeTimeline out;
    for (const auto& p : timeline.phones) {
        const std::string shape(1, speech::rhubarb_shape(p.code));
        const double start = out.phones.empty() ? on_rhubarb_grid(p.start_s) : out.phones.back().end_s;
        const double end = std::max(start, on_rhubarb_grid(p.end_s));
        if (!out.phones.empty() && out.phones.back().label == shape) {
            out.phones.back().end_s = end;
            continue;
        }
        if (end <= start) continue;  // shorter than Rhubarb's 10 ms step: no cue of its own
        out.phones.push_back({start, end, *speech::rhubarb_shape_code(shape), shape});
    }
    return out;
}

void write_rhubarb_cues(const fs::path& path, const speech::PhonemeTimeline& timeline) {
    const auto format = lower_extension(path) == ".json" ? speech::TranscriptFormat::RhubarbJson
                                                          : speech::TranscriptFormat::RhubarbTsv;
    speech::write_transcript(path, rhubarb_cues(timeline), format);
}

}  // namespace oris::produce
