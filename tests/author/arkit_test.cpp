// The ARKit shapes a face's muscles make from the ICT scans (author/arkit.h), and their
// Live Link Face curves (produce/curves_formats.h): every name made reduces its residual against
// rest and is within the allowed residual, every other name is left out with a reason, and a
// frame posed as one made shape reads back ~1 on its column.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "author/arkit.h"
#include "produce/curves_formats.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::author {
namespace {

namespace fs = std::filesystem;

// A frame posed as one made shape reads back at least this on its column (the others' overlap
// may take a little of it).
constexpr double kOwnColumnMin = 0.95;
// Written with six decimals.
constexpr double kCsvDigits = 1e-6;

const ArkitSource& ict() {
    static const ArkitSource s =
        read_arkit_source(oris::test::samples() / "ict" / "rig.json", oris::test::samples() / "ict" / "shapes");
    return s;
}

struct Made {
    rig::RiggedFace face;
    ArkitShapes shapes;
};

const Made& made(const std::string& name) {
    static std::map<std::string, Made> cache;
    auto it = cache.find(name);
    if (it == cache.end()) {
        auto face = rig::load_rigged_face(oris::test::samples() / name / "rig.json");
        auto shapes = make_arkit_shapes(face, ict());
        it = cache.emplace(name, Made{std::move(face), std::move(shapes)}).first;
    }
    return it->second;
}

class ArkitTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ArkitTest, EveryNameIsMadeOrLeftOutWithAReasonInTheLiveLinkOrder) {
    const auto& m = made(GetParam());
    ASSERT_EQ(m.shapes.shapes.size(), library::kArkitNames.size());
    for (std::size_t i = 0; i < m.shapes.shapes.size(); ++i) {
        const auto& s = m.shapes.shapes[i];
        EXPECT_EQ(s.name, library::kArkitNames[i]);
        EXPECT_EQ(s.made, s.reason.empty()) << s.name << ": " << s.reason;
    }
    EXPECT_EQ(m.shapes.made().size() + m.shapes.left_out().size(), library::kArkitNames.size());
    // the core mouth shapes are made on both faces; eyes (no eyelid muscle) and the tongue never
    for (const char* name : {"jawOpen", "mouthFunnel", "mouthSmileLeft", "mouthSmileRight", "mouthUpperUpLeft",
                             "mouthLowerDownRight", "browDownLeft", "browInnerUp"})
        EXPECT_TRUE(m.shapes.shapes[static_cast<std::size_t>(library::arkit_index(name))].made) << name;
    for (const char* name : {"eyeBlinkLeft", "eyeLookUpRight", "eyeWideLeft", "tongueOut", "mouthClose", "cheekPuff"})
        EXPECT_FALSE(m.shapes.shapes[static_cast<std::size_t>(library::arkit_index(name))].made) << name;
    // no muscle acts on these: said so, not fitted
    for (const char* name : {"eyeBlinkRight", "cheekSquintLeft", "cheekPuff", "jawForward", "tongueOut"}) {
        const auto& s = m.shapes.shapes[static_cast<std::size_t>(library::arkit_index(name))];
        EXPECT_EQ(s.reason.rfind("no muscle acts on it", 0), 0u) << name << ": " << s.reason;
        EXPECT_FALSE(s.fit.usable);
    }
}

TEST_P(ArkitTest, AMadeShapeReducesItsResidualAgainstRestToWithinTheAllowed) {
    const auto& m = made(GetParam());
    const rig::Deformer d(m.face.rig, m.face.mesh);
    for (const auto& s : m.shapes.shapes) {
        if (!s.made) continue;
        SCOPED_TRACE(s.name);
        ASSERT_TRUE(s.fit.usable);
        EXPECT_LT(s.fit.max_residual_mm(), s.fit.max_rest_residual_mm());
        EXPECT_LT(s.fit.rms_residual_mm(), s.fit.rms_rest_residual_mm());
        EXPECT_LE(s.fit.max_residual_mm(), s.allowed_mm);
        // the residual is the posed face's, measured again here
        const auto achieved = fit::measure_shape(d, s.contractions);
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto& r = s.fit.residual.lips.mm[static_cast<std::size_t>(i)];
            if (r) {
                EXPECT_NEAR(*achieved.lips.mm[static_cast<std::size_t>(i)] - *s.target_mm.lips.mm[static_cast<std::size_t>(i)], *r, 1e-9);
            }
        }
        for (int i = 0; i < kActuatorCount; ++i) {
            EXPECT_GE(s.contractions[i], m.face.rig.clamp(i)[0]);
            EXPECT_LE(s.contractions[i], m.face.rig.clamp(i)[1]);
        }
    }
}

