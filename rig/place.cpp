#include "rig/place.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include "rig/detail/triangle_bvh.h"
#include "rig/lip_regions.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/math.h"
#include "rig/vocab/text.h"
#include "rig/vocab/format.h"

namespace oris::rig {
namespace {

using glm::dvec3;

// ---- the canonical template, in Waters face units (docs/model.md 6.3 / 6.4) --------------------
// Landmarks of Waters' mesh used to map the template onto a face.
struct TemplateLandmark {
    int point;
    dvec3 waters;
};
constexpr double kWatersFaceScale = 6.182;  // |P36 - P45| on Waters' mesh
const TemplateLandmark kTemplateLandmarks[] = {
    {30, {0.000, 0.512, 9.855}},  {36, {-3.091, 2.634, 7.003}}, {45, {3.091, 2.634, 7.003}},
    {48, {-1.570, -2.221, 8.025}}, {54, {1.570, -2.221, 8.025}}, {51, {0.000, -1.830, 9.119}},
    {57, {0.000, -2.701, 9.005}},  {8, {0.000, -5.020, 8.360}},
};

// One muscle of a pair, as Waters' x < 0 ("Left_") member: the subject's RIGHT side.
struct TemplateMuscle {
    const char* base;  // name without side suffix
    dvec3 insertion, attachment;
    double fs, fe;     // Waters' fall-off start and finish (fs < 0: not a Waters muscle)
    double zone_deg;
    double clampv;     // Waters' clamp value (folded into the gain)
    double rf;         // project Rf for the added muscles (Waters units), else 0
    double gain_s;     // project gain in units of the face scale for the added muscles
    LipSide lip_side;
};

// Table order follows actuator ids 2..25 in pairs (l, r). Two entries differ from the sources, so
// that each speech function moves its own lip dimension by itself (Table 1): the depressor labii
// inserts nearer the lower-lip midline than docs/model.md 6.4 suggests, and the levator labii
// superioris inserts on the upper lip between philtrum and corner instead of at Waters'
// nasolabial point (Labi_Nasi), keeping Waters' attachment below the eye.
const TemplateMuscle kTemplate[] = {
    // added by the project (docs/model.md 6.4); gains are design values, see README
    {"risorius", {-1.75, -2.35, 7.95}, {-3.60, -2.60, 5.60}, -1, 0, 30, 0, 3.9, 0.06, LipSide::Both},
    {"depressor_labii", {-0.40, -2.95, 8.85}, {-1.20, -5.00, 8.10}, -1, 0, 35, 0, 3.6, 0.06, LipSide::Lower},
    {"levator_labii_superioris", {-0.90, -1.45, 8.90}, {-1.560, 1.887, 7.332}, 0.1, 5.2, 35, 3.0, 0, 0, LipSide::Upper},
    {"zygomatic_major", {-1.570, -2.221, 7.820}, {-3.805, 0.868, 6.600}, 0.1, 4.8, 45, 1.0, 0, 0, LipSide::Both},
    {"triangularis", {-1.570, -2.221, 8.025}, {-2.559, -4.277, 5.351}, 0.3, 4.5, 65, 1.0, 0, 0, LipSide::Both},
    {"levator_labii_alaeque_nasi", {-1.002, 0.217, 8.462}, {-0.638, 2.084, 7.661}, 0.1, 4.5, 35, 1.0, 0, 0, LipSide::Upper},
    {"frontalis_inner", {-0.487, 3.639, 8.101}, {-0.354, 6.247, 7.229}, 0.1, 3.6, 35, 4.0, 0, 0, LipSide::Upper},
    {"frontalis_middle", {-2.381, 3.830, 8.000}, {-2.244, 6.363, 6.969}, 0.1, 3.7, 65, 0.5, 0, 0, LipSide::Upper},
    {"frontalis_outer", {-3.095, 3.970, 7.895}, {-3.639, 5.648, 5.945}, 0.1, 3.5, 45, 2.5, 0, 0, LipSide::Upper},
    {"corrugator", {-1.170, 4.658, 7.356}, {0.000, 3.262, 8.208}, 0.5, 3.0, 45, 3.0, 0, 0, LipSide::Upper},
    {"secondary_frontalis", {-0.584, 3.052, 8.055}, {-0.991, 4.862, 8.093}, 0.1, 4.8, 45, 1.0, 0, 0, LipSide::Upper},
    // The mentalis raises the chin skin and pushes the lower lip up (AU 17). A pulling muscle from
    // its bony origin (behind the lower lip) would move the lip back, so its attachment is the point
    // the lower lip rises toward, above the lip line (the upper lip is trimmed off by the lower side),
    // and it inserts below the lower lip's border: the lower lip and the chin move up together.
    {"mentalis", {-0.35, -3.05, 8.90}, {-0.30, -1.50, 9.00}, -1, 0, 60, 0, 6.0, 0.03, LipSide::Lower},
};
// The default template's gains, in units of the face scale, calibrated on the ICT Face Model's
// light-stage shapes with the ARKit map (`oris rig calibrate`, docs/model.md 6.6; samples/ict).
// In kTemplate order; 0 = no matching shape, the gain stays Waters' (capped) or the design value.
constexpr double kCalibratedGainFaceScale[] = {
    0.1404,  // risorius (mouthStretch)
    0.0657,  // depressor labii (mouthLowerDown)
    0.0745,  // levator labii superioris (mouthUpperUp)
    0.1843,  // zygomatic major (mouthSmile)
    0.0451,  // triangularis (mouthFrown)
    0.1739,  // LLSAN (noseSneer)
    0.1030,  // frontalis inner (browInnerUp)
    0.0,     // frontalis middle: no matching shape
    0.1285,  // frontalis outer (browOuterUp)
    0.1046,  // corrugator (browDown)
    0.0,     // secondary frontalis: no matching shape
    0.0632,  // mentalis (mouthShrugLower)
};
static_assert(std::size(kCalibratedGainFaceScale) == std::size(kTemplate));
// Waters' gains at c = clampv are large for some muscles (up to 0.28 s for the angular
// depressor, a corner drop of a quarter of the eye distance); cap them to keep poses plausible.
constexpr double kMaxGainFaceScale = 0.10;
constexpr double kOvershootMargin = 0.60;  // gain < 0.60 Rs < 0.64 Rs (docs/model.md 2.3)
constexpr double kCornerRadiusFaceScale = 0.05;  // G ramps within 0.05 s of the corners
constexpr dvec3 kWatersJawPivot{0.0, -1.0, 2.0};
// The sphincter's and jaw's template values in face-scale units (docs/model.md 3, 4).
// Calibrated like the gains (docs/model.md 6.6); before calibration: k_in 1, k_pr 0.07 s, no
// plateau, kappa 1/2 (the label), no narrowing, 20 degrees.
constexpr double kSphincterDrawGain = 0.1422;
constexpr double kSphincterProtrusionFaceScale = 0.1021;
constexpr double kSphincterPlateau = 0.844;
constexpr double kSphincterProtrusionTilt = 0.0786;
constexpr double kJawCornerWeight = 0.603;
constexpr double kJawNarrowingFaceScale = 0.0190;
constexpr double kJawNarrowingRadiusFaceScale = 0.25;
constexpr double kJawCornerRadiusFaceScale = 0.10;  // the outer corners' share of the jaw (docs/model.md 4)

// ---- similarity transform (Umeyama) and Shepard correction --------------------------------
struct Similarity {
    glm::dmat3 R{1.0};
    double scale = 1.0;
    dvec3 t{0.0};
    dvec3 operator()(const dvec3& p) const { return scale * (R * p) + t; }
};

// Jacobi eigen-decomposition of a symmetric 4x4 (Horn's quaternion method for the rotation).
void jacobi4(double A[4][4], double V[4][4]) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) V[i][j] = i == j ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 64; ++sweep) {
        double off = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) off += A[i][j] * A[i][j];
        if (off < 1e-24) break;
        for (int p = 0; p < 4; ++p)
            for (int q = p + 1; q < 4; ++q) {
                if (std::abs(A[p][q]) < 1e-300) continue;
                const double theta = (A[q][q] - A[p][p]) / (2 * A[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
                const double c = 1 / std::sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 4; ++k) {
                    const double akp = A[k][p], akq = A[k][q];
                    A[k][p] = c * akp - s * akq;
                    A[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 4; ++k) {
                    const double apk = A[p][k], aqk = A[q][k];
                    A[p][k] = c * apk - s * aqk;
                    A[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 4; ++k) {
                    const double vkp = V[k][p], vkq = V[k][q];
                    V[k][p] = c * vkp - s * vkq;
                    V[k][q] = s * vkp + c * vkq;
                }
            }
    }
}

Similarity fit_similarity(const std::vector<dvec3>& src, const std::vector<dvec3>& dst) {
    dvec3 cs(0.0), cd(0.0);
    for (std::size_t i = 0; i < src.size(); ++i) {
        cs += src[i];
        cd += dst[i];
    }
    cs /= static_cast<double>(src.size());
    cd /= static_cast<double>(dst.size());
    double S[3][3] = {};
    double ss = 0, sd = 0;
    for (std::size_t i = 0; i < src.size(); ++i) {
        const dvec3 a = src[i] - cs, b = dst[i] - cd;
        ss += glm::dot(a, a);
        sd += glm::dot(b, b);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) S[r][c] += a[r] * b[c];
    }
    double N[4][4] = {
        {S[0][0] + S[1][1] + S[2][2], S[1][2] - S[2][1], S[2][0] - S[0][2], S[0][1] - S[1][0]},
        {S[1][2] - S[2][1], S[0][0] - S[1][1] - S[2][2], S[0][1] + S[1][0], S[2][0] + S[0][2]},
        {S[2][0] - S[0][2], S[0][1] + S[1][0], -S[0][0] + S[1][1] - S[2][2], S[1][2] + S[2][1]},
        {S[0][1] - S[1][0], S[2][0] + S[0][2], S[1][2] + S[2][1], -S[0][0] - S[1][1] + S[2][2]}};
    double V[4][4];
    jacobi4(N, V);
    int best = 0;
    for (int i = 1; i < 4; ++i)
        if (N[i][i] > N[best][best]) best = i;
    const double w = V[0][best], x = V[1][best], y = V[2][best], z = V[3][best];
    glm::dmat3 R;  // column-major: R[col][row]
    R[0][0] = w * w + x * x - y * y - z * z;
    R[1][0] = 2 * (x * y - w * z);
    R[2][0] = 2 * (x * z + w * y);
    R[0][1] = 2 * (x * y + w * z);
    R[1][1] = w * w - x * x + y * y - z * z;
    R[2][1] = 2 * (y * z - w * x);
    R[0][2] = 2 * (x * z - w * y);
    R[1][2] = 2 * (y * z + w * x);
    R[2][2] = w * w - x * x - y * y + z * z;
    Similarity T;
    T.R = R;
    T.scale = std::sqrt(sd / ss);
    T.t = cd - T.scale * (R * cs);
    return T;
}

