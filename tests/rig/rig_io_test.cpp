// Rig files: round trip, and clear errors for every kind of bad field.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "rig/deform.h"
#include "rig/rig_io.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

std::filesystem::path tmp_dir() {
    auto p = std::filesystem::temp_directory_path() / ("oris_rig_io_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
}

class RigIoTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RigIoTest, WriteThenReadGivesTheSameRigAndTheSamePoses) {
    const auto& f = test::face(GetParam());
    const auto path = tmp_dir() / (GetParam() + ".rig.json");
    write_rig(path, f.rig());
    const auto back = load_rigged_face(path);
    ASSERT_EQ(back.mesh.vertex_count(), f.mesh().vertex_count());
    EXPECT_EQ(back.mesh.faces, f.mesh().faces);
    EXPECT_EQ(back.rig.landmarks.vertex, f.rig().landmarks.vertex);
    EXPECT_EQ(back.rig.labels.lower, f.rig().labels.lower);
    const Deformer d(back.rig, back.mesh);
    Activations a;
    for (int i = 0; i < kActuatorCount; ++i) a[i] = 0.37;
    const auto p1 = d.pose(a), p2 = f.deformer->pose(a);
    for (std::size_t v = 0; v < p1.size(); ++v) ASSERT_NEAR(glm::length(p1[v] - p2[v]), 0.0, 1e-9) << v;
}

INSTANTIATE_TEST_SUITE_P(BundledFaces, RigIoTest, ::testing::ValuesIn(test::rig_face_names()),
                         [](const auto& param_info) { return param_info.param; });

// Each bad edit of a good rig file must fail with the file and the field in the message.
struct BadEdit {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* expect;
};

TEST(RigIoErrors, BadFieldsAreNamed) {
    const auto& f = test::face("mediapipe");
    const auto good = tmp_dir() / "good.rig.json";
    write_rig(good, f.rig());
    nlohmann::json doc;
    std::ifstream(good) >> doc;
    const std::vector<BadEdit> edits = {
        {"clamp reversed", [](auto& j) { j["muscles"][3]["clamp"] = {1.0, 0.5}; }, "muscles[3].clamp"},
        {"unknown muscle", [](auto& j) { j["muscles"][0]["name"] = "buccinator_l"; }, "muscles[0].name"},
        {"missing gain", [](auto& j) { j["muscles"][5].erase("gain_mm"); }, "muscles[5].gain_mm"},
        {"overshooting gain", [](auto& j) { j["muscles"][2]["gain_mm"] = 500.0; }, "gain_mm"},
        {"index out of range", [](auto& j) { j["landmarks"][48] = 99999; }, "99999"},
        {"jaw weight vertex", [](auto& j) { j["jaw"]["weights"]["vertices"][0] = -4; }, "jaw.weights.vertices[0]"},
        {"bad lip side", [](auto& j) { j["muscles"][4]["lip_side"] = "middle"; }, "muscles[4].lip_side"},
        {"string for number", [](auto& j) { j["orbicularis_oris"]["protrusion_mm"] = "six"; }, "orbicularis_oris.protrusion_mm"},
        {"version", [](auto& j) { j["version"] = 99; }, "version"},
        {"not a rig", [](auto& j) { j["format"] = "something"; }, "format"},
        {"vector length", [](auto& j) { j["jaw"]["pivot"] = {1.0, 2.0}; }, "jaw.pivot"},
        {"protrusion tilt", [](auto& j) { j["orbicularis_oris"]["protrusion_tilt"] = 1.2; }, "orbicularis_oris.protrusion_tilt"},
    };
    for (const auto& e : edits) {
        SCOPED_TRACE(e.what);
        nlohmann::json bad = doc;
        e.edit(bad);
        const auto path = tmp_dir() / "bad.rig.json";
        std::ofstream(path) << bad.dump();
        try {
            read_rig(path);
            ADD_FAILURE() << "accepted";
        } catch (const InvalidInput& ex) {
            const std::string m = ex.what();
            EXPECT_NE(m.find("bad.rig.json"), std::string::npos) << m;
            EXPECT_NE(m.find(e.expect), std::string::npos) << m;
        }
    }
    std::ofstream(tmp_dir() / "trunc.rig.json") << doc.dump().substr(0, 500);
    EXPECT_THROW(read_rig(tmp_dir() / "trunc.rig.json"), IoError);
    EXPECT_THROW(read_rig(tmp_dir() / "does_not_exist.rig.json"), IoError);
}

