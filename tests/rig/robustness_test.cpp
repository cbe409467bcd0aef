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
