// Calibration of a rig's parameters on example shapes (docs/model.md 6.6): the round trip on
// shapes posed by a rig with known, perturbed parameters, the map file, and the refusals.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "author/author_support.h"
#include "author/calibrate.h"
#include "rig/deform.h"
#include "rig/vocab/errors.h"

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