TEST(RigIoErrors, AFailedWriteKeepsTheOldFile) {
    const auto& f = test::face("mediapipe");
    const auto path = tmp_dir() / "keep.rig.json";
    write_rig(path, f.rig());
    const auto before = std::filesystem::file_size(path);
    Rig broken = f.rig();
    broken.linear.pop_back();  // invalid: 23 muscles
    EXPECT_THROW(write_rig(path, broken), InvalidInput);
    EXPECT_EQ(std::filesystem::file_size(path), before);
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

// A rig placed on a mesh whose file name is not UTF-8 (a Latin-1 name): the rig file, JSON, cannot
// hold its mesh path, which is read back to find the mesh. Refused naming the file and the field
// before anything is written (it was a bare nlohmann type_error.316); the old file is kept.
TEST(RigIoErrors, AMeshPathThatIsNotUtf8IsRefusedNamingTheField) {
    const auto& f = test::face("mediapipe");
    const auto path = tmp_dir() / "latin1.rig.json";
    write_rig(path, f.rig());
    const auto before = std::filesystem::file_size(path);
    Rig r = f.rig();
    r.mesh_path = "Jos\xe9.obj";
    try {
        write_rig(path, r);
        ADD_FAILURE() << "accepted a mesh path that is not UTF-8";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find(path.string() + ": mesh.path: 'Jos\\xE9.obj' is not UTF-8 text"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(std::filesystem::file_size(path), before);
    r = f.rig();
    r.id = "caf\xe9";
    EXPECT_THROW(write_rig(path, r), InvalidInput);
    EXPECT_EQ(std::filesystem::file_size(path), before);
    // read back: a mesh path holding an escaped NUL would open the name cut at it
    auto doc = nlohmann::json::parse(std::ifstream(path));
    doc["mesh"]["path"] = doc["mesh"]["path"].get<std::string>() + std::string("\0.bak", 5);
    std::ofstream(tmp_dir() / "nul.rig.json") << doc.dump();
    try {
        (void)read_rig(tmp_dir() / "nul.rig.json");
        ADD_FAILURE() << "accepted a mesh path holding a NUL byte";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("mesh.path: holds a NUL byte"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace oris::rig

namespace oris::rig {
namespace {

// samples/<face>/rig.json is what `oris rig place` makes from the bundled mesh and landmarks;
// regenerate with the commands in samples/README.md when placement changes.
TEST_P(RigIoTest, BundledRigFilesAreCurrent) {
    const auto& f = test::face(GetParam());
    const auto bundled = load_rigged_face(test::samples() / GetParam() / "rig.json");
    ASSERT_EQ(bundled.rig.linear.size(), f.rig().linear.size());
    for (std::size_t i = 0; i < bundled.rig.linear.size(); ++i) {
        SCOPED_TRACE(bundled.rig.linear[i].name);
        EXPECT_NEAR(glm::length(bundled.rig.linear[i].insertion - f.rig().linear[i].insertion), 0.0, 1e-9);
        EXPECT_NEAR(glm::length(bundled.rig.linear[i].attachment - f.rig().linear[i].attachment), 0.0, 1e-9);
        EXPECT_NEAR(bundled.rig.linear[i].gain_mm, f.rig().linear[i].gain_mm, 1e-9);
    }
    EXPECT_EQ(bundled.rig.labels.lower, f.rig().labels.lower);
    EXPECT_EQ(bundled.rig.jaw.weight_vertices, f.rig().jaw.weight_vertices);
    EXPECT_EQ(bundled.mesh.faces, f.mesh().faces);
}

}  // namespace
}  // namespace oris::rig
