#pragma once
//! \file Fitting a whole capture track (oris::LipTrack): every valid frame, warm-started from the
//! previous one, with a temporal smoothness term between consecutive fitted frames. The track's
//! cost (all frames' terms + smoothness) is minimised by block coordinate descent: a forward pass
//! (each frame pulled toward the previous), then sweeps alternately backward and forward with each
//! frame held between both neighbours; every step is a small bounded Ceres problem, which stays
//! fast where one joint problem with hundreds of bounded parameters converges slowly.
//! Invalid frames (and frames whose measurements are unusable) are skipped and marked.

#include <optional>
#include <string>
#include <vector>

#include "fit/fit_pose.h"
#include "fit/lip_model.h"
#include "rig/vocab/lip_track.h"

namespace oris::fit {

enum class TargetUnit {
    Millimetres,  //!< the track's mm values as they are (same face, calibrated camera)
    Normalised,   //!< the track's normalised values transferred: X = X0_rig + s_rig * d
};

struct TrackFitOptions {
    FitOptions pose;
    TargetUnit unit = TargetUnit::Normalised;
    //! Weight per unit of contraction change between consecutive fitted frames (divided by the
    //! number of frames between them when invalid frames intervene).
    double smoothness_weight = 0.3;
    bool use_contour = true;   //!< fit the 20 mouth points too when the track has them
    int smoothing_sweeps = 1;  //!< sweeps after the forward pass (0: forward pass only), 0..100
    void validate() const;     //!< \throw oris::InvalidInput naming the field
};

struct FrameFit {
    int index = 0;
    double time_s = 0;
    bool fitted = false;
    std::string skipped;  //!< why a frame was not fitted ("invalid frame", ...)
    bool used_contour = false;
    Activations contractions;  //!< ids 0-11 when fitted; all zero when skipped
    FitReport report;          //!< residuals of the final solution; iterations over all sweeps
};

struct TrackFit {
    std::string source;
    double fps = 0;
    TargetUnit unit = TargetUnit::Normalised;
    std::vector<FrameFit> frames;  //!< one per track frame, in order
    int fitted = 0, skipped = 0;
    int iterations = 0;     //!< solver iterations over all frames and sweeps
    double final_cost = 0;  //!< sum of the frames' final costs (their smoothness terms included)
    double time_ms = 0;
    bool usable = false;         //!< every fitted frame usable
    double max_residual_mm = 0;  //!< worst dimension residual over fitted frames
    int out_of_reach_frames = 0;
};

//! The contour reference of a track: the frame closest to neutral and the change of the rig's
//! mouth shape (centred, face plane, mm) at that frame's dimensions-only fit. Frame contours are
//! taken relative to it, so a track whose neutral frame is not exactly at rest stays consistent.
struct ContourReference {
    std::size_t frame = 0;
    std::array<glm::dvec2, kMouthPointCount> rig_change_mm{};
};

//! The valid frame whose normalised dimensions are closest to the track's neutral, among frames
//! with mouth points, if any.
std::optional<std::size_t> neutral_frame(const LipTrack& track);

//! The contour reference of a track on this rig, if any frame has mouth points.
std::optional<ContourReference> contour_reference(const LipModel& model,
                                                  const LipTrack& track,
                                                  const TrackFitOptions& options);

//! The fit target of one track frame on this rig, or why it cannot be used (invalid frame,
//! unusable measurement: the check_target message).
struct FrameTarget {
    std::optional<FitTarget> target;
    std::string skipped;
};
FrameTarget frame_target(const LipModel& model,
                         const LipTrack& track,
                         std::size_t frame,
                         const TrackFitOptions& options,
                         const std::optional<ContourReference>& reference);

//! Fits every valid frame. Never throws for unreachable targets or solver trouble (see the
//! per-frame reports). \throw oris::InvalidInput for invalid options or a broken track (no fps,
//! no video size, mouth points outside the video).
TrackFit fit_track(const LipModel& model, const LipTrack& track, const TrackFitOptions& options);

//! A track fit is of use only when at least one frame was fitted.
//! \throw oris::InvalidInput "<where>: no frame could be fitted (n skipped: <first reason>)"
//!        (", the track has no frames" for an empty track) when none was.
void require_fitted(const TrackFit& fit, const std::string& where);

}  // namespace oris::fit
