#pragma once
//! \file Rig files: versioned, readable, hand-editable JSON (format "oris-rig", version 1).

#include <filesystem>

#include "rig/mesh.h"
#include "rig/rig.h"

namespace oris::rig {

//! Reads a rig file and checks every field.
//! \throw oris::IoError for unreadable files or bad JSON; oris::InvalidInput naming the file and
//!        field (`rig.json: muscles[3].clamp: expected [min, max] with 0 <= min <= max`) for a
//!        missing or wrong value, an unknown muscle, a vertex index out of range, or a muscle whose
//!        gain would carry vertices past its attachment (gain * hi >= 0.64 * Rs).
Rig read_rig(const std::filesystem::path& path);

//! Writes a rig atomically. Mesh paths stay as stored in `rig.mesh_path`.
void write_rig(const std::filesystem::path& path, const Rig& rig);

//! Checks a rig's internal consistency; `where` prefixes messages. \throw oris::InvalidInput
void validate_rig(const Rig& rig, const std::string& where);

//! A rig with its mesh: the mesh is read from the rig's mesh path (relative to the rig file)
//! and the lip cut re-applied, so vertex ids agree.
struct RiggedFace {
    Rig rig;
    Mesh mesh;  //!< rest mesh, mm, cut
};
//! \throw as read_rig and read_mesh; oris::InvalidInput when the mesh does not match the rig.
RiggedFace load_rigged_face(const std::filesystem::path& rig_path);

}  // namespace oris::rig
