#pragma once
//! \file Fitting the twelve speech functions (ids 0-11, docs/model.md 6.2) to target lip dimensions.
//!
//! A bounded nonlinear least-squares problem (Ceres, Levenberg-Marquardt) on the 20 mouth
//! landmarks of a LipModel, with automatic derivatives through the rig's linear bases and the
//! jaw rotation (docs/model.md 4, 5). Terms, each weighted by FitOptions:
//!   - dimensions: achieved - target, mm, for every OBSERVED dimension (empty ones are left out);
//!   - contour (optional): the centred change of shape of the 20 mouth points in the face plane;
//!   - interpenetration: openness below 0 (the lips passing through each other) is penalised;
//!   - symmetry prior: c_L - c_R per pair, unless the target corners are asymmetric;
//!   - regulariser: every contraction pulled gently to 0, so redundant muscles do not wander.
//! Bounds are each actuator's clamp range. A target the rig cannot reach is not an error: the
//! report names each dimension left out of reach and by how much.

#include <array>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fit/lip_model.h"
#include "rig/vocab/lip_dimensions.h"
#include "rig/vocab/muscles.h"

namespace oris::fit {

//! What to fit to, on this rig, in millimetres.
struct FitTarget {
    LipDimensions mm;  //!< target dimensions; empty = not observed
    //! Optional change of shape of the mouth points 48-67 from neutral, mm in the face plane
    //! (x to the subject's left, y up), each centred on the mean of the 20 points.
    std::optional<std::array<glm::dvec2, kMouthPointCount>> contour_mm;
};

//! Normalised dimensions (X - X0) / s to millimetres on this rig: X = X0 + s * d (docs/model.md 0.3).
LipDimensions denormalise(const LipDimensions& normalised, const LipModel& model);
//! Millimetres on this rig to normalised dimensions.
LipDimensions normalise(const LipDimensions& mm, const LipModel& model);

//! Checks a target: every given value finite, width > 0, outer height >= 0, at least one
//! dimension observed. `where` prefixes the message.
//! \throw oris::InvalidInput naming the dimension, value and rule
//!        ("targets.json: targets.aa.mm.width: -3 mm: a width must be > 0").
void check_target(const LipDimensions& mm, const std::string& where);

struct FitOptions {
    double dimension_weight = 1.0;        //!< per mm of dimension residual
    double contour_weight = 0.25;         //!< per mm of contour residual (per coordinate)
    double interpenetration_weight = 10;  //!< per mm of negative openness
    double symmetry_weight = 0.5;         //!< per unit of c_L - c_R
    //! |corner_raise_r - corner_raise_l| (mm) above which the targets count as asymmetric and the
    //! symmetry prior is dropped.
    double asymmetry_threshold_mm = 0.5;
    double regulariser = 1e-3;         //!< per unit contraction
    double reach_tolerance_mm = 0.05;  //!< a residual beyond this is reported out of reach
    int max_iterations = 100;
    //! \throw oris::InvalidInput naming the field, value and rule (weights >= 0, finite, ...).
    void validate() const;
};

struct DimensionMiss {
    LipDim dim;
    double residual_mm;  //!< achieved - target: negative = fell short
};

struct FitReport {
    bool usable = false;    //!< the solver returned a finite solution within the bounds
    bool reached = false;   //!< every observed dimension within reach_tolerance_mm
    bool symmetric = true;  //!< the symmetry prior was applied
    double initial_cost = 0, final_cost = 0;  //!< Ceres cost (half the sum of squares)
    int iterations = 0;
    double time_ms = 0;
    LipDimensions target_mm;                  //!< as fitted (observed dimensions only)
    LipDimensions achieved_mm;                //!< all ten
    LipDimensions residual_mm;                //!< achieved - target, observed dimensions only
    std::vector<DimensionMiss> out_of_reach;  //!< beyond tolerance, worst first
    std::string message;                      //!< the solver's, or why the fit is not usable
    double max_residual_mm() const;  //!< largest |residual| over observed dimensions (0 if none)
};

//! Fits the speech contractions (ids 0-11) of `a` to `target`. `a` is the starting point (warm
//! start; clamped into the bounds first) and receives the result; ids 12-25 are not touched.
//! Does not throw when the targets are out of reach or the solver stops early: see the report.
//! \throw oris::InvalidInput for a target check_target rejects or invalid options.
FitReport fit_pose(const LipModel& model,
                   const FitTarget& target,
                   const FitOptions& options,
                   Activations& a);

//! Transfers a pose onto this rig (refit, docs/model.md 0.3): fits its normalised target dimensions
//! here, X = X0 + s * d. `a` is the warm start and receives the speech contractions.
//! \throw as fit_pose.
FitReport transfer_pose(const LipModel& model,
                        const LipDimensions& normalised,
                        const FitOptions& options,
                        Activations& a);

//! The report of an already-fitted pose: residuals of `c` against `target` (no solving).
FitReport evaluate_pose(const LipModel& model,
                        const LipDimensions& target_mm,
                        const Activations& a,
                        double reach_tolerance_mm);

}  // namespace oris::fit