struct TemplateMap {
    Similarity T;
    std::vector<dvec3> src;       // Waters landmarks
    std::vector<dvec3> residual;  // target - T(src)
    dvec3 operator()(const dvec3& q) const {
        // Shepard interpolation of the landmark residuals: exact at the landmarks, a weighted
        // mean of them elsewhere (never extrapolates beyond the largest residual).
        const double eps2 = std::pow(0.02 * kWatersFaceScale, 2);
        dvec3 num(0.0);
        double den = 0;
        for (std::size_t i = 0; i < src.size(); ++i) {
            const double d2 = glm::dot(q - src[i], q - src[i]);
            const double w = 1.0 / (d2 * d2 + eps2 * eps2);
            num += w * residual[i];
            den += w;
        }
        return T(q) + num / den;
    }
};

// ---- surface queries ---------------------------------------------------------------------
struct Surface {
    const Mesh& mesh;
    std::vector<std::array<int, 3>> tris;  // skin triangles only

    dvec3 closest(const dvec3& p) const {
        double best = std::numeric_limits<double>::infinity();
        dvec3 out = p;
        for (const auto& t : tris) {
            const dvec3 q = detail::closest_on_triangle(p, mesh.positions[static_cast<std::size_t>(t[0])],
                                                mesh.positions[static_cast<std::size_t>(t[1])],
                                                mesh.positions[static_cast<std::size_t>(t[2])]);
            const double d = glm::dot(q - p, q - p);
            if (d < best) {
                best = d;
                out = q;
            }
        }
        return out;
    }
    //! Largest t with p + t*dir on the surface (Moller-Trumbore), if any.
    std::optional<double> front_hit(const dvec3& p, const dvec3& dir) const {
        std::optional<double> best;
        for (const auto& t : tris) {
            const dvec3 a = mesh.positions[static_cast<std::size_t>(t[0])];
            const dvec3 e1 = mesh.positions[static_cast<std::size_t>(t[1])] - a;
            const dvec3 e2 = mesh.positions[static_cast<std::size_t>(t[2])] - a;
            const dvec3 h = glm::cross(dir, e2);
            const double det = glm::dot(e1, h);
            if (std::abs(det) < 1e-14) continue;
            const dvec3 s = p - a;
            const double u = glm::dot(s, h) / det;
            if (u < 0 || u > 1) continue;
            const dvec3 q = glm::cross(s, e1);
            const double v = glm::dot(dir, q) / det;
            if (v < 0 || u + v > 1) continue;
            const double tt = glm::dot(e2, q) / det;
            if (!best || tt > *best) best = tt;
        }
        return best;
    }
};

}  // namespace

