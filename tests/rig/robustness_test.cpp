// Bounded resources and interrupted writers (issue 16): the JSON depth limit every JSON reader
// shares, the limit table and its `--limit NAME=N` form, the mesh readers' declared counts,
// temporary files removed when the process is killed by SIGINT/SIGTERM mid-write, and two
// writers of one output leaving one complete file.

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/rig_io.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/limits.h"
#include "support/message_of.h"

namespace oris {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
    static const fs::path d = [] {
        auto p = fs::temp_directory_path() / ("oris-robustness-" + std::to_string(::getpid()));
        fs::create_directories(p);
        return p;
    }();
    return d;
}

fs::path write_text(const std::string& name, const std::string& text) {
    const fs::path p = scratch() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

using test::message_of;

std::string nested(int depth) { return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']'); }

// Files left in scratch() whose name has ".tmp" in it.
int temporaries() {
    int n = 0;
    for (const auto& e : fs::directory_iterator(scratch()))
        n += e.path().filename().string().find(".tmp") != std::string::npos;
    return n;
}

// The defect of issue 16: a rig of deeply nested brackets crashed `oris pose` (stack overflow).
TEST(JsonDepth, DeeplyNestedFilesAreRefusedNamingTheFile) {
    const auto deep = write_text("deep.json", nested(200000));
    const std::string m = message_of([&] { (void)rig::read_rig(deep); });
    EXPECT_EQ(m.rfind(deep.string() + ": JSON nested deeper than 100 levels", 0), 0u) << m;
    EXPECT_THROW((void)rig::read_landmarks(deep, 10), InvalidInput);
    // Brackets inside strings do not count; a document at the limit parses.
    const auto in_string = write_text("in_string.json", "{\"a\": \"" + std::string(5000, '[') + "\\\"[\"}");
    EXPECT_NO_THROW((void)jsonio::read_file(in_string, "test file"));
    const auto at_limit = write_text("at_limit.json", nested(100));
    EXPECT_NO_THROW((void)jsonio::read_file(at_limit, "test file"));
    const auto over = write_text("over.json", nested(101));
    EXPECT_THROW((void)jsonio::read_file(over, "test file"), InvalidInput);
}

TEST(Limits, OptionFormRaisesAndNamesTheLimits) {
    const auto before = limit(Limit::JsonDepth);
    set_limit_from_option("json-depth=500");
    EXPECT_EQ(limit(Limit::JsonDepth), 500);
    const auto deep = write_text("deep300.json", nested(300));
    EXPECT_NO_THROW((void)jsonio::read_file(deep, "test file"));
    set_limit(Limit::JsonDepth, before);
    EXPECT_THROW((void)jsonio::read_file(deep, "test file"), InvalidInput);
    const std::string m = message_of([] { set_limit_from_option("no-such=3"); });
    EXPECT_NE(m.find("json-depth"), std::string::npos) << m;
    EXPECT_NE(m.find("mesh-vertices"), std::string::npos) << m;
    EXPECT_THROW(set_limit_from_option("json-depth=-1"), InvalidInput);
    EXPECT_THROW(set_limit_from_option("json-depth=12x"), InvalidInput);
    EXPECT_THROW(set_limit_from_option("json-depth"), InvalidInput);
    EXPECT_THROW(set_limit_from_option("json-depth=1000000"), InvalidInput);  // would overflow the stack
    const std::string c = message_of([] { check_limit(Limit::MeshVertices, 1e300, "big.ply"); });
    EXPECT_EQ(c.rfind("big.ply: vertices of a mesh is too large", 0), 0u) << c;
    EXPECT_NE(c.find("--limit mesh-vertices=N"), std::string::npos) << c;
    EXPECT_THROW(check_limit(Limit::MeshVertices, std::nan(""), "nan.ply"), InvalidInput);
}

TEST(Limits, FileBytesBoundsWholeFileReads) {
    const auto before = limit(Limit::FileBytes);
    const auto p = write_text("big.json", "[" + std::string(5000, ' ') + "]");
    set_limit(Limit::FileBytes, 1000);
    const std::string m = message_of([&] { (void)jsonio::read_file(p, "test file"); });
    set_limit(Limit::FileBytes, before);
    EXPECT_EQ(m.rfind(p.string() + ": bytes of a text or JSON file is 5002", 0), 0u) << m;
    EXPECT_NO_THROW((void)jsonio::read_file(p, "test file"));
}

