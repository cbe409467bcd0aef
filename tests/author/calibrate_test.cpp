// Calibration of a rig's parameters on example shapes (docs/model.md 6.6): the round trip on
// shapes posed by a rig with known, perturbed parameters, the map file, and the refusals.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "author/author_support.h"
#include "author/calibrate.h"
#include "rig/deform.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"
#include "rig/vocab/muscles.h"

namespace oris::author {
namespace {

constexpr double kRecoveredMm = 0.1;     // the issue's round-trip tolerance
constexpr double kRoundTripPrior = 1e-4; // a weak prior: the shapes alone determine the parameters

// Shapes of `face` posed by `rig` (same mesh) following `map`; free actuators get `free_value`.
ScanSet pose_shapes(const rig::RiggedFace& face, const rig::Rig& rig, const std::vector<ShapeRecipe>& map,
                    double free_value) {
    const rig::Deformer d(rig, face.mesh);
    ScanSet set;
    set.dir = "posed";
    for (const auto& r : map) {
        Activations a;
        for (const auto& [id, c] : r.held) a[id] = c;
        for (int id : r.free) a[id] = free_value;
        set.shapes.push_back({r.shape, {r.shape}, d.pose(a)});
    }
    std::sort(set.shapes.begin(), set.shapes.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
    return set;
}

class CalibrateRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(CalibrateRoundTrip, RecoversShapesPosedWithPerturbedParameters) {
    const auto& face = test::rigged(GetParam());
    const auto map = arkit_shape_map(face.rig);
    fit::RigAdjustment truth = fit::RigAdjustment::of(face.rig);
    for (int i = 0; i < kActuatorCount; ++i)
        truth.gain_scale[static_cast<std::size_t>(i)] = 0.8 + 0.05 * static_cast<double>(i % 7);
    truth.gain_scale[kOrbicularisOrisId] = 0.9;
    truth.protrusion_scale = 1.4;
    truth.plateau = 0.45;
    truth.corner_weight = 0.7;
    truth.narrowing_mm = 0.03 * face.rig.face_scale_mm;
    truth.protrusion_tilt = 0.3;
    const rig::Rig perturbed = fit::adjusted_rig(face.rig, face.mesh, truth);
    const ScanSet shapes = pose_shapes(face, perturbed, map, 0.2);

    fit::CalibrationOptions opt;
    opt.prior_weight = kRoundTripPrior;
    const auto cal = calibrate_on_shapes(face, shapes, map, opt);
    ASSERT_EQ(cal.shapes.size(), map.size());
    const rig::Deformer d(cal.rig, face.mesh);
    double worst = 0;
    std::string where;
    for (std::size_t e = 0; e < cal.shapes.size(); ++e) {
        const auto posed = d.pose(cal.result.contractions[e]);
        const auto& target = shapes.find(cal.shapes[e])->positions;
        for (int k = 0; k < lm68::kCount; ++k) {
            if (!face.rig.landmarks.has(k)) continue;
            const auto v = static_cast<std::size_t>(face.rig.landmarks[k]);
            const double err = glm::length(posed[v] - target[v]);
            if (err > worst) {
                worst = err;
                where = cal.shapes[e] + " landmark " + std::to_string(k);
            }
        }
        EXPECT_LE(cal.result.rms_after_mm[e], cal.result.rms_before_mm[e] + kRecoveredMm) << cal.shapes[e];
    }
    EXPECT_LT(worst, kRecoveredMm) << "worst at " << where << "; plateau " << cal.result.adjustment.plateau
                                   << " (truth " << truth.plateau << "), corner weight "
                                   << cal.result.adjustment.corner_weight << " (" << truth.corner_weight << ")";
    // The parameters that shape the landmarks are recovered too.
    EXPECT_NEAR(cal.result.adjustment.narrowing_mm, truth.narrowing_mm, 0.1);
    EXPECT_NEAR(cal.result.adjustment.gain_scale[kJawId], truth.gain_scale[kJawId], 0.02);
    EXPECT_NEAR(cal.result.adjustment.protrusion_tilt, truth.protrusion_tilt, 0.05);
}

// RMS landmark motion of `positions` against the rest mesh over the landmarks `moved` selects.
double rms_motion(const rig::RiggedFace& face, const std::vector<glm::dvec3>& positions, const std::vector<int>& moved) {
    double s = 0;
    for (int v : moved) {
        const auto i = static_cast<std::size_t>(v);
        s += glm::dot(positions[i] - face.mesh.positions[i], positions[i] - face.mesh.positions[i]);
    }
    return std::sqrt(s / static_cast<double>(moved.size()));
}

TEST(CalibrateMagnitude, AnExampleOffItsMuscleDirectionGetsItsMotionNotItsProjection) {
    // The example is the zygomatic's own motion plus as much again at right angles to it at every
    // landmark: positions alone keep the gain (the projection), the magnitude term raises it toward
    // the example's RMS motion (docs/model.md 6.6).
    const auto& face = test::rigged("mediapipe");
    const int id = find_actuator("zygomatic_major_l")->value;
    const std::vector<ShapeRecipe> map = {{"mouthSmile_L", {{id, 1.0}}, {}}};
    const rig::Deformer d(face.rig, face.mesh);
    Activations a;
    a[id] = 1.0;
    ScanSet set;
    set.dir = "posed";
    set.shapes.push_back({"mouthSmile_L", {"mouthSmile_L"}, d.pose(a)});
    std::vector<int> moved;
    double largest = 0;
    for (int k = 0; k < lm68::kCount; ++k)
        if (face.rig.landmarks.has(k)) {
            const auto v = static_cast<std::size_t>(face.rig.landmarks[k]);
            auto& p = set.shapes[0].positions[v];
            const glm::dvec3 m = p - face.mesh.positions[v];
            p += glm::cross(face.rig.frame.z, m);  // same length, at right angles in the face plane
            largest = std::max(largest, glm::length(m));
        }
    for (int k = 0; k < lm68::kCount; ++k)
        if (face.rig.landmarks.has(k)) {
            const auto v = face.rig.landmarks[k];
            const auto i = static_cast<std::size_t>(v);
            if (glm::length(set.shapes[0].positions[i] - face.mesh.positions[i]) >= 0.25 * std::sqrt(2.0) * largest)
                moved.push_back(v);
        }
    ASSERT_FALSE(moved.empty());
    const double example = rms_motion(face, set.shapes[0].positions, moved);

    fit::CalibrationOptions positions_only;
    positions_only.prior_weight = kRoundTripPrior;
    positions_only.magnitude_weight = 0;
    fit::CalibrationOptions with_magnitude = positions_only;
    with_magnitude.magnitude_weight = 3.0;
    const auto p = calibrate_on_shapes(face, set, map, positions_only);
    const auto m = calibrate_on_shapes(face, set, map, with_magnitude);
    EXPECT_NEAR(p.result.adjustment.gain_scale[static_cast<std::size_t>(id)], 1.0, 0.02) << "the projection";
    const double ratio_p = rms_motion(face, rig::Deformer(p.rig, face.mesh).pose(a), moved) / example;
    const double ratio_m = rms_motion(face, rig::Deformer(m.rig, face.mesh).pose(a), moved) / example;
    EXPECT_LT(ratio_p, 0.75);  // about 1 / sqrt 2
    EXPECT_GT(ratio_m, 0.8);
    EXPECT_LE(ratio_m, 1.0 + 1e-6);  // the position residual still pulls the other way
    // A heavier magnitude weight brings the motion nearer the example's.
    fit::CalibrationOptions heavier = with_magnitude;
    heavier.magnitude_weight = 30.0;
    const auto h = calibrate_on_shapes(face, set, map, heavier);
    const double ratio_h = rms_motion(face, rig::Deformer(h.rig, face.mesh).pose(a), moved) / example;
    EXPECT_GT(ratio_h, ratio_m);
    EXPECT_LE(ratio_h, 1.0 + 1e-6);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, CalibrateRoundTrip, ::testing::Values("mediapipe", "makehuman"),
                         [](const auto& p) { return std::string(p.param); });

struct TempFile {
    std::filesystem::path path;
    explicit TempFile(const std::string& text) {
        path = std::filesystem::temp_directory_path() /
               ("oris_map_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".json");
        std::ofstream(path) << text;
    }
    ~TempFile() { std::filesystem::remove(path); }
};

std::string error_of(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const InvalidInput& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ShapeMap, RefusesAnUnknownMuscleNamingFileShapeAndName) {
    const auto& face = test::rigged("mediapipe");
    TempFile f(R"({"format": "oris-shape-map", "version": 1, "shapes": {"mouthSmile_L": {"zygomatic_majr": 1}}})");
    const std::string msg = error_of([&] { (void)read_shape_map(f.path, face.rig); });
    EXPECT_NE(msg.find(f.path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("mouthSmile_L"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'zygomatic_majr' is not a muscle"), std::string::npos) << msg;
}

TEST(ShapeMap, RefusesValuesOutOfRangeAndActuatorsNamedTwice) {
    const auto& face = test::rigged("mediapipe");
    TempFile a(R"({"format": "oris-shape-map", "version": 1, "shapes": {"jawOpen": {"jaw": 3}}})");
    EXPECT_NE(error_of([&] { (void)read_shape_map(a.path, face.rig); }).find("outside"), std::string::npos);
    TempFile b(R"({"format": "oris-shape-map", "version": 1, "shapes": {"x": {"risorius": 1, "risorius_l": "free"}}})");
    EXPECT_NE(error_of([&] { (void)read_shape_map(b.path, face.rig); }).find("named twice"), std::string::npos);
    TempFile c(R"({"format": "oris-shape-map", "version": 1, "shapes": {"x": {"jaw": "loose"}}})");
    EXPECT_NE(error_of([&] { (void)read_shape_map(c.path, face.rig); }).find("\"free\""), std::string::npos);
    TempFile d(R"({"format": "oris-rig", "version": 1})");
    EXPECT_NE(error_of([&] { (void)read_shape_map(d.path, face.rig); }).find("format"), std::string::npos);
}

TEST(ShapeMap, RefusesAShapeTheSetDoesNotHave) {
    const auto& face = test::rigged("mediapipe");
    ScanSet set;
    set.dir = "somewhere";
    set.shapes.push_back({"jawOpen", {"jawOpen"}, face.mesh.positions});
    std::vector<ShapeRecipe> map = {{"mouthFunnel", {{kOrbicularisOrisId, 1.0}}, {}}};
    const std::string msg = error_of([&] { (void)calibrate_on_shapes(face, set, map); });
    EXPECT_NE(msg.find("'mouthFunnel' is not a shape in somewhere"), std::string::npos) << msg;
}

TEST(ShapeMap, TheBundledArkitMapFileIsTheBuiltInMap) {
    const auto& face = test::rigged("mediapipe");
    const auto file = read_shape_map(oris::test::samples() / "ict" / "arkit_map.json", face.rig);
    const auto built_in = arkit_shape_map(face.rig);
    ASSERT_EQ(file.size(), built_in.size());
    for (const auto& r : built_in) {
        const auto it = std::find_if(file.begin(), file.end(), [&](const auto& x) { return x.shape == r.shape; });
        ASSERT_NE(it, file.end()) << r.shape;
        EXPECT_EQ(it->held, r.held) << r.shape;
        EXPECT_EQ(it->free, r.free) << r.shape;
    }
}

}  // namespace
}  // namespace oris::author
