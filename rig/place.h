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
    double jaw_max_angle_deg = 20.0;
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

//! Reads a --lip-line file: whitespace-separated zero-based vertex ids, '#' starts a comment.
//! \throw oris::IoError / oris::InvalidInput naming the file and line.
std::vector<int> read_vertex_loop(const std::string& path);

}  // namespace oris::rig