// Mesh headers that declare more than the limits are refused before anything is allocated.
TEST(Limits, MeshHeadersDeclaringHugeCountsAreRefused) {
    const auto ply = write_text("huge.ply",
                                "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                                "property float x\nproperty float y\nproperty float z\nend_header\n");
    std::string m = message_of([&] { (void)rig::read_mesh(ply, rig::parse_unit("cm")); });
    EXPECT_EQ(m.rfind(ply.string() + ": vertices of a mesh is 4000000000", 0), 0u) << m;
    const auto off = write_text("huge.off", "OFF\n# comment\n10 99999999999 0\n");
    m = message_of([&] { (void)rig::read_mesh(off, rig::parse_unit("cm")); });
    EXPECT_EQ(m.rfind(off.string() + ": faces of a mesh", 0), 0u) << m;
    std::string stl(80, ' ');
    stl += std::string("\xff\xff\xff\x0f", 4);  // 268 million triangles, none present
    const auto bin = write_text("huge.stl", stl);
    m = message_of([&] { (void)rig::read_mesh(bin, rig::parse_unit("cm")); });
    EXPECT_EQ(m.rfind(bin.string() + ": ", 0), 0u) << m;
    const auto before = limit(Limit::MeshFaces);
    set_limit(Limit::MeshFaces, 1u << 30);
    std::string short_stl(80, ' ');
    short_stl += std::string("\x10\x00\x00\x00", 4);  // 16 triangles declared, none present
    const auto cut = write_text("cut.stl", short_stl);
    m = message_of([&] { (void)rig::read_mesh(cut, rig::parse_unit("cm")); });
    set_limit(Limit::MeshFaces, before);
    EXPECT_NE(m.find("declares 16 triangles but holds 0"), std::string::npos) << m;
}

// OpenMesh's OFF reader took '#' comments for data (a tetrahedron read as 10 vertices, or
// refused after seconds of work): comments are stripped first, a bad header named by line.
TEST(MeshReaders, OffCommentsAreStrippedAndBadHeadersNamed) {
    const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const auto commented = write_text("commented.off", "OFF\n# a tetrahedron\n4 4 0 # counts\n" + body + "# end\n");
    const auto m = rig::read_mesh(commented, rig::parse_unit("cm"));
    EXPECT_EQ(m.vertex_count(), 4);
    EXPECT_EQ(m.faces.size(), 4u);
    EXPECT_EQ(m.source, commented.string());
    const auto bad = write_text("bad_header.off", "OFF\nabc\n" + body);
    const std::string e = message_of([&] { (void)rig::read_mesh(bad, rig::parse_unit("cm")); });
    EXPECT_EQ(e.rfind(bad.string() + ":2: expected the OFF counts", 0), 0u) << e;
}

// OpenMesh's OFF reader trusts every count it reads (fuzz_mesh_off: a face of 4,294,967,295
// corners made it reserve 2 GiB): the body is walked first and each misreading refused, naming
// the line; files OpenMesh would read right still read, text and binary.
TEST(MeshReaders, OffBodiesOpenMeshWouldMisreadAreRefused) {
    const std::string points = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
    const std::string tetra = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const struct {
        const char* file;
        std::string text;
        const char* expected;  // the message after "<file>:"
    } bad[] = {
        {"corners.off", "OFF\n4 1 0\n" + points + "4294967295 0 1 2\n", "7: OFF face 0: a face of 4294967295 corners"},
        {"two_corners.off", "OFF\n4 1 0\n" + points + "2 0 1\n", "7: OFF face 0: a face of 2 corners"},
        {"past_vertices.off", "OFF\n4 1 0\n" + points + "3 0 1 4\n", "7: OFF face 0 names a vertex past the 4"},
        {"negative.off", "OFF\n4 1 0\n" + points + "3 0 -1 2\n", "7: OFF face 0: '-1' is not a whole number"},
        {"face_colour.off", "OFF\n4 2 0\n" + points + "3 0 1 2 255 0 0\n3 0 1 3\n",
         "7: OFF face 0: values after its corners"},
        {"nan.off", "OFF\n4 1 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n3 0 1 2\n", "4: OFF vertex 1: 'nan' is not a finite"},
        {"cut.off", "OFF\n4 4 0\n" + points + "3 0 2 1\n", " OFF is cut short: the file ends in face 1"},
        {"one_line.off", "OFF 4 4 0\n" + points + tetra, "1: expected the header 'OFF' alone on its line"},
        {"four_d.off", "4OFF\n4 4 0\n" + points + tetra, "1: OFF header '4OFF': 4-D"},
        {"binary_corners.off", [] {
             std::string s = "OFF BINARY\n";
             const auto u32 = [&](std::uint32_t u) { s.append(reinterpret_cast<const char*>(&u), 4); };
             u32(3), u32(1), u32(0);
             for (int k = 0; k < 9; ++k) u32(0);
             u32(0xffffffffu);
             return s;
         }(), " OFF face 0: a face of 4294967295 corners"},
        {"binary_cut.off", [] {
             std::string s = "OFF BINARY\n";
             const auto u32 = [&](std::uint32_t u) { s.append(reinterpret_cast<const char*>(&u), 4); };
             u32(1000), u32(1), u32(0);
             return s;
         }(), " binary OFF is cut short: 1000 vertices declared"},
    };
    for (const auto& c : bad) {
        SCOPED_TRACE(c.file);
        const auto p = write_text(c.file, c.text);
        const std::string m = message_of([&] { (void)rig::read_mesh(p, rig::parse_unit("cm")); });
        EXPECT_EQ(m.rfind(p.string() + ":" + c.expected, 0), 0u) << m;
    }
    // read as before: face colours under COFF, CRLF line ends, blank lines and an indented header,
    // and a binary tetrahedron
    const struct {
        const char* file;
        std::string text;
    } good[] = {
        {"colours.off", "COFF\n4 4 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n0 0 1 9 9 9\n"
                        "3 0 2 1 1 2 3\n3 0 1 3\n3 0 3 2\n3 1 2 3 4 5 6\n"},
        {"crlf.off", "OFF\r\n4 4 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n"},
        {"blank.off", "\n  OFF\n\n4 4 0\n" + points + "\n" + tetra},
        {"binary.off", [] {
             std::string s = "OFF BINARY\n";
             const auto u32 = [&](std::uint32_t u) { s.append(reinterpret_cast<const char*>(&u), 4); };
             const auto f32 = [&](float f) { s.append(reinterpret_cast<const char*>(&f), 4); };
             u32(4), u32(4), u32(0);
             for (const float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) f32(f);
             for (const std::uint32_t u : {3u, 0u, 2u, 1u, 3u, 0u, 1u, 3u, 3u, 0u, 3u, 2u, 3u, 1u, 2u, 3u}) u32(u);
             return s;
         }()},
    };
    for (const auto& c : good) {
        SCOPED_TRACE(c.file);
        const auto p = write_text(c.file, c.text);
        const auto m = rig::read_mesh(p, rig::parse_unit("cm"));
        EXPECT_EQ(m.vertex_count(), 4);
        EXPECT_EQ(m.faces.size(), 4u);
        EXPECT_NEAR(m.positions[1].x, 10.0, 1e-12);  // 1 cm
    }
}

// A writer killed by a signal in the middle of writing: the previous file is untouched and no
// temporary is left (the registry of rig/vocab/atomic_file.h removes it in the signal handler).
TEST(Interrupts, AWriterKilledMidWriteLeavesThePreviousFileAndNoTemporary) {
    for (const int sig : {SIGINT, SIGTERM}) {
        SCOPED_TRACE(sig);
        const fs::path out = scratch() / ("killed_" + std::to_string(sig) + ".json");
        write_file_atomically(out, [](std::ostream& os) { os << "previous\n"; });
        ASSERT_EQ(temporaries(), 0);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            write_file_atomically(out, [&](std::ostream& os) {
                os << std::string(1 << 20, 'x');
                os.flush();
                ::raise(sig);  // Ctrl-C / kill half way through
                os << "never\n";
            });
            ::_exit(0);
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        EXPECT_TRUE(WIFSIGNALED(status)) << "the writer must die of the signal, as without oris's handler";
        if (WIFSIGNALED(status)) {
            EXPECT_EQ(WTERMSIG(status), sig);
        }
        EXPECT_EQ(read_text(out), "previous\n");
        EXPECT_EQ(temporaries(), 0);
    }
}

TEST(Interrupts, ATemporaryFileIsRemovedOnSigterm) {
    const fs::path beside = scratch() / "audio.mp4";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const TemporaryFile tmp(beside, ".audio.tmp.wav");
        std::ofstream(tmp.path()) << "scratch";
        ::raise(SIGTERM);
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(temporaries(), 0);
}

// Two processes writing the same output at once: the result is one writer's complete file.
TEST(Concurrency, TwoWritersOfOneOutputLeaveOneCompleteFile) {
    const fs::path out = scratch() / "shared.txt";
    const std::string a(4 << 20, 'a'), b(3 << 20, 'b');
    pid_t children[2];
    for (int k = 0; k < 2; ++k) {
        children[k] = ::fork();
        ASSERT_GE(children[k], 0);
        if (children[k] == 0) {
            for (int round = 0; round < 5; ++round)
                write_file_atomically(out, [&](std::ostream& os) {
                    const std::string& text = k == 0 ? a : b;
                    for (std::size_t at = 0; at < text.size(); at += 4096) os << text.substr(at, 4096) << std::flush;
                });
            ::_exit(0);
        }
    }
    for (const pid_t c : children) {
        int status = 0;
        ASSERT_EQ(::waitpid(c, &status, 0), c);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    const std::string got = read_text(out);
    EXPECT_TRUE(got == a || got == b) << "size " << got.size();
    EXPECT_EQ(temporaries(), 0);
}

}  // namespace
}  // namespace oris
