#pragma once
//! \file Calibrating a rig's own parameters against example shapes of its face (docs/model.md 6.6).
//!
//! Every example is a set of landmark positions (a scanned or sculpted shape on the rig's mesh)
//! with the contractions that make it: some held (a full ARKit target is its muscle at full
//! contraction), some free within their clamp range. One Ceres problem solves the rig's parameters
//! and every example's free contractions together, so that each example's landmarks are reproduced
//! as closely as the rig allows, each example made only of held contractions moves its landmarks as
//! far as the example does (RMS), and priors pull every parameter toward its placed value:
//!   - a gain scale per actuator: the 24 linear muscles' k, the sphincter's drawstring k_in (id 1)
//!     and the jaw's largest angle (id 0);
//!   - the sphincter's protrusion k_pr (a scale), plateau rho_p and protrusion tilt beta;
//!   - the jaw's corner weight kappa and narrowing k_n (mm).
//! Directions, zones, attachments and insertions are kept, so Table 1 directions hold. Each scale
//! is bounded so the rig stays valid (gain * hi < 0.64 Rs, k_in * hi <= 1, jaw angle <= 45 deg).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "rig/deform.h"
#include "rig/mesh.h"
#include "rig/rig.h"
#include "rig/vocab/landmarks68.h"
#include "rig/vocab/muscles.h"

namespace oris::fit {

//! The calibrated parameters (scales are multipliers of the rig's current values).
struct RigAdjustment {
    std::array<double, kActuatorCount> gain_scale{};  //!< [0] jaw angle, [1] drawstring, [2..] gains
    double protrusion_scale = 1;
    double plateau = 0;
    double corner_weight = 0.5;
    double narrowing_mm = 0;
    double protrusion_tilt = 0;
    //! The identity adjustment of `rig` (scales 1, its own plateau, corner weight and narrowing).
    static RigAdjustment of(const rig::Rig& rig);
};

//! One example shape: its landmark positions and the contractions that make it.
struct CalibrationExample {
    std::string name;
    //! Position of each of the 68 landmarks on the example (mm); ignored where the rig has none.
    std::array<glm::dvec3, lm68::kCount> landmarks{};
    std::array<std::optional<double>, kActuatorCount> held{};  //!< contractions held at a value
    std::vector<int> free;  //!< actuators fitted within their clamp range (not held)
};

struct CalibrationOptions {
    double mouth_weight = 1.0;  //!< per mm of landmark residual, mouth points 48-67
    double other_weight = 0.3;  //!< per mm, every other landmark
    //! Prior per unit of relative change of a scale ((scale - 1)) and of plateau and corner
    //! weight; per face scale of narrowing.
    double prior_weight = 0.05;
    double regulariser = 1e-3;  //!< free contractions pulled gently toward 0
    //! Per mm of difference between the RMS landmark motion of an example whose contractions are
    //! all held and the example's own RMS motion, over the landmarks the example moves by at least
    //! `moved_fraction` of its largest motion (docs/model.md 6.6; 0: positions only).
    double magnitude_weight = 3.0;
    double moved_fraction = 0.25;  //!< the same fraction oris eval scans uses (docs/model.md 12.4)
    int max_iterations = 200;
    //! \throw oris::InvalidInput naming the field.
    void validate() const;
};

struct CalibrationResult {
    RigAdjustment adjustment;
    std::vector<Activations> contractions;  //!< per example: held and fitted
    std::vector<double> rms_before_mm;      //!< per example, landmark RMS at the rig's own values
    std::vector<double> rms_after_mm;       //!< the same after calibration
    bool converged = false;
    int iterations = 0;
    std::string message;
};

//! Calibrates the rig of `deformer` on `examples`. \throw oris::InvalidInput for bad options or
//! an example naming an actuator twice or out of range.
CalibrationResult calibrate_rig(const rig::Deformer& deformer,
                                const std::vector<CalibrationExample>& examples,
                                const CalibrationOptions& options = {});

//! The rig with `adj` applied (gains, sphincter, jaw; the jaw weights recomputed on `rest`, the
//! rig's cut rest mesh). \throw oris::InvalidInput when the result would not be a valid rig.
rig::Rig adjusted_rig(const rig::Rig& rig, const rig::Mesh& rest, const RigAdjustment& adj);

}  // namespace oris::fit