std::vector<int> read_vertex_loop(const std::string& path) {
    std::vector<int> loop;
    for_each_line(path, "cannot open lip-line file", [&](std::string line, int line_no) {
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        std::istringstream ss(line);
        std::string tok;
        while (ss >> tok) {
            std::size_t used = 0;
            int v = -1;
            try {
                v = std::stoi(tok, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != tok.size() || v < 0)
                throw InvalidInput(path + ":" + std::to_string(line_no) +
                                   ": expected a zero-based vertex index, got '" + tok + "'");
            loop.push_back(v);
        }
    });
    if (loop.empty()) throw InvalidInput(path + ": no vertex indices");
    return loop;
}

JawWeightField::JawWeightField(const Rig& rig, const Mesh& rest)
    : frame_(rig.frame), centre_(rig.orbicularis.centre), pivot_(rig.jaw.pivot), s_(rig.face_scale_mm) {
    const auto& lm = rig.landmarks;
    auto P = [&](int point) { return rest.positions[static_cast<std::size_t>(lm[point])]; };
    xj_ = (lm.has(lm68::kJawR) && lm.has(lm68::kJawL))
              ? 0.5 * std::abs(glm::dot(P(lm68::kJawL) - P(lm68::kJawR), frame_.x))
              : 0.6 * s_;
    chin_ = P(lm68::kChin);
    corner_r_ = P(lm68::kOuterCornerR);
    corner_l_ = P(lm68::kOuterCornerL);
}

double JawWeightField::corner_proximity(const glm::dvec3& p) const {
    const double d = std::min(glm::length(p - corner_r_), glm::length(p - corner_l_));
    return 1.0 - smoothstep(0.0, kJawCornerRadiusFaceScale * s_, d);
}

double JawWeightField::falloff(const glm::dvec3& p) const {
    const double x = std::abs(glm::dot(p - centre_, frame_.x));
    const double lateral = std::cos(std::numbers::pi / 2 * std::min(1.0, x / xj_));
    const double below_chin = glm::dot(chin_ - p, frame_.y);
    const double fade = 1.0 - smoothstep(0.0, 0.3 * s_, below_chin);
    const double front = smoothstep(0.0, 0.3 * s_, glm::dot(p - pivot_, frame_.z));
    return lateral * fade * front;
}

double JawWeightField::carried(double lower, double corner_proximity, double kappa) {
    // The label is 1/2 at the corners; the jaw's corner weight kappa replaces that value
    // (piecewise linear in the label, so 0 and 1 stay 0 and 1).
    const double label = lower <= 0.5 ? 2 * kappa * lower : kappa + (1 - kappa) * (2 * lower - 1);
    return std::max(label, kappa * corner_proximity);
}

void compute_jaw_weights(Rig& rig, const Mesh& mesh) {
    auto& jaw = rig.jaw;
    const JawWeightField field(rig, mesh);
    jaw.weight_vertices.clear();
    jaw.weight_values.clear();
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        const double lower = rig.labels.lower[static_cast<std::size_t>(v)];
        const glm::dvec3& p = mesh.positions[static_cast<std::size_t>(v)];
        const double near_corner = field.corner_proximity(p);
        if (lower <= 0 && near_corner <= 0) continue;
        if (rig.labels.region[static_cast<std::size_t>(v)] == 3) continue;  // never the eyes
        const double w = JawWeightField::carried(lower, near_corner, jaw.corner_weight) * field.falloff(p);
        if (w > 1e-9) {
            jaw.weight_vertices.push_back(v);
            jaw.weight_values.push_back(std::min(1.0, w));
        }
    }
}