TEST_P(ArkitTest, ALeftOutShapeIsListedWithItsResidualInTheJson) {
    const auto& m = made(GetParam());
    const auto j = nlohmann::json::parse(m.shapes.json());
    EXPECT_EQ(j["made"].size(), m.shapes.made().size());
    ASSERT_EQ(j["left_out"].size(), m.shapes.left_out().size());
    for (const auto& e : j["left_out"]) {
        EXPECT_FALSE(e["reason"].get<std::string>().empty()) << e;
        if (e.contains("scan")) {
            const auto& s = m.shapes.shapes[static_cast<std::size_t>(library::arkit_index(e["name"].get<std::string>()))];
            EXPECT_DOUBLE_EQ(e["residual_mm"].get<double>(), s.residual_mm());
            // left out by the fit: its residual is beyond what was allowed
            if (s.fit.usable) {
                EXPECT_GT(s.residual_mm(), s.allowed_mm) << e;
            }
        }
    }
    EXPECT_EQ(j["tolerance_mm"], kArkitToleranceMm);
}

TEST_P(ArkitTest, AFramePosedAsAMadeShapeReadsBackOneOnItsColumn) {
    const auto& m = made(GetParam());
    const auto shapes = m.shapes.made();
    ASSERT_FALSE(shapes.empty());
    std::vector<library::AnimationFrame> frames;
    for (std::size_t k = 0; k < shapes.size(); ++k) frames.push_back({static_cast<double>(k) / 30.0, shapes[k].contractions});
    const fs::path csv = fs::temp_directory_path() / ("oris_arkit_test_" + GetParam() + ".csv");
    produce::write_arkit_curves(csv, frames, shapes, 30);
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
    ASSERT_GE(header.size(), 2u + library::kArkitNames.size());
    std::size_t row = 0;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        for (std::stringstream ss(line); std::getline(ss, line, ',');) cells.push_back(line);
        ASSERT_EQ(cells.size(), header.size());
        ASSERT_LT(row, shapes.size());
        const int column = library::arkit_index(shapes[row].name);
        EXPECT_GE(std::stod(cells[2 + static_cast<std::size_t>(column)]), kOwnColumnMin - kCsvDigits) << shapes[row].name;
        ++row;
    }
    EXPECT_EQ(row, shapes.size());
    fs::remove(csv);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, ArkitTest, ::testing::Values("makehuman", "mediapipe"));

TEST(Arkit, OnTheScansOwnFaceTheTransferIsTheScan) {
    const auto shapes = make_arkit_shapes(ict().face, ict());
    const auto& jaw = shapes.shapes[static_cast<std::size_t>(library::arkit_index("jawOpen"))];
    ASSERT_EQ(jaw.scan, "jawOpen");
    const auto scan = rig::measure_lips(ict().face.rig, ict().scans.find("jawOpen")->positions, ict().face.mesh.positions);
    EXPECT_NEAR(*jaw.target_mm.lips[LipDim::Openness], *scan[LipDim::Openness], 1e-9);
    EXPECT_EQ(shapes.shapes[static_cast<std::size_t>(library::arkit_index("browInnerUp"))].scan, "browInnerUp");
    EXPECT_EQ(shapes.shapes[static_cast<std::size_t>(library::arkit_index("mouthSmileLeft"))].scan, "mouthSmile_L");
    EXPECT_EQ(shapes.shapes[static_cast<std::size_t>(library::arkit_index("jawLeft"))].scan, "jawLeft");
}

TEST(Arkit, RefusesBadTolerances) {
    ArkitOptions o;
    o.tolerance_mm = 0;
    EXPECT_THROW((void)make_arkit_shapes(ict().face, ict(), o), InvalidInput);
    o = {};
    o.relative_tolerance = 1.5;
    EXPECT_THROW((void)make_arkit_shapes(ict().face, ict(), o), InvalidInput);
}

}  // namespace
}  // namespace oris::author
