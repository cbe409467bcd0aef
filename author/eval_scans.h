#pragma once
//! \file Example shapes of a face (scans or sculpted blendshapes of one topology) measured against
//! its rig (`oris eval scans`, docs/model.md 12.4): the lip dimensions of every shape, the best fit
//! of the twelve speech functions with the residual per dimension, and, for every muscle with a
//! matching shape, how far it moves the landmarks at full contraction against that shape.
//!
//! The scan-set loading is shared with calibration (`oris rig calibrate`) and any tool that needs
//! a face's example shapes on its rig: each shape is read in the rig mesh's unit, checked to have
//! the rig mesh's topology and put on the rig's cut mesh (copies take their original's position).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "author/shape_map.h"
#include "fit/fit_pose.h"
#include "rig/rig_io.h"
#include "rig/vocab/lip_dimensions.h"
#include "rig/vocab/muscles.h"

namespace oris::author {

//! One example shape, on the rig's cut mesh, mm.
struct ScanShape {
    std::string name;                   //!< file stem ("mouthSmile_L"), or a combined pair's base
    std::vector<std::string> parts;     //!< the shapes it is made of (itself unless combined)
    std::vector<glm::dvec3> positions;  //!< every vertex of the cut mesh
};

//! The example shapes of one face, sorted by name.
struct ScanSet {
    std::filesystem::path dir;
    std::vector<ScanShape> shapes;
    const ScanShape* find(const std::string& name) const;
};

//! Reads every mesh file in `dir` (.obj, .obj.gz, .ply, .off, .stl) as a shape of `face`, in the
//! unit of the rig's mesh file. `names`, if not empty, keeps only those stems (all must exist).
//! \throw oris::IoError for a missing folder or unreadable file; oris::InvalidInput naming the
//!        file when its topology differs from the rig mesh's (vertex count or faces), when a
//!        requested name has no file, or when the folder holds no mesh.
ScanSet read_scan_set(const std::filesystem::path& dir,
                      const rig::RiggedFace& face,
                      const std::vector<std::string>& names = {});

//! Adds, for every pair X_L and X_R without an X, the combined shape X = rest + (X_L - rest) +
//! (X_R - rest) (a linear blendshape set combines by adding offsets). Keeps the set sorted.
void add_combined_pairs(ScanSet& set, const std::vector<glm::dvec3>& rest);

//! The shape named `base` + "_L" is on the subject's left (ARKit's convention, also ICT's).
struct MuscleMatch {
    std::string muscle;  //!< actuator name, or a pair's base name ("zygomatic_major" = _l and _r)
    std::string shape;   //!< the matching shape (a pair's combined shape for a pair)
};
//! The default muscle-to-shape table for ARKit-named sets (docs/model.md 12.4).
const std::vector<MuscleMatch>& arkit_muscle_matches();

struct ScanEvalOptions {
    //! Shapes whose lips are fitted: names starting with one of these (empty = every shape).
    std::vector<std::string> fit_prefixes{"mouth", "jaw"};
    //! The shapes the targets name (reported as "core").
    std::vector<std::string> core{"jawOpen",  "mouthFunnel",  "mouthPucker",   "mouthSmile",
                                  "mouthStretch", "mouthLowerDown", "mouthUpperUp"};
    std::vector<MuscleMatch> matches = arkit_muscle_matches();
    double tolerance_mm = 1.0;     //!< a fitted dimension further off than this fails
    double ratio_low = 0.7, ratio_high = 1.4;  //!< a muscle's landmark motion ratio passes inside
    //! A landmark counts as moved by a shape when it moves at least this fraction of the shape's
    //! largest landmark motion.
    double moved_fraction = 0.25;
    fit::FitOptions fit;
};

//! One shape: its lips as scanned and the best speech fit.
struct ShapeEval {
    std::string name;
    bool combined = false;  //!< made from an _L and _R pair
    bool core = false;
    LipDimensions scan_mm;  //!< the shape's lip dimensions on the rig (all ten)
    fit::FitReport fit;     //!< target = scan_mm; residual = achieved - scan
    Activations contractions;
    bool pass = false;      //!< every dimension within tolerance
};

//! One muscle (or pair) at full contraction against its matching shape.
struct MuscleRatio {
    std::string muscle, shape;
    std::vector<int> actuators;
    int landmarks = 0;          //!< landmarks the shape moves (moved_fraction)
    double muscle_rms_mm = 0;   //!< RMS landmark motion of the muscle over those landmarks
    double scan_rms_mm = 0;     //!< RMS landmark motion of the shape over them
    double ratio = 0;           //!< muscle_rms / scan_rms
    double along = 0;           //!< sum(d_muscle . d_scan) / sum |d_scan|^2 over them
    double cosine = 0;          //!< cosine of the two motions over all 68 landmarks
    bool pass = false;          //!< ratio within [ratio_low, ratio_high]
};

struct ScanEvaluation {
    std::string rig_id;
    ScanEvalOptions options;
    std::vector<ShapeEval> shapes;    //!< fitted shapes, in set order
    std::vector<MuscleRatio> muscles; //!< matches whose shape is present, in table order
    std::vector<std::string> missing; //!< matches skipped: their shape is not in the set
    int core_count = 0, core_passed = 0, muscles_passed = 0;
};

//! Measures and fits every shape of `set` selected by options.fit_prefixes, and compares each
//! matched muscle with its shape. \pre `set` was read for `face` (add_combined_pairs applied if
//! the pairs are wanted).
ScanEvaluation evaluate_scans(const rig::RiggedFace& face,
                              const ScanSet& set,
                              const ScanEvalOptions& options = {});

}  // namespace oris::author
