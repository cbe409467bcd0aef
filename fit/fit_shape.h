#pragma once
//! \file Fitting every actuator (the jaw, the sphincter and the 24 linear muscles) to target lip,
//! brow and nose dimensions (docs/model.md 0.3, 15.2): how `oris export --names arkit` makes each
//! ARKit shape from a scan's dimensions transferred to this face.
//!
//! A bounded nonlinear least-squares problem (Ceres, Levenberg-Marquardt) on the rig's landmarks
//! at its own parameters, with automatic derivatives through the linear bases, the sphincter and
//! the jaw rotation (fit/detail/landmark_model.h). Terms: each observed dimension's residual
//! (mm, times dimension_weight), openness below 0 (the lips through each other, times
//! interpenetration_weight), and every contraction pulled gently to 0 (regulariser). Bounds are
//! each actuator's clamp range. The report's residuals are measured on the fully posed mesh
//! (rig::Deformer, rig::measure_lips, rig::measure_brows), not on the solver's model.

#include <string>

#include "rig/deform.h"
#include "rig/vocab/brow_dimensions.h"
#include "rig/vocab/lip_dimensions.h"
#include "rig/vocab/muscles.h"

namespace oris::fit {

//! What to fit to, on this rig, mm; empty dimensions are left out.
struct ShapeTarget {
    LipDimensions lips;
    BrowDimensions brows;
};

struct ShapeFitOptions {
    double dimension_weight = 1.0;        //!< per mm of dimension residual
    double interpenetration_weight = 10;  //!< per mm of negative openness
    double regulariser = 1e-3;            //!< per unit contraction
    int max_iterations = 200;
    //! \throw oris::InvalidInput naming the field (weights finite and >= 0, dimension_weight > 0,
    //!        max_iterations 1..10000).
    void validate() const;
};

struct ShapeFitReport {
    bool usable = false;      //!< the solver returned a finite solution within the bounds
    int iterations = 0;
    std::string message;      //!< the solver's
    ShapeTarget achieved;     //!< every dimension of the posed mesh
    ShapeTarget residual;     //!< achieved - target, observed dimensions only
    ShapeTarget rest_residual;  //!< the rest face's dimensions - target, observed dimensions only
    double max_residual_mm() const;       //!< largest |residual| (0 if nothing observed)
    double max_rest_residual_mm() const;  //!< largest |rest_residual|
    double rms_residual_mm() const;       //!< RMS over the observed dimensions
    double rms_rest_residual_mm() const;
};

//! The largest |value| and the RMS of the given dimensions of `t` (0 when none is given).
double max_abs_mm(const ShapeTarget& t);
double rms_mm(const ShapeTarget& t);

//! Fits all 26 contractions of `a` to `target` on `deformer`'s rig, from rest (a's values are
//! replaced). \throw oris::InvalidInput for invalid options, a non-finite target value or a
//! target with no observed dimension.
ShapeFitReport fit_shape(const rig::Deformer& deformer,
                         const ShapeTarget& target,
                         const ShapeFitOptions& options,
                         Activations& a);

//! The lip, brow and nose dimensions of `deformer`'s rig posed with `a` (all of them).
ShapeTarget measure_shape(const rig::Deformer& deformer, const Activations& a);

}  // namespace oris::fit
