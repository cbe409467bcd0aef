#pragma once
//! \file Posing: displacements summed from the rest mesh, contractions clamped (docs/model.md 2-5).
//!
//! Every linear muscle and the orbicularis oris is linear in its contraction, so each is stored
//! as a sparse basis B_i (vertex, displacement at c = 1) computed once on the rest mesh:
//! p = p0 + sum_i c_i B_i + jaw(p0; c_jaw). Only the jaw, a rotation, is evaluated per pose.

#include <vector>

#include <glm/glm.hpp>

#include "rig/mesh.h"
#include "rig/rig.h"
#include "rig/vocab/muscles.h"

namespace oris::rig {

//! One actuator's displacement field at unit contraction over its support.
struct SparseBasis {
    std::vector<int> vertex;
    std::vector<glm::dvec3> displacement;  //!< mm at c = 1
};

//! Displacement of one linear muscle at unit contraction (the project form of docs/model.md 2.3),
//! for a rest vertex p0 with lower-lip weight `lower` (G) and skin mask `skin` (M).
glm::dvec3 linear_muscle_displacement(const LinearMuscle& m, const glm::dvec3& p0, double lower, bool skin,
                                      const Frame& frame);

//! Displacement of the orbicularis oris at unit contraction (docs/model.md 3).
glm::dvec3 sphincter_displacement(const Sphincter& oo, const Frame& frame, const glm::dvec3& p0);

//! Half the rest mouth width |P54 - P48| / 2 (0 if a corner landmark is missing).
double rest_mouth_half_width(const Rig& rig, const std::vector<glm::dvec3>& rest);

//! The jaw's narrowing at unit contraction (docs/model.md 4): toward the midline along the frame's
//! x, jaw.narrowing_mm at the corners (|x| = half), linear to 0 at the midline, fading within
//! jaw.narrowing_radius_mm beyond the corners and above and below the mouth line.
glm::dvec3 jaw_narrowing_displacement(const Jaw& jaw, const Frame& frame, double half_width, const glm::dvec3& p0);

class Deformer {
public:
    //! Precomputes every actuator's sparse basis. \pre mesh is the rig's (cut) rest mesh.
    //! \throw oris::InvalidInput when the mesh does not match the rig.
    Deformer(const Rig& rig, const Mesh& rest);

    //! Posed positions for the given contractions (clamped to each actuator's range first).
    std::vector<glm::dvec3> pose(const Activations& a) const;
    //! Same, into `out` (resized), for callers that pose many frames.
    void pose(const Activations& a, std::vector<glm::dvec3>& out) const;

    //! Each contraction clamped into its actuator's range.
    Activations clamped(const Activations& a) const;

    //! Basis of actuator `id`; for the jaw (0) its linear narrowing field only (the rotation is
    //! evaluated per pose, jaw_displacement).
    const SparseBasis& basis(int id) const { return basis_[static_cast<std::size_t>(id)]; }
    const Jaw& jaw() const { return rig_->jaw; }
    const std::vector<glm::dvec3>& rest() const { return rest_; }
    const Rig& rig() const { return *rig_; }

    //! Jaw displacement of rest vertex p0 with weight w at contraction c (already clamped).
    glm::dvec3 jaw_displacement(const glm::dvec3& p0, double w, double c) const;

private:
    const Rig* rig_;
    std::vector<glm::dvec3> rest_;
    std::vector<SparseBasis> basis_;  // index = actuator id; [0] unused
    glm::dvec3 jaw_axis_;
};

}  // namespace oris::rig
