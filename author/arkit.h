#pragma once
//! \file The ARKit shapes a face's muscles can make (`oris export --names arkit`, docs/model.md
//! 12.5). Each of the 52 names (library::kArkitNames) is matched with the ICT Face Model scan of
//! that name (`mouthSmileLeft` = `mouthSmile_L`; a name without a side whose scan comes in _L/_R
//! halves, such as `browInnerUp`, is the two combined). The scan's lip dimensions and brow and
//! nose dimensions are measured on the ICT rig, transferred to this face (X = X0 + s d: each
//! change from neutral scaled by the ratio of face scales), and every actuator is fitted to them
//! (fit/fit_shape.h). The scan's motion is its largest |change| of a dimension from this face's
//! rest. A name is made only when the fit brings every dimension within the allowed residual,
//! max(tolerance_mm, relative_tolerance x motion): a millimetre for small shapes, a quarter of
//! the motion for large ones (a 33 mm jaw opening may miss by 8 mm and still be a jaw opening).
//! Otherwise it is left out with the reason and its residual, never faked:
//!   - no muscle acts on it: no actuator of the rig performs the name's defining action (eyelids
//!     and eye rotation, the cheek raiser, cheek inflation, the jaw sliding forward, the tongue;
//!     docs/model.md 6.5), whatever its lips do;
//!   - no scan of that name in the set;
//!   - the scan moves no measured dimension by more than tolerance_mm (eyes, tongue: nothing of
//!     what it does is made by a muscle of the rig or seen by its dimensions);
//!   - the fit leaves a dimension further off than allowed.

#include <filesystem>
#include <string>
#include <vector>

#include "author/eval_scans.h"
#include "fit/fit_shape.h"
#include "library/morph_targets.h"
#include "rig/rig_io.h"

namespace oris::author {

//! Where the ARKit shapes come from: a rigged face and its ARKit-named scans (pairs combined).
struct ArkitSource {
    rig::RiggedFace face;
    ScanSet scans;
};
//! Reads a source: its rig (e.g. samples/ict/rig.json) and its scans (samples/ict/shapes).
//! \throw as rig::load_rigged_face and read_scan_set.
ArkitSource read_arkit_source(const std::filesystem::path& rig_path, const std::filesystem::path& shapes_dir);

//! A name's residual (mm) that is always allowed, and the share of the scan's motion allowed.
inline constexpr double kArkitToleranceMm = 1.0;
inline constexpr double kArkitRelativeTolerance = 0.25;

struct ArkitOptions {
    double tolerance_mm = kArkitToleranceMm;
    double relative_tolerance = kArkitRelativeTolerance;
    fit::ShapeFitOptions fit;
};

struct ArkitShape {
    std::string name;   //!< as in library::kArkitNames
    std::string scan;   //!< the scan fitted ("mouthSmile_L", "browInnerUp" for a pair), "" if none
    bool made = false;
    std::string reason;            //!< why it is left out ("" when made)
    fit::ShapeTarget target_mm;    //!< the scan's dimensions transferred to this face
    fit::ShapeFitReport fit;       //!< usable when fitted; rest_residual is always set (with a scan)
    Activations contractions;      //!< the fitted contractions (zero when left out)
    double allowed_mm = 0;         //!< the residual allowed for this scan
    //! Largest |residual| of the fit, or of the rest face when it was not fitted (mm).
    double residual_mm() const;
};

struct ArkitShapes {
    double tolerance_mm = kArkitToleranceMm;
    double relative_tolerance = kArkitRelativeTolerance;
    std::vector<ArkitShape> shapes;  //!< all 52, in kArkitNames order
    //! The made shapes as morph targets, in kArkitNames order.
    std::vector<library::MorphEntry> made() const;
    //! The left-out shapes, in kArkitNames order.
    std::vector<const ArkitShape*> left_out() const;
    //! {"tolerance_mm", "relative_tolerance", "made": [{"name", "scan", "residual_mm",
    //! "rest_residual_mm"}], "left_out": [the same and "reason"]} (no scan: name and reason only)
    std::string json() const;
};

//! Makes the ARKit shapes of `face` from `source`. \throw oris::InvalidInput for invalid options.
ArkitShapes make_arkit_shapes(const rig::RiggedFace& face, const ArkitSource& source, const ArkitOptions& options = {});

}  // namespace oris::author
