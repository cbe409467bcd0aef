// Mesh reading and writing: units, vertex order, formats, and bad files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>

#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::rig {
namespace {

// OpenMesh's readers parse coordinates as single-precision floats: about 1e-7 relative, i.e.
// well under 1e-4 mm on a head.
constexpr double kFileTolMm = 1e-4;

std::filesystem::path tmp_dir() {
    auto p = std::filesystem::temp_directory_path() / ("oris_mesh_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
}

void write_text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

template <class E, class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "(no exception)";
}

TEST(Mesh, BundledMeshesLoadInMillimetres) {
    const auto mp = read_mesh(test::samples() / "mediapipe/canonical_face_model_open_mouth.obj", parse_unit("cm"));
    EXPECT_EQ(mp.vertex_count(), 468);
    EXPECT_EQ(mp.face_count(), 880);
    EXPECT_NEAR(mp.positions[0].y, -34.06404, kFileTolMm);  // file: v 0.000000 -3.406404 5.979507 (cm)
    const auto mh = read_mesh(test::samples() / "makehuman/makehuman_head_y5.9.obj", parse_unit("dm"));
    EXPECT_EQ(mh.vertex_count(), 4278);
    EXPECT_EQ(mh.face_count(), 4254);
    EXPECT_EQ(mh.faces[0].size(), 4u) << "quads are kept";
    EXPECT_NEAR(mh.positions[0].x, -34.92, kFileTolMm);  // v -0.3492 ... (dm)
}

TEST(Mesh, WriteReadRoundTripKeepsOrderAndUnit) {
    const auto m = read_mesh(test::samples() / "makehuman/makehuman_head_y5.9.obj", parse_unit("dm"));
    auto moved = m.positions;
    for (auto& p : moved) p += glm::dvec3(1.0, -2.0, 0.5);
    for (const char* ext : {".obj", ".ply", ".off"}) {
        SCOPED_TRACE(ext);
        const auto path = tmp_dir() / (std::string("rt") + ext);
        write_mesh(path, m, moved);
        const auto back = read_mesh(path, parse_unit("dm"));
        ASSERT_EQ(back.vertex_count(), m.vertex_count());
        ASSERT_EQ(back.faces, m.faces);
        for (std::size_t v = 0; v < moved.size(); ++v)
            ASSERT_NEAR(glm::length(back.positions[v] - moved[v]), 0.0, kFileTolMm) << v;
        EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
    }
}

TEST(Mesh, GzipCompressedMeshReadsLikeThePlainFile) {
    const auto plain = test::samples() / "mediapipe/canonical_face_model_open_mouth.obj";
    const auto gz = tmp_dir() / "face.obj.gz";
    ASSERT_EQ(std::system(("gzip -c '" + plain.string() + "' > '" + gz.string() + "'").c_str()), 0);
    const auto a = read_mesh(plain, parse_unit("cm"));
    const auto b = read_mesh(gz, parse_unit("cm"));
    EXPECT_EQ(b.faces, a.faces);
    EXPECT_EQ(b.positions, a.positions) << "the same bytes give the same numbers";
    EXPECT_EQ(b.source, gz.string()) << "the mesh is named by the file the user gave";

    const auto bad = tmp_dir() / "broken.obj.gz";
    write_text(bad, std::string("\x1f\x8b\x08\x00garbage", 12));
    const auto msg = message_of<IoError>([&] { read_mesh(bad, parse_unit("mm")); });
    EXPECT_NE(msg.find(bad.string()), std::string::npos) << msg;
    const auto unnamed = tmp_dir() / "face.gz";
    write_text(unnamed, "x");
    EXPECT_NE(message_of<IoError>([&] { read_mesh(unnamed, parse_unit("mm")); }).find(".obj.gz"),
              std::string::npos);
}

TEST(Mesh, SubdivisionQuadruplesTriangles) {
    const auto m = read_mesh(test::samples() / "mediapipe/canonical_face_model_open_mouth.obj", parse_unit("cm"));
    const auto s = subdivide_midpoint(m);
    EXPECT_EQ(s.face_count(), 4 * static_cast<int>(triangulate(m).size()));
    EXPECT_EQ(s.vertex_count(), m.vertex_count() + static_cast<int>(unique_edges(m).size()));
    for (int v = 0; v < m.vertex_count(); ++v) ASSERT_EQ(s.positions[static_cast<std::size_t>(v)], m.positions[static_cast<std::size_t>(v)]);
}

TEST(MeshErrors, BadFilesNameTheFileAndTheProblem) {
    const auto d = tmp_dir();
    EXPECT_NE(message_of<IoError>([&] { read_mesh(d / "missing.obj", parse_unit("cm")); }).find("missing.obj"),
              std::string::npos);
    write_text(d / "short_vertex.obj", "v 1 2 3\nv 1 2\nf 1 2 1\n");
    const auto m1 = message_of<IoError>([&] { read_mesh(d / "short_vertex.obj", parse_unit("cm")); });
    EXPECT_NE(m1.find("short_vertex.obj:2"), std::string::npos) << m1;
    write_text(d / "bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const auto m2 = message_of<InvalidInput>([&] { read_mesh(d / "bad_index.obj", parse_unit("cm")); });
    EXPECT_NE(m2.find("bad_index.obj:4"), std::string::npos) << m2;
    write_text(d / "no_faces.obj", "v 0 0 0\nv 1 0 0\n");
    EXPECT_THROW(read_mesh(d / "no_faces.obj", parse_unit("cm")), InvalidInput);
    write_text(d / "garbage.ply", "this is not a ply file\n");
    EXPECT_THROW(read_mesh(d / "garbage.ply", parse_unit("cm")), IoError);
    write_text(d / "mesh.xyz", "1 2 3\n");
    EXPECT_THROW(read_mesh(d / "mesh.xyz", parse_unit("cm")), IoError);
    EXPECT_THROW(parse_unit("furlong"), InvalidInput);
    // Truncated PLY: header promises more than the body has.
    write_text(d / "truncated.ply",
               "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n");
    EXPECT_ANY_THROW(read_mesh(d / "truncated.ply", parse_unit("cm")));
}

// PLY files OpenMesh's reader trusts to its cost are refused before it sees them, naming the file
// and the header line or the element the body ends in; valid ASCII, little- and big-endian
// files with lists still read.
TEST(MeshErrors, PlyHeadersAndBodiesOpenMeshWouldMisreadAreRefused) {
    const auto d = tmp_dir();
    const std::string head = "ply\nformat binary_little_endian 1.0\n";
    const std::string ascii = "ply\nformat ascii 1.0\n";
    const std::string props = "property float x\nproperty float y\nproperty float z\n";
    const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
    const std::string ascii_tri = ascii + "element vertex 3\n" + props + face + "end_header\n";  // + the body
    auto binary_tri = [](bool big, std::uint8_t list_count) {
        std::string b;
        auto put = [&](const void* p, std::size_t n) {
            std::string v(static_cast<const char*>(p), n);
            if (big) std::reverse(v.begin(), v.end());
            b += v;
        };
        const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        for (float f : xyz) put(&f, 4);
        b += static_cast<char>(list_count);
        for (std::int32_t i : {0, 1, 2}) put(&i, 4);
        return b;
    };
    struct Case {
        const char* file;
        std::string text;
        const char* expect;  // in the message, after the file name
    };
    const std::vector<Case> cases = {
        {"property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n",
         "property_first.ply:3: PLY header: a property before any element"},
        {"control.ply", head + "element vertex 3\x01\n" + props + "end_header\n", "control.ply:3: PLY header: a byte 0x01"},
        {"format_late.ply", "ply\ncomment hi\nformat ascii 1.0\nend_header\n", "format_late.ply:3: PLY header: the format line"},
        {"version.ply", "ply\nformat ascii 2.0\nend_header\n", "version.ply:2: PLY header: expected 'format"},
        {"twice.ply", head + "element vertex 3\n" + props + "element vertex 3\n" + props + "end_header\n",
         "twice.ply:7: PLY header: element 'vertex' declared twice"},
        {"float_count.ply", head + "element vertex 3\n" + props + "element face 1\nproperty list float int v\nend_header\n",
         "float_count.ply:8: PLY header: the count of list 'v' must be an integer type"},
        {"empty_element.ply", head + "element vertex 3\nend_header\n", "empty_element.ply:3: PLY header: element vertex has no properties"},
        {"short_vertices.ply", head + "element vertex 3\n" + props + face + "end_header\n" + binary_tri(false, 3).substr(0, 20),
         "short_vertices.ply: binary PLY is cut short: element vertex (line 3) declares 3 items but the file ends in item 1"},
        {"long_list.ply", head + "element vertex 3\n" + props + face + "end_header\n" + binary_tri(false, 200),
         "long_list.ply: binary PLY is cut short: element face (line 7) declares 1 items but the file ends in item 0"},
        {"ascii_short.ply", ascii_tri + "0 0 0\n1 0 0\n",
         "ascii_short.ply: ASCII PLY is cut short: element vertex (line 3) declares 3 items but the file ends in item 2"},
        {"ascii_token.ply", ascii_tri + "0 0 0\n1 0 0\n0 1 3-1\n3 0 1 2\n",
         "ascii_token.ply: ASCII PLY: element vertex item 2: '3-1' is not a finite number"},
        {"ascii_nan.ply", ascii_tri + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
         "ascii_nan.ply: ASCII PLY: element vertex item 1: 'nan' is not a finite number"},
        {"ascii_index.ply", ascii_tri + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n",
         "ascii_index.ply: ASCII PLY: element face item 0: '1.5' is not a whole number"},
        {"ascii_huge_list.ply", ascii_tri + "0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n",
         "ascii_huge_list.ply: ASCII PLY: element face item 0: a list of 4000000000 entries"},
        {"ascii_long_list.ply", ascii_tri + "0 0 0\n1 0 0\n0 1 0\n5 0 1 2\n",
         "ascii_long_list.ply: ASCII PLY is cut short: element face (line 7) declares 1 items but the file ends in item 0"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        write_text(d / c.file, c.text);
        const auto m = message_of<InvalidInput>([&] { read_mesh(d / c.file, parse_unit("mm")); });
        EXPECT_NE(m.find(c.expect), std::string::npos) << m;
    }
    // a first line with a blank before `ply` (OpenMesh took it for PLY, then looped on the header)
    write_text(d / "blank.ply", " ply\nformat ascii 1.0\nelement vertex 1\nproperty flopa \nend_header\n");
    const auto blank = message_of<IoError>([&] { read_mesh(d / "blank.ply", parse_unit("mm")); });
    EXPECT_NE(blank.find("blank.ply: not a PLY file"), std::string::npos) << blank;
    // the input that crashed OpenMesh (a binary header whose 'element vertex' line is garbled)
    const auto segv = std::filesystem::path(ORIS_TEST_DATA_DIR) / "fuzz/mesh_ply/openmesh_segv_control_bytes.ply";
    const auto m = message_of<InvalidInput>([&] { read_mesh(segv, parse_unit("mm")); });
    EXPECT_NE(m.find("openmesh_segv_control_bytes.ply:2: PLY header:"), std::string::npos) << m;
    // the ASCII input that made OpenMesh reserve 2 GiB (a face count it misread)
    const auto oom = std::filesystem::path(ORIS_TEST_DATA_DIR) / "fuzz/mesh_ply/openmesh_oom_ascii_face_count.ply";
    const auto mo = message_of<InvalidInput>([&] { read_mesh(oom, parse_unit("mm")); });
    EXPECT_NE(mo.find("openmesh_oom_ascii_face_count.ply: ASCII PLY: element vertex item 3: '3-1'"), std::string::npos)
        << mo;
    // a well-formed ASCII file still reads, its lines broken anywhere (OpenMesh reads token by token)
    write_text(d / "ascii_ok.ply", ascii + "comment ok\nelement vertex 3\n" + props + face +
                                       "end_header\n0 0 0 1\n0 0\n0 1 0\n3 0 1\n2\n");
    const auto ok = read_mesh(d / "ascii_ok.ply", parse_unit("mm"));
    EXPECT_EQ(ok.vertex_count(), 3);
    ASSERT_EQ(ok.face_count(), 1);
    EXPECT_EQ(ok.positions[1], glm::dvec3(1, 0, 0));

    for (const bool big : {false, true}) {
        SCOPED_TRACE(big ? "big endian" : "little endian");
        const auto p = d / (big ? "big.ply" : "little.ply");
        write_text(p, std::string("ply\nformat binary_") + (big ? "big" : "little") + "_endian 1.0\ncomment ok\n" +
                          "element vertex 3\n" + props + face + "end_header\n" + binary_tri(big, 3));
        const auto tri = read_mesh(p, parse_unit("mm"));
        EXPECT_EQ(tri.vertex_count(), 3);
        ASSERT_EQ(tri.face_count(), 1);
        EXPECT_EQ(tri.faces[0], (std::vector<int>{0, 1, 2}));
        EXPECT_EQ(tri.positions[1], glm::dvec3(1, 0, 0));
    }
}

TEST(LandmarkErrors, BadLandmarkFilesNameTheField) {
    const auto d = tmp_dir();
    write_text(d / "count.json", R"({"scheme": "ibug68", "vertices": [1, 2, 3]})");
    EXPECT_NE(message_of<InvalidInput>([&] { read_landmarks(d / "count.json", 100); }).find("expected 68"), std::string::npos);
    std::string v = "[";
    for (int i = 0; i < 68; ++i) v += std::to_string(i == 10 ? 500 : (i == 62 ? -1 : i)) + (i < 67 ? "," : "]");
    write_text(d / "range.json", R"({"scheme": "ibug68", "vertices": )" + v + "}");
    const auto m = message_of<InvalidInput>([&] { read_landmarks(d / "range.json", 100); });
    EXPECT_NE(m.find("vertices[10]"), std::string::npos) << m;
    std::string v2 = "[";
    for (int i = 0; i < 68; ++i) v2 += std::to_string(i == 62 ? -1 : i) + (i < 67 ? "," : "]");
    write_text(d / "missing.json", R"({"scheme": "ibug68", "vertices": )" + v2 + "}");
    const auto m2 = message_of<InvalidInput>([&] { read_landmarks(d / "missing.json", 100); });
    EXPECT_NE(m2.find("62"), std::string::npos) << m2;
    write_text(d / "scheme.json", R"({"scheme": "mediapipe", "vertices": []})");
    EXPECT_NE(message_of<InvalidInput>([&] { read_landmarks(d / "scheme.json", 100); }).find("scheme"), std::string::npos);
    write_text(d / "broken.json", R"({"scheme": )");
    EXPECT_THROW(read_landmarks(d / "broken.json", 100), IoError);
}

}  // namespace
}  // namespace oris::rig
