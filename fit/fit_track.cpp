#include "fit/fit_track.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "fit/detail/costs.h"
#include "fit/detail/problem.h"
#include "rig/vocab/errors.h"

namespace oris::fit {
namespace {

bool has_mouth_points(const LipFrame& f) {
    for (const auto& p : f.mouth_px)
        if (p.x != 0 || p.y != 0) return true;
    return false;
}

std::array<glm::dvec2, kMouthPointCount> centred(const LipFrame& f) {
    std::array<glm::dvec2, kMouthPointCount> q{};
    glm::dvec2 mean(0.0);
    for (const auto& p : f.mouth_px) mean += p;
    mean /= double(kMouthPointCount);
    for (int k = 0; k < kMouthPointCount; ++k)
        q[static_cast<std::size_t>(k)] = f.mouth_px[static_cast<std::size_t>(k)] - mean;
    return q;
}

constexpr int kSweepIterations = 8;

std::string frame_where(const LipTrack& track, std::size_t i) {
    return track.source + ": frames[" + std::to_string(i) + "]";
}

}  // namespace

void TrackFitOptions::validate() const {
    pose.validate();
    if (!std::isfinite(smoothness_weight) || smoothness_weight < 0)
        throw InvalidInput("track fit options: smoothness_weight = " +
                           std::to_string(smoothness_weight) + ": expected a finite value >= 0");
    if (smoothing_sweeps < 0 || smoothing_sweeps > 100)
        throw InvalidInput("track fit options: smoothing_sweeps = " +
                           std::to_string(smoothing_sweeps) + ": expected 0..100");
}

std::optional<std::size_t> neutral_frame(const LipTrack& track) {
    std::optional<std::size_t> best;
    double best_score = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < track.frames.size(); ++i) {
        const auto& f = track.frames[i];
        if (!f.valid || !has_mouth_points(f)) continue;
        double score = 0;
        int n = 0;
        for (const auto& v : f.normalised.mm)
            if (v && std::isfinite(*v)) {
                score += *v * *v;
                ++n;
            }
        if (n == 0) continue;
        if (score < best_score) {
            best_score = score;
            best = i;
        }
    }
    return best;
}

FrameTarget frame_target(const LipModel& model,
                         const LipTrack& track,
                         std::size_t i,
                         const TrackFitOptions& options,
                         const std::optional<ContourReference>& reference) {
    FrameTarget out;
    const LipFrame& f = track.frames.at(i);
    if (!f.valid) {
        out.skipped = "invalid frame (no face measured)";
        return out;
    }
    FitTarget t;
    t.mm = options.unit == TargetUnit::Normalised ? denormalise(f.normalised, model) : f.mm;
    try {
        check_target(t.mm, options.unit == TargetUnit::Normalised ? "normalised" : "mm");
    } catch (const InvalidInput& e) {
        out.skipped = e.what();  // a broken measurement is flagged, not fitted and not fatal
        return out;
    }
    if (options.use_contour && reference && has_mouth_points(f)) {
        // Image pixels (x right = subject's right, y down) to the rig's face plane (x to the
        // subject's left, y up), scaled to this face: by face scale when transferring.
        const double scale = options.unit == TargetUnit::Normalised
                                 ? model.face_scale_mm / track.face_scale_px
                                 : track.mm_per_px;
        if (std::isfinite(scale) && scale > 0) {
            const auto q = centred(f);
            const auto q0 = centred(track.frames[reference->frame]);
            std::array<glm::dvec2, kMouthPointCount> c{};
            for (int k = 0; k < kMouthPointCount; ++k) {
                const glm::dvec2 d =
                    q[static_cast<std::size_t>(k)] - q0[static_cast<std::size_t>(k)];
                c[static_cast<std::size_t>(k)] =
                    glm::dvec2(-d.x * scale, -d.y * scale) +
                    reference->rig_change_mm[static_cast<std::size_t>(k)];
            }
            t.contour_mm = c;
        }
    }
    out.target = t;
    return out;
}

std::optional<ContourReference> contour_reference(const LipModel& model,
                                                  const LipTrack& track,
                                                  const TrackFitOptions& options) {
    const auto nf = neutral_frame(track);
    if (!nf) return std::nullopt;
    const auto ft = frame_target(model, track, *nf, options, std::nullopt);  // dimensions only
    if (!ft.target) return std::nullopt;
    Activations a;
    const auto report = fit_pose(model, *ft.target, options.pose, a);
    if (!report.usable) return std::nullopt;
    ContourReference ref;
    ref.frame = *nf;
    const auto posed = mouth_points(model, speech_params(a));
    glm::dvec2 mean(0.0), mean0(0.0);
    std::array<glm::dvec2, kMouthPointCount> p{}, p0{};
    for (int k = 0; k < kMouthPointCount; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        p[kk] = {glm::dot(posed[kk], model.x), glm::dot(posed[kk], model.y)};
        p0[kk] = {glm::dot(model.points[kk].rest, model.x),
                  glm::dot(model.points[kk].rest, model.y)};
        mean += p[kk] / double(kMouthPointCount);
        mean0 += p0[kk] / double(kMouthPointCount);
    }
    for (int k = 0; k < kMouthPointCount; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        ref.rig_change_mm[kk] = (p[kk] - mean) - (p0[kk] - mean0);
    }
    return ref;
}

