// Scan sets and their evaluation against a rig (docs/model.md 12.4): loading (topology checks,
// the lip cut, combined pairs), shapes posed by the rig itself, and the bundled ICT scans.

#include <gtest/gtest.h>

#include <filesystem>

#include "author/author_support.h"
#include "author/eval_scans.h"
#include "rig/deform.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"

namespace oris::author {
namespace {

constexpr double kExactMm = 1e-9;       // sums of a few mm-sized offsets
constexpr double kPosedFitMm = 0.05;    // a pose of the rig's own speech functions fits back (15.2)
constexpr double kObjMm = 1e-4;         // OBJ files keep about 6 significant digits
constexpr double kObjRatio = 1e-6;      // a muscle against its own pose, through an OBJ file

struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() /
               ("oris_eval_scans_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
};

// Writes the rig's mesh posed with `a` as <dir>/<name>.obj, in the original vertex order.
void write_posed(const rig::RiggedFace& face, const Activations& a, const std::filesystem::path& file) {
    const rig::Deformer d(face.rig, face.mesh);
    auto posed = d.pose(a);
    posed.resize(static_cast<std::size_t>(face.rig.original_vertex_count));  // drop the cut copies
    const rig::Mesh original = rig::read_mesh(face.rig.mesh_path, face.rig.unit);
    rig::write_mesh(file, original, posed);
}

Activations with(std::initializer_list<std::pair<const char*, double>> list) {
    Activations a;
    for (const auto& [n, c] : list) a[find_actuator(n)->value] = c;
    return a;
}

TEST(EvalScans, ShapesPosedByTheRigFitBackAndItsMusclesMatchThemExactly) {
    const auto& face = test::rigged("mediapipe");
    TempDir dir;
    write_posed(face, with({{"zygomatic_major_l", 1.0}}), dir.path / "mouthSmile_L.obj");
    write_posed(face, with({{"zygomatic_major_r", 1.0}}), dir.path / "mouthSmile_R.obj");
    write_posed(face, with({{"orbicularis_oris", 1.0}}), dir.path / "mouthPucker.obj");
    write_posed(face, with({{"jaw", 0.6}, {"depressor_labii_l", 0.3}, {"depressor_labii_r", 0.3}}),
                dir.path / "jawOpen.obj");
    write_posed(face, with({{"frontalis_inner_l", 1.0}}), dir.path / "browInnerUp_L.obj");
    auto set = read_scan_set(dir.path, face);
    ASSERT_EQ(set.shapes.size(), 5u);
    add_combined_pairs(set, face.mesh.positions);
    ASSERT_EQ(set.shapes.size(), 6u);  // mouthSmile from _L + _R; browInnerUp_R is missing
    const ScanShape* smile = set.find("mouthSmile");
    ASSERT_NE(smile, nullptr);
    EXPECT_EQ(smile->parts, (std::vector<std::string>{"mouthSmile_L", "mouthSmile_R"}));
    const auto both = rig::Deformer(face.rig, face.mesh).pose(with({{"zygomatic_major_l", 1.0}, {"zygomatic_major_r", 1.0}}));
    for (std::size_t v = 0; v < both.size(); ++v) ASSERT_LT(glm::length(smile->positions[v] - both[v]), kObjMm) << v;

    const auto ev = evaluate_scans(face, set);
    // Fitted: jawOpen, mouthPucker, mouthSmile, mouthSmile_L, mouthSmile_R (not the brow).
    ASSERT_EQ(ev.shapes.size(), 5u);
    for (const auto& e : ev.shapes) {
        SCOPED_TRACE(e.name);
        EXPECT_TRUE(e.fit.usable);
        EXPECT_LT(e.fit.max_residual_mm(), kPosedFitMm);
        EXPECT_TRUE(e.pass);
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto d = static_cast<LipDim>(i);
            ASSERT_TRUE(e.scan_mm[d] && e.fit.residual_mm[d]);
            EXPECT_NEAR(*e.fit.residual_mm[d], *e.fit.achieved_mm[d] - *e.scan_mm[d], kExactMm);
        }
    }
    EXPECT_EQ(ev.core_count, 3);  // jawOpen, mouthPucker, mouthSmile
    EXPECT_EQ(ev.core_passed, 3);
    bool saw_smile = false, saw_pucker = false;
    for (const auto& m : ev.muscles) {
        SCOPED_TRACE(m.muscle);
        if (m.muscle == "zygomatic_major" || m.muscle == "orbicularis_oris") {
            (m.muscle == "zygomatic_major" ? saw_smile : saw_pucker) = true;
            EXPECT_NEAR(m.ratio, 1.0, kObjRatio);
            EXPECT_NEAR(m.along, 1.0, kObjRatio);
            EXPECT_NEAR(m.cosine, 1.0, kObjRatio);
            EXPECT_GT(m.landmarks, 0);
            EXPECT_TRUE(m.pass);
        }
    }
    EXPECT_TRUE(saw_smile && saw_pucker);
    EXPECT_FALSE(ev.missing.empty());  // e.g. noseSneer is not in the set
}

TEST(EvalScans, RefusesAShapeOfAnotherTopologyNamingTheFile) {
    const auto& face = test::rigged("mediapipe");
    const auto& other = test::rigged("makehuman");
    TempDir dir;
    rig::write_mesh(dir.path / "jawOpen.obj", other.mesh, other.mesh.positions);
    try {
        (void)read_scan_set(dir.path, face);
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("jawOpen.obj"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("topology"), std::string::npos) << e.what();
    }
}

TEST(EvalScans, RefusesAnEmptyFolderAndAMissingShape) {
    const auto& face = test::rigged("mediapipe");
    TempDir dir;
    EXPECT_THROW((void)read_scan_set(dir.path, face), InvalidInput);
    write_posed(face, Activations{}, dir.path / "jawOpen.obj");
    EXPECT_NO_THROW((void)read_scan_set(dir.path, face, {"jawOpen"}));
    EXPECT_THROW((void)read_scan_set(dir.path, face, {"jawOpen", "mouthFunnel"}), InvalidInput);
    EXPECT_THROW((void)read_scan_set(dir.path / "nope", face), IoError);
}

TEST(EvalScans, MatchNamesAreActuatorsOrPairs) {
    EXPECT_EQ(match_actuators("orbicularis_oris", "t"), (std::vector<int>{kOrbicularisOrisId}));
    EXPECT_EQ(match_actuators("risorius", "t").size(), 2u);
    EXPECT_EQ(match_actuators("risorius_r", "t"), (std::vector<int>{find_actuator("risorius_r")->value}));
    EXPECT_THROW((void)match_actuators("buccinator", "t"), InvalidInput);
    for (const auto& m : arkit_muscle_matches()) EXPECT_NO_THROW((void)match_actuators(m.muscle, "t"));
}

}  // namespace
}  // namespace oris::author
