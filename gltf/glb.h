#pragma once
//! \file glTF 2.0 binary (.glb) out: a rigged face with one morph target per named entry
//! (library/morph_targets.h), optionally the jaw as a skinned joint, optionally one animation.
//!
//! The mesh is the rig's cut rest mesh in metres in the rig frame (+y up, +z out of the face: the
//! glTF front), its vertices in the rig's order (the file's, then the lip-cut copies), area-
//! weighted vertex normals, and one primitive per region (skin, lip, interior, eye) over the same
//! vertex attributes, each with its own material. Each morph target is the exact posed mesh minus
//! rest (rig::Deformer), normals deltas included; a target is a sparse accessor when that is
//! smaller than a dense one. Names go into `mesh.extras.targetNames`.
//!
//! A target's eyelid and cheek channels (rig/eyelids.h) are part of its face delta, as `oris pose`
//! poses them. With mouth parts (teeth, gums, tongue, eyeballs: rig/mouth_parts.h) the mesh gets
//! one more primitive per part material (teeth, gum, tongue, sclera, iris) over the parts' own
//! vertices, carrying the same targets: each the parts posed with the entry's contractions (the
//! jaw turns the lower teeth and tongue) and tongue postures, minus rest; with the jaw joint the
//! lower parts are skinned to it at weight 1.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "library/morph_targets.h"
#include "rig/mouth_parts.h"
#include "rig/rig_io.h"

namespace oris::gltf {

//! One animation: per frame, a weight per morph target (in target order) and the jaw joint's
//! contraction (units of its maximum angle). Frames are at n / fps.
struct Animation {
    double fps = 30;
    std::vector<std::vector<double>> weights;  //!< [frame][target]
    std::vector<double> jaw;                   //!< [frame]; empty: the jaw joint is not animated
    std::string name = "speech";
};

struct GlbRequest {
    std::vector<library::MorphEntry> targets;
    //! The jaw as a joint ("jaw", child of "head") with the rig's jaw weights as skin weights.
    bool jaw_joint = false;
    std::optional<Animation> animation;
    //! Written into asset.extras (e.g. {"audio": "speech.wav"}); JSON object text, "" for none.
    std::string asset_extras_json;
    //! Members added to mesh.extras beside targetNames (e.g. {"arkit": {...}}, the ARKit names made
    //! and left out); JSON object text, "" for none.
    std::string mesh_extras_json;
    //! Teeth, gums, tongue and eyes placed on the face (rig::place_mouth_parts); none if null.
    const rig::MouthParts* parts = nullptr;
};

struct GlbReport {
    std::size_t vertices = 0, triangles = 0, primitives = 0;
    std::size_t part_vertices = 0;  //!< of the mouth parts, when given
    std::size_t targets = 0, sparse_targets = 0;
    std::size_t bytes = 0;
    //! The largest |delta| of any target (mm), over all vertices.
    double max_displacement_mm = 0;
};

//! Area-weighted unit vertex normals of a triangle list (a vertex in no triangle gets +z).
std::vector<glm::dvec3> vertex_normals(const std::vector<glm::dvec3>& positions,
                                       const std::vector<std::array<int, 3>>& triangles);

//! Writes `face` with `request` to `path` atomically.
//! \throw oris::InvalidInput for an animation whose weight rows do not match the targets or whose
//! jaw track does not match its frames (or is given without the joint), or a non-finite value;
//! oris::IoError when the file cannot be written.
GlbReport write_glb(const std::filesystem::path& path, const rig::RiggedFace& face, const GlbRequest& request);

}  // namespace oris::gltf