TrackFit fit_track(const LipModel& model, const LipTrack& track, const TrackFitOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    options.validate();
    if (!(track.fps > 0) || !std::isfinite(track.fps))
        throw InvalidInput(track.source + ": fps: " + std::to_string(track.fps) + ": expected > 0");
    if (track.width <= 0 || track.height <= 0)
        throw InvalidInput(track.source + ": width/height: " + std::to_string(track.width) + "x" +
                           std::to_string(track.height) + ": expected a video size");
    // Mouth points outside the video (beyond a 10 % margin for landmarks extrapolated past the
    // edge) mean the track does not belong to a video of this size.
    const double mx = 0.1 * track.width, my = 0.1 * track.height;
    for (std::size_t i = 0; i < track.frames.size(); ++i) {
        const auto& f = track.frames[i];
        if (!f.valid || !has_mouth_points(f)) continue;
        for (int k = 0; k < kMouthPointCount; ++k) {
            const auto& p = f.mouth_px[static_cast<std::size_t>(k)];
            if (p.x < -mx || p.y < -my || p.x > track.width + mx || p.y > track.height + my)
                throw InvalidInput(frame_where(track, i) + ".mouth_px[" + std::to_string(k) +
                                   "] = (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                   ") lies outside the " + std::to_string(track.width) + "x" +
                                   std::to_string(track.height) +
                                   " video: the track is from a video of another size");
        }
    }
    if (options.use_contour && options.unit == TargetUnit::Normalised && !(track.face_scale_px > 0))
        throw InvalidInput(track.source +
                           ": face_scale_px: expected > 0 to transfer the lip contour");

    const auto reference =
        options.use_contour ? contour_reference(model, track, options) : std::nullopt;
    TrackFit out;
    out.source = track.source;
    out.fps = track.fps;
    out.unit = options.unit;
    out.frames.resize(track.frames.size());
    std::vector<FitTarget> targets(track.frames.size());
    std::vector<std::array<double, kParamCount>> params(track.frames.size());
    std::vector<std::size_t> fitted;

    // The smoothness weight between fitted frames i < j, divided by the frames between them.
    auto weight = [&](std::size_t i, std::size_t j) {
        return options.smoothness_weight / static_cast<double>(j - i);
    };
    const bool smooth = options.smoothness_weight > 0;

    // Pass 1, forward: each frame warm-started from the previous fitted one and pulled toward it.
    std::optional<std::size_t> last;
    for (std::size_t i = 0; i < track.frames.size(); ++i) {
        auto& ff = out.frames[i];
        ff.index = track.frames[i].index;
        ff.time_s = track.frames[i].time_s;
        const auto ft = frame_target(model, track, i, options, reference);
        if (!ft.target) {
            ff.skipped = ft.skipped;
            continue;
        }
        targets[i] = *ft.target;
        ff.used_contour = ft.target->contour_mm.has_value();
        std::vector<detail::Anchor> anchors;
        if (last) {
            params[i] = params[*last];  // warm start
            if (smooth) anchors.push_back({params[*last].data(), weight(*last, i)});
        }
        detail::solve_pose(model, targets[i], options.pose, anchors, params[i].data(), ff.report);
        out.iterations += ff.report.iterations;
        ff.fitted = true;
        fitted.push_back(i);
        last = i;
    }

    // Further sweeps, alternately backward and forward: block coordinate descent on the whole
    // track's cost (every frame's terms plus smoothness between neighbours), each frame solved
    // with both neighbours held. Each sweep lowers the joint cost; a few settle it.
    // A sweep starts each frame next to its optimum: a few iterations settle it (capped, since
    // frames whose targets are out of reach crawl along the bounds for many more).
    FitOptions sweep_options = options.pose;
    sweep_options.max_iterations = std::min(options.pose.max_iterations, kSweepIterations);
    for (int sweep = 0; smooth && sweep < options.smoothing_sweeps && fitted.size() > 1; ++sweep) {
        const bool backward = sweep % 2 == 0;
        for (std::size_t n = 0; n < fitted.size(); ++n) {
            const std::size_t k = backward ? fitted.size() - 1 - n : n;
            const std::size_t i = fitted[k];
            std::vector<detail::Anchor> anchors;
            if (k > 0) anchors.push_back({params[fitted[k - 1]].data(), weight(fitted[k - 1], i)});
            if (k + 1 < fitted.size())
                anchors.push_back({params[fitted[k + 1]].data(), weight(i, fitted[k + 1])});
            FitReport r;
            detail::solve_pose(model, targets[i], sweep_options, anchors, params[i].data(), r);
            out.iterations += r.iterations;
            out.frames[i].report.usable = r.usable;
            out.frames[i].report.final_cost = r.final_cost;
            out.frames[i].report.iterations += r.iterations;
        }
    }
    for (std::size_t i : fitted) out.final_cost += out.frames[i].report.final_cost;

    out.usable = true;
    for (std::size_t i : fitted) {
        auto& ff = out.frames[i];
        bool finite = true;
        for (double v : params[i]) finite = finite && std::isfinite(v);
        if (!finite) {
            ff.report.usable = false;
            params[i] = {};
        }
        ff.contractions = to_activations(params[i]);
        detail::fill_residuals(
            model, targets[i].mm, params[i].data(), options.pose.reach_tolerance_mm, ff.report);
        out.usable = out.usable && ff.report.usable;
        out.max_residual_mm = std::max(out.max_residual_mm, ff.report.max_residual_mm());
        if (!ff.report.out_of_reach.empty()) ++out.out_of_reach_frames;
    }
    out.fitted = static_cast<int>(fitted.size());
    out.skipped = static_cast<int>(track.frames.size() - fitted.size());
    out.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

void require_fitted(const TrackFit& fit, const std::string& where) {
    if (fit.fitted > 0) return;
    throw InvalidInput(where + ": no frame could be fitted (" + std::to_string(fit.skipped) +
                       " skipped" +
                       (fit.frames.empty() ? ", the track has no frames"
                                           : ": " + fit.frames.front().skipped) +
                       ")");
}

}  // namespace oris::fit
