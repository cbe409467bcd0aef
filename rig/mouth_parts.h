#pragma once
//! \file Teeth, gums, tongue and eyeballs placed on a rigged face from its landmarks.
//!
//! The parts are real geometry (the ICT Face Model's, samples/mouth_parts/), registered to the
//! face: the mouth parts by the inner upper lip P62, the face scale and the mouth width, with
//! the upper incisor edge on the rig's teeth line (kTeethShowFraction below P62) and set back
//! until no lip or skin vertex is inside a tooth; each eyeball by its two eye corners.
//!
//! Posing: the upper teeth and gum are fixed to the skull; the lower teeth, gum and tongue turn
//! with the jaw exactly (the rig's jaw rotation at weight 1); the tongue has four postures of its
//! own, linear in their contractions like the muscles (a sparse displacement basis each, in the
//! jaw's frame, applied before the jaw turns). The eyes look ahead.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "rig/deform.h"
#include "rig/mesh.h"
#include "rig/rig.h"
#include "rig/vocab/muscles.h"

namespace oris::rig {

enum class PartKind : std::uint8_t { UpperTeeth, LowerTeeth, UpperGum, LowerMouth, Sclera, Iris };
inline constexpr int kPartKindCount = 6;
//! Group names in the parts OBJ, by PartKind ("lower_mouth": lower gum, floor and tongue).
inline constexpr std::array<std::string_view, kPartKindCount> kPartKindNames = {
    "upper_teeth", "lower_teeth", "upper_gum", "lower_mouth", "sclera", "iris"};

//! The tongue postures (docs/model.md has no tongue; these are oris's): tip up to the alveolar
//! ridge (/l t d n/), tip between the incisors (/th dh/), back raised to the palate (/k g/), the
//! whole tongue low (open vowels). Contractions 0..1.
inline constexpr int kTongueActuatorCount = 4;
inline constexpr std::array<std::string_view, kTongueActuatorCount> kTongueActuatorNames = {
    "tongue_tip_up", "tongue_dental", "tongue_back_up", "tongue_low"};
enum TongueActuator { kTongueTipUp = 0, kTongueDental = 1, kTongueBackUp = 2, kTongueLow = 3 };
using TongueActivations = std::array<double, kTongueActuatorCount>;

//! The iris seen through the cornea: a cap of this half-angle about the gaze, seen from the
//! eyeball's centre (an adult iris is ~11.8 mm across on a ~24 mm eyeball: asin(5.9 / 12)).
inline constexpr double kIrisHalfAngleDeg = 29.5;

//! The upper incisor edge sits this fraction of the face scale below the resting inner upper lip
//! P62 (~2 mm on an adult face): the same line the library's /f v/ check uses.
inline constexpr double kTeethShowFraction = 0.025;
//! Lip and skin vertices keep at least this far outside every tooth (mm).
inline constexpr double kLipClearanceMm = 0.5;

//! The parts as read from the asset, in mm, in the asset face's axes (+y up, +z forward).
struct PartsAsset {
    std::vector<glm::dvec3> positions;
    std::vector<std::array<int, 3>> triangles;
    std::vector<PartKind> kind;        //!< per vertex
    std::vector<int> side;             //!< per vertex: +1 subject's left eye, -1 right, 0 mouth
    std::array<glm::dvec3, 68> landmarks{};  //!< the asset face's iBUG landmarks
    std::string source;
};

//! Reads a parts OBJ (samples/mouth_parts/ict_mouth_parts.obj): `v`, `f` (polygons are fanned),
//! `g <group>` with the kPartKindNames (eyes as sclera_l/sclera_r/iris_l/iris_r) and the 68
//! `# landmark i x y z` comment lines; `unit` is the file's unit.
//! \throw oris::IoError / oris::InvalidInput naming file and line.
PartsAsset read_parts_asset(const std::filesystem::path& path, LengthUnit unit);

//! The bundled asset's path under a samples folder.
std::filesystem::path bundled_parts_asset(const std::filesystem::path& samples);

//! Parts placed on one face, at rest, in the rig's millimetres.
struct MouthParts {
    std::vector<glm::dvec3> rest;
    std::vector<std::array<int, 3>> triangles;
    std::vector<PartKind> kind;
    std::vector<unsigned char> jaw;  //!< 1: turns with the jaw (lower teeth, lower mouth)
    std::array<SparseBasis, kTongueActuatorCount> tongue;  //!< displacement at c = 1, mm
    glm::dvec3 upper_incisor_edge{0.0};  //!< midline, the lowest point of the upper incisors
    glm::dvec3 lower_incisor_edge{0.0};  //!< midline, the highest point of the lower incisors
    int tongue_tip = -1;                 //!< the tongue's most forward midline vertex
    double setback_mm = 0;  //!< how far behind the asset's own position placement set the teeth
};

//! Places `asset` on `face` (its rest mesh `rest`, the cut mesh). \throw oris::InvalidInput when
//! the asset lacks a part or the teeth cannot be set clear of the lips within one face scale.
MouthParts place_mouth_parts(const Rig& rig, const Mesh& rest, const PartsAsset& asset);

//! The parts posed with the face's contractions `a` (only the jaw moves them) and the tongue's.
std::vector<glm::dvec3> pose_mouth_parts(const MouthParts& parts,
                                         const Deformer& deformer,
                                         const Activations& a,
                                         const TongueActivations& tongue);

//! Cuts the sclera of eye `eye` (+1 / -1 in `side`, per vertex of `parts`) along the rim of the
//! iris cap, the points whose direction from `centre` lies within acos(cone) of `gaze`: triangles
//! inside the cap are dropped and those across its rim cut on it (a vertex where an edge crosses
//! the rim, shared by both triangles of the edge, appended to `parts` and `side`), so that the
//! iris shows through a round opening instead of one stepped along the sclera's triangles.
void cut_iris_cap(MouthParts& parts, std::vector<int>& side, int eye, const glm::dvec3& centre, const glm::dvec3& gaze,
                  double cone);

//! Where the ray from `o` along `dir` meets triangle (a, b, c): its distance in units of |dir|,
//! or -1 when it misses (or meets it at or behind `o`).
double ray_triangle(const glm::dvec3& o, const glm::dvec3& dir, const glm::dvec3& a, const glm::dvec3& b,
                    const glm::dvec3& c);

//! The signed distance (mm) from `p` to the closed surface of the parts of `kind` posed at
//! `posed`: negative inside. The nearest triangle's distance, signed by ray-crossing parity.
double signed_distance_to_parts(const MouthParts& parts,
                                const std::vector<glm::dvec3>& posed,
                                PartKind kind,
                                const glm::dvec3& p);

//! The deepest lip or skin vertex of the posed face inside the teeth: the smallest signed
//! distance over the face's lip and skin vertices near the mouth (mm; positive: clear).
struct Clearance {
    double mm = 0;
    int vertex = -1;  //!< the face vertex where it is smallest
};
Clearance lip_clearance(const MouthParts& parts,
                        const std::vector<glm::dvec3>& posed_parts,
                        const Rig& rig,
                        const std::vector<glm::dvec3>& posed_face);

}  // namespace oris::rig
