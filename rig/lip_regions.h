#pragma once
//! \file The lip line and the lip regions of a mesh (docs/model.md section 2.4): where the lips part,
//! the cut along a fused contact line, and the per-vertex side labels used for trimming.

#include <optional>
#include <vector>

#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/rig.h"

namespace oris::rig {

//! The lip line as two arcs from corner 60 to corner 64 (both arcs start and end at the corners).
struct LipLine {
    std::vector<int> upper;
    std::vector<int> lower;
    bool fused = false;  //!< the arcs share interior vertices: the lips are welded along them
};

//! Finds the lip line: along `explicit_loop` (a closed vertex loop, e.g. from --lip-line) when
//! given, else along the mesh edges through the inner-lip landmarks 60..67.
//! \throw oris::InvalidInput when no lip line can be identified (naming what was missing).
LipLine find_lip_line(const Mesh& mesh,
                      const Landmarks& lm,
                      const Frame& frame,
                      const std::optional<std::vector<int>>& explicit_loop);

//! Cuts the mesh open along a fused lip line: every shared interior vertex of the line gets a
//! copy, appended after the existing vertices, which takes the lower-lip faces. Updates `line`
//! (lower arc on the copies), `lm` (65-67 on the copies) and returns the cut records.
std::vector<LipCutVertex> cut_lip_line(Mesh& mesh, LipLine& line, Landmarks& lm, const Frame& frame);

//! The lip region's border: lip vertices lie inside it in the face plane, or within this fraction
//! of the face scale outside it (the landmarks themselves are on it).
inline constexpr double kLipBorderToleranceFraction = 0.005;
//! ... a vertex outside the curve within that tolerance is lip only if no farther behind the
//! nearest outer-lip landmark than this fraction of the face scale (not the lip's underside).
inline constexpr double kLipBandDepthFraction = 0.02;
//! The lips reach this fraction of the face scale behind the inner upper lip P62, where they wrap
//! back at the corners (MakeHuman: to 0.16 s); the lip colour too.
inline constexpr double kLipDepthFraction = 0.2;
inline constexpr int kVermilionSamplesPerSpan = 12;

//! The vermilion border in the face plane (frame x, y): a closed centripetal Catmull-Rom curve
//! through the outer-lip landmarks 48..59, kVermilionSamplesPerSpan points per span.
//! \throw oris::InvalidInput when one of 48..59 is absent.
std::vector<glm::dvec2> vermilion_border(const Mesh& mesh, const Landmarks& lm, const Frame& frame);

//! The distance from `p` to the closed polygon `loop`, and whether `p` is inside it (even-odd).
double distance_to_loop(const glm::dvec2& p, const std::vector<glm::dvec2>& loop);
bool inside_loop(const glm::dvec2& p, const std::vector<glm::dvec2>& loop);

//! Per-vertex labels: lower-lip weight (geodesic side of the lip line, ramped within
//! `corner_radius_mm` of the corners), the mouth interior behind the lip line, the eyes, and the
//! lips: the surface bounded by the vermilion border, grown along the mesh from the lip line and
//! the outer-lip landmarks 48-59, without spikes or holes (docs/model.md 2.4).
//! \throw oris::InvalidInput when one of the outer-lip landmarks 48-59 is absent.
VertexLabels label_vertices(const Mesh& mesh,
                            const LipLine& line,
                            const Landmarks& lm,
                            const Frame& frame,
                            double corner_radius_mm);

}  // namespace oris::rig