Placement place_rig(const Mesh& input, const Landmarks& landmarks, const PlaceOptions& options) {
    const std::string& lm_where = options.landmarks_name;
    validate_landmarks(landmarks, input.vertex_count(), lm_where);
    Placement out;
    Rig& rig = out.rig;
    Landmarks lm = landmarks;
    Mesh mesh = input;
    auto P = [&](int point) { return mesh.positions[static_cast<std::size_t>(lm[point])]; };

    // 1. Head frame: x along the eye corners (toward the subject's left), y the mesh's up made
    //    orthogonal to x, z = x cross y out of the face (docs/model.md 0.1: meshes are +y up, +z
    //    forward; the eye line only takes out roll and yaw).
    Frame fr;
    const dvec3 eyes = 0.5 * (P(36) + P(45));
    const dvec3 mouth = 0.5 * (P(48) + P(54));
    const double s = glm::length(P(45) - P(36));
    if (!(s > 0)) throw InvalidInput(lm_where + ": eye corners 36 and 45 coincide");
    fr.x = glm::normalize(P(45) - P(36));
    dvec3 up(0.0, 1.0, 0.0);
    up -= glm::dot(up, fr.x) * fr.x;
    if (glm::length(up) < 0.5)
        throw InvalidInput(lm_where + ": the eye corners 36 -> 45 run along the mesh's y axis; the mesh must be "
                           "+y up with the face toward +z");
    fr.y = glm::normalize(up);
    fr.z = glm::cross(fr.x, fr.y);
    fr.origin = mouth;
    if (glm::dot(eyes - mouth, fr.y) < 0.2 * s)
        throw InvalidInput(lm_where + ": the eyes (36, 45) are not above the mouth (48, 54) along +y; the mesh "
                           "must be +y up with the face toward +z");
    if (glm::dot(P(30) - eyes, fr.z) <= 0)
        throw InvalidInput(lm_where + ": the nose tip (30) is not in front of the eyes along +z; is the mesh "
                           "facing -z, or are left and right swapped (36/45, 48/54)?");
    rig.frame = fr;
    rig.face_scale_mm = s;

    // 2. The lip line; cut it open where the lips are fused.
    std::optional<std::vector<int>> loop = options.lip_line;
    LipLine line = find_lip_line(mesh, lm, fr, loop);
    if (line.fused) {
        rig.lip_cut = cut_lip_line(mesh, line, lm, fr);
        out.notes.push_back("lips fused along " + std::to_string(rig.lip_cut.size()) +
                            " vertices: cut open, copies appended as vertices " +
                            std::to_string(input.vertex_count()) + ".." +
                            std::to_string(mesh.vertex_count() - 1));
    }
    rig.lip_line_upper = line.upper;
    rig.lip_line_lower = line.lower;
    rig.labels = label_vertices(mesh, line, lm, fr, kCornerRadiusFaceScale * s);
    {
        int interior = 0;
        for (auto r : rig.labels.region) interior += r == 2;
        out.notes.push_back("lip line: " + std::to_string(line.upper.size()) + " upper and " +
                            std::to_string(line.lower.size()) + " lower vertices; " +
                            std::to_string(interior) + " mouth-interior vertices");
    }

    // 3. Template map from Waters' face onto this one.
    TemplateMap map;
    std::vector<dvec3> dst;
    for (const auto& tl : kTemplateLandmarks) {
        map.src.push_back(tl.waters);
        dst.push_back(P(tl.point));
    }
    map.T = fit_similarity(map.src, dst);
    for (std::size_t i = 0; i < dst.size(); ++i) map.residual.push_back(dst[i] - map.T(map.src[i]));
    const double mm_per_unit = map.T.scale;
    {
        double worst = 0;
        for (const auto& r : map.residual) worst = std::max(worst, glm::length(r));
        out.notes.push_back("template: " + fixed(mm_per_unit, 3) + " mm per Waters unit; landmark residual "
                            "before correction up to " + fixed(worst, 3) + " mm");
    }

    Surface skin{mesh, {}};
    for (const auto& t : triangulate(mesh))
        if (!rig.labels.excluded[static_cast<std::size_t>(t[0])] &&
            !rig.labels.excluded[static_cast<std::size_t>(t[1])] &&
            !rig.labels.excluded[static_cast<std::size_t>(t[2])])
            skin.tris.push_back(t);

    // 4. Linear muscles, ids 2..25 as (l, r) pairs.
    for (std::size_t ti = 0; ti < std::size(kTemplate); ++ti) {
        const auto& tm = kTemplate[ti];
        for (int side = 0; side < 2; ++side) {  // 0: left (x > 0, mirrored), 1: right (template)
            const dvec3 flip = side == 0 ? dvec3(-1, 1, 1) : dvec3(1, 1, 1);
            LinearMuscle m;
            m.name = std::string(tm.base) + (side == 0 ? "_l" : "_r");
            m.side = side == 0 ? Side::Left : Side::Right;
            m.insertion = skin.closest(map(tm.insertion * flip));
            m.attachment = map(tm.attachment * flip);
            // Keep the attachment below the skin (bone lies under it).
            const double depth = 0.02 * s;
            if (auto t = skin.front_hit(m.attachment, fr.z); t && *t < depth)
                m.attachment += (*t - depth) * fr.z;
            m.zone_deg = tm.zone_deg;
            const double rs = glm::length(m.insertion - m.attachment);
            m.falloff_start_mm = rs;
            const double fe = (tm.fs >= 0 ? tm.fe : tm.rf) * mm_per_unit;
            m.falloff_finish_mm = fe > rs ? fe : 1.5 * rs;
            double gain;
            if (tm.fs >= 0) {  // Waters' code value at the insertion with c = clampv (docs/model.md 2.3)
                const double rs_w = glm::length(tm.insertion - tm.attachment);
                const double rho = rs_w < tm.fs ? 1.0
                                                : std::cos(std::numbers::pi / 2 * (rs_w - tm.fs) / (tm.fe - tm.fs));
                gain = tm.clampv * (1 / std::cos(tm.zone_deg * std::numbers::pi / 180) - 1) * rho * rs_w *
                       (s / kWatersFaceScale);
            } else {
                gain = tm.gain_s * s;
            }
            gain = kCalibratedGainFaceScale[ti] > 0 ? std::min(kCalibratedGainFaceScale[ti] * s, kOvershootMargin * rs)
                                                    : std::min({gain, kMaxGainFaceScale * s, kOvershootMargin * rs});
            m.gain_mm = gain;
            m.clamp = {0.0, 1.0};
            m.lip_side = tm.lip_side;
            rig.linear.push_back(m);
        }
    }

    // 5. Orbicularis oris: ellipsoid about the lip-contact midpoint, on the face axes.
    const double w0 = glm::length(P(54) - P(48));
    const double hout0 = glm::dot(P(51) - P(57), fr.y);
    if (!(hout0 > 0))
        throw InvalidInput(lm_where + ": the upper lip top (51) is not above the lower lip bottom (57)");
    auto& oo = rig.orbicularis;
    oo.centre = 0.5 * (P(62) + P(66));
    oo.semi_axes = {0.7 * w0, 0.75 * hout0, 0.5 * w0};
    oo.shield_mm = oo.semi_axes.y;
    oo.draw_gain = kSphincterDrawGain;
    oo.protrusion_mm = kSphincterProtrusionFaceScale * s;
    oo.plateau = kSphincterPlateau;
    oo.protrusion_tilt = kSphincterProtrusionTilt;
    oo.clamp = {0.0, 1.0};

    // 6. Jaw: pivot from the template, axis along x; weight = lower side x lateral fall-off,
    //    fading out below the chin and behind the pivot.
    rig.landmarks = lm;
    auto& jaw = rig.jaw;
    jaw.pivot = map(kWatersJawPivot);
    jaw.axis = fr.x;
    jaw.max_angle_deg = options.jaw_max_angle_deg;
    jaw.clamp = {0.0, 1.0};
    jaw.corner_weight = kJawCornerWeight;
    jaw.narrowing_mm = kJawNarrowingFaceScale * s;
    jaw.narrowing_radius_mm = kJawNarrowingRadiusFaceScale * s;
    compute_jaw_weights(rig, mesh);
    // Closing range: a face modelled with its lips apart gets a jaw minimum below rest at which
    // the inner midline gap (openness, P62 - P66) just closes, so bilabials can close on it.
    {
        const dvec3 k = glm::normalize(jaw.axis);
        auto weight_of = [&](int v) {
            for (std::size_t i = 0; i < jaw.weight_vertices.size(); ++i)
                if (jaw.weight_vertices[i] == v) return jaw.weight_values[i];
            return 0.0;
        };
        auto rotated = [&](int v, double c) {
            const dvec3 p0 = mesh.positions[static_cast<std::size_t>(v)];
            const double phi = c * jaw.max_angle_deg * std::numbers::pi / 180 * weight_of(v);
            const dvec3 r = p0 - jaw.pivot;
            return jaw.pivot + r * std::cos(phi) + glm::cross(k, r) * std::sin(phi) +
                   k * (glm::dot(k, r) * (1 - std::cos(phi)));
        };
        auto openness = [&](double c) {
            return glm::dot(rotated(lm[lm68::kInnerTop], c) - rotated(lm[lm68::kInnerBottom], c), fr.y);
        };
        constexpr double kMostClosing = -0.5;  // 10 degrees at the default range
        if (openness(0.0) > 0 && openness(kMostClosing) < 0) {
            double lo = kMostClosing, hi = 0.0;  // openness(lo) < 0 < openness(hi)
            for (int it = 0; it < 60; ++it) {
                const double mid = 0.5 * (lo + hi);
                (openness(mid) < 0 ? lo : hi) = mid;
            }
            jaw.clamp[0] = hi;  // the least closing value with the gap shut (to 1e-15)
        } else if (openness(0.0) > 0) {
            jaw.clamp[0] = kMostClosing;
        }
        out.notes.push_back("jaw: closes the rest gap of " + fixed(openness(0.0), 3) + " mm at c = " +
                            fixed(jaw.clamp[0], 3));
    }
    out.notes.push_back("jaw: pivot " + fixed(glm::dot(jaw.pivot - oo.centre, fr.y), 3) + " mm above and " +
                        fixed(-glm::dot(jaw.pivot - oo.centre, fr.z), 3) + " mm behind the lip centre; " +
                        std::to_string(jaw.weight_vertices.size()) + " weighted vertices");

    rig.id = options.id;
    rig.mesh_path = options.mesh_path;
    rig.unit = input.unit;
    rig.original_vertex_count = input.vertex_count();
    rig.landmarks = lm;
    out.mesh = std::move(mesh);
    return out;
}

}  // namespace oris::rig
