#pragma once
//! \file Placing a complete rig on any face mesh from its 68 landmarks (docs/model.md 6.4).
//!
//! The muscles come from a canonical template in Waters' face units (Waters' released muscle
//! data, docs/model.md 6.3, plus the project's risorius, depressor labii and mentalis, 6.4). The template
//! is mapped onto the face by a similarity transform fitted to eight landmarks, corrected by an
//! inverse-distance (Shepard) warp so it is exact at those landmarks; insertions are snapped onto
//! the skin and attachments kept below it; lengths and gains scale with the face.

#include <optional>
#include <string>
#include <vector>

#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/rig.h"

namespace oris::rig {

struct PlaceOptions {
    std::string id;         //!< rig id (default: the mesh file's stem)
    std::string mesh_path;  //!< stored in the rig file as given
    //! Closed edge loop of ORIGINAL vertex ids along the lip contact (the --lip-line file);
    //! otherwise the line is traced through the inner-lip landmarks 60-67.
    std::optional<std::vector<int>> lip_line;
    double jaw_max_angle_deg = 22.41;  //!< calibrated on the ICT scans (docs/model.md 6.6)
    //! Names the landmarks in messages: the landmark file's path.
    std::string landmarks_name = "landmarks";
};

struct Placement {
    Rig rig;
    Mesh mesh;                       //!< the rest mesh, cut open where the lips were fused
    std::vector<std::string> notes;  //!< what placement decided, for the user
};

//! Builds the rig. \throw oris::InvalidInput naming what is wrong: a missing landmark, landmarks
//! that do not form a face (mirrored, degenerate), no identifiable lip line.
Placement place_rig(const Mesh& mesh, const Landmarks& landmarks, const PlaceOptions& options);

//! The jaw's weight w_j = min(1, carried(lambda, kappa) * falloff(p)) (docs/model.md 4).
class JawWeightField {
public:
    //! From the rig's frame, sphincter centre, pivot, face scale and landmarks 3, 13 and 8.
    JawWeightField(const Rig& rig, const Mesh& rest);
    //! lateral cosine x chin fade x front fade at rest position p.
    double falloff(const glm::dvec3& p) const;
    //! 1 at the outer mouth corners (48, 54), falling smoothly to 0 within 0.1 s of them.
    double corner_proximity(const glm::dvec3& p) const;
    //! How much of the jaw a vertex rides: the lower-lip label lambda with its corner value 1/2
    //! replaced by kappa, and at least kappa x corner proximity (the outer corners, which the
    //! label puts on the upper side, go with the jaw).
    static double carried(double lower, double corner_proximity, double kappa);

private:
    Frame frame_;
    glm::dvec3 centre_, pivot_, chin_{0.0}, corner_r_{0.0}, corner_l_{0.0};
    double s_ = 0, xj_ = 0;
};

//! (Re)computes the jaw's sparse weight field w_j (docs/model.md 4) from the rig's labels,
//! landmarks, sphincter centre, pivot and corner weight, on its rest (cut) mesh.
void compute_jaw_weights(Rig& rig, const Mesh& rest);

//! Reads a --lip-line file: whitespace-separated zero-based vertex ids, '#' starts a comment.
//! \throw oris::IoError / oris::InvalidInput naming the file and line.
std::vector<int> read_vertex_loop(const std::string& path);

}  // namespace oris::rig
