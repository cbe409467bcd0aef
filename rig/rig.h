#pragma once
//! \file The muscle rig of one face mesh (docs/model.md sections 2-6): 24 linear muscles, the
//! orbicularis oris sphincter and the jaw, with the per-vertex lip labels the trimming needs.
//!
//! Everything is in millimetres in the mesh's own axes, which must be the rig frame's: +y up,
//! +z out of the face, +x to the subject's left (the rig records the frame it measured from the
//! landmarks and placement refuses a mesh that disagrees).

#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/vocab/muscles.h"

namespace oris::rig {

inline constexpr int kRigFormatVersion = 1;

enum class LipSide { Upper, Lower, Both };
enum class Side { Left, Right, Centre };

//! A Waters linear muscle, project form (docs/model.md 2.3):
//! delta(p) = c * gain * A(alpha) * R(D) * G(p) * M(p) * (attachment - p) / |attachment - p|.
struct LinearMuscle {
    std::string name;
    Side side = Side::Left;
    glm::dvec3 attachment{0.0};  //!< v1, the fixed (bony) end, below the skin
    glm::dvec3 insertion{0.0};   //!< v2, in the skin
    double zone_deg = 45.0;      //!< cone half-angle Omega about attachment->insertion
    double falloff_start_mm = 0;   //!< Rs = |insertion - attachment|: peak of R(D)
    double falloff_finish_mm = 0;  //!< Rf > Rs: R(D) reaches 0
    double gain_mm = 0;            //!< k: on-axis displacement at the insertion when c = 1
    std::array<double, 2> clamp{0.0, 1.0};
    LipSide lip_side = LipSide::Both;
};

//! The orbicularis oris: a 3-D ellipsoid drawstring with a shielded centre and forward
//! protrusion (docs/model.md section 3). Axes are the rig frame's.
//! The largest |protrusion tilt| (docs/model.md 3): 1 - 0.9 keeps every point moving forward.
inline constexpr double kMaxProtrusionTilt = 0.9;

struct Sphincter {
    glm::dvec3 centre{0.0};
    glm::dvec3 semi_axes{0.0};  //!< a (x), b (y), e (z), mm
    double shield_mm = 0;       //!< in-plane radius below which nothing is drawn in (= b)
    double draw_gain = 1.0;     //!< k_in, unitless; c * k_in <= 1 keeps vertices from crossing
    double protrusion_mm = 0;   //!< k_pr: forward motion at the centre when c = 1
    //! rho_p: the weight is full (1) for rho <= rho_p and falls smoothly to 0 at rho = 1
    //! (docs/model.md 3); 0 keeps the (1 - rho^2)^2 profile of rigs made before it existed.
    double plateau = 0;
    //! beta: the protrusion's tilt, k_pr * w * (1 + beta * q_y / b): beta > 0 pushes the upper lip
    //! further forward than the lower (docs/model.md 3); |beta| <= 0.9; 0 in rigs made before it.
    double protrusion_tilt = 0;
    std::array<double, 2> clamp{0.0, 1.0};
};

//! Jaw rotation about `axis` through `pivot` by c * max_angle_deg * w(p) (docs/model.md section 4).
struct Jaw {
    glm::dvec3 pivot{0.0};
    glm::dvec3 axis{1.0, 0.0, 0.0};  //!< positive rotation opens the mouth
    double max_angle_deg = 20.0;
    //! [min, max] in units of max_angle_deg. max 1 opens fully; min <= 0 closes: a mesh modelled
    //! with the mouth a little open can still press its lips together (placement sets min to the
    //! value where the inner midline gap closes, so p/b/m can close on any face).
    std::array<double, 2> clamp{0.0, 1.0};
    //! kappa: the jaw's weight at the mouth corners relative to the lower lip (docs/model.md 4);
    //! the stored weights below already include it. 0.5 = the lower-lip label's own corner value.
    double corner_weight = 0.5;
    //! k_n: at c = 1 the mouth corners move this far toward the midline (the lips drawn over the
    //! opening jaw narrow the mouth, docs/model.md 4); 0 = no narrowing.
    double narrowing_mm = 0;
    double narrowing_radius_mm = 0;  //!< R_n: fall-off of the narrowing beyond the corners
    std::vector<int> weight_vertices;  //!< sparse weight field w_j
    std::vector<double> weight_values;
};

//! The head-fixed frame lip dimensions are measured in.
struct Frame {
    glm::dvec3 origin{0.0};
    glm::dvec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
};

//! Per-vertex labels used by trimming (G) and the skin mask (M).
struct VertexLabels {
    //! lower-lip weight lambda: 0 = upper face, 1 = lower face, in between only near the corners.
    std::vector<double> lower;
    //! vertices no muscle may move (mouth interior, eyes); the jaw still carries the interior.
    std::vector<unsigned char> excluded;
    //! rendering: 0 skin, 1 lip, 2 interior, 3 eye
    std::vector<unsigned char> region;
};

//! A vertex the lip cut duplicated: the copy (appended after the original vertices) takes the
//! lower-lip faces listed here.
struct LipCutVertex {
    int original = -1;
    std::vector<int> faces;
};

struct Rig {
    int version = kRigFormatVersion;
    std::string id;                      //!< e.g. the mesh file's stem
    std::string mesh_path;               //!< as given; relative paths are relative to the rig file
    LengthUnit unit;                     //!< the mesh file's unit
    int original_vertex_count = 0;       //!< vertices in the mesh file
    std::vector<LipCutVertex> lip_cut;   //!< copies appended by the cut, in order
    Landmarks landmarks;                 //!< on the cut mesh (lower-lip points on the copies)
    std::vector<int> lip_line_upper;     //!< inner-lip vertices, corner 60 to corner 64, upper arc
    std::vector<int> lip_line_lower;     //!< lower arc, corner 60 to corner 64
    Frame frame;
    double face_scale_mm = 0;            //!< s = |P36 - P45| at rest
    std::vector<LinearMuscle> linear;    //!< 24, in actuator id order 2..25
    Sphincter orbicularis;
    Jaw jaw;
    VertexLabels labels;                 //!< over the cut mesh

    //! The clamp range of an actuator id. \pre 0 <= id < kActuatorCount
    std::array<double, 2> clamp(int id) const;
};

//! Applies a rig's lip cut to a freshly read mesh (same file), so vertex ids match the rig.
//! \throw oris::InvalidInput when the mesh does not match the rig (vertex count, face ids).
Mesh apply_lip_cut(const Mesh& original, const Rig& rig);

}  // namespace oris::rig
