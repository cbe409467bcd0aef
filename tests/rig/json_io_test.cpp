// The JSON checks every file format shares (rig/vocab/json_io.h) and the text helpers
// (rig/vocab/text.h): round trips, and errors that name the file and the field.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"
#include "rig/vocab/text.h"
#include "rig/vocab/utf8.h"
#include "support/message_of.h"

namespace oris {
namespace {

namespace fs = std::filesystem;

using test::message_of;

struct TempFile {
    fs::path path;
    explicit TempFile(const std::string& text)
        : path(fs::temp_directory_path() /
               ("oris-json-io-" + std::to_string(::getpid()) +
                "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json")) {
        std::ofstream(path) << text;
    }
    ~TempFile() { fs::remove(path); }
};

TEST(JsonIo, LipDimensionsRoundTripWithUnobservedAsNull) {
    LipDimensions d;
    d[LipDim::Width] = 51.25;
    d[LipDim::Openness] = 0.0;
    const auto j = jsonio::lip_dims_to_json(d, "x");
    ASSERT_EQ(j.size(), static_cast<std::size_t>(kLipDimCount));  // every dimension, in order
    EXPECT_EQ(j.begin().key(), std::string(kLipDimNames[0]));
    const auto back = jsonio::lip_dims_from_json(nlohmann::json::parse(j.dump()), "x");
    for (int i = 0; i < kLipDimCount; ++i) EXPECT_EQ(back.mm[static_cast<std::size_t>(i)], d.mm[static_cast<std::size_t>(i)]);
}

TEST(JsonIo, NonFiniteIsNeverWrittenAndNeverRead) {
    LipDimensions d;
    d[LipDim::Openness] = std::numeric_limits<double>::quiet_NaN();
    const std::string w = message_of([&] { (void)jsonio::lip_dims_to_json(d, "frames[3].mm"); });
    EXPECT_NE(w.find("frames[3].mm.openness: not a finite number"), std::string::npos) << w;
    const std::string r = message_of([] {
        (void)jsonio::lip_dims_from_json(nlohmann::json::parse(R"({"width": "wide"})"), "t.mm");
    });
    EXPECT_NE(r.find("t.mm.width: expected a number or null"), std::string::npos) << r;
    const std::string u = message_of([] {
        (void)jsonio::lip_dims_from_json(nlohmann::json::parse(R"({"girth": 1})"), "t.mm");
    });
    EXPECT_NE(u.find("t.mm.girth: unknown lip dimension"), std::string::npos) << u;
}

TEST(JsonIo, DocumentsNameTheFileAndWhatWasExpected) {
    const TempFile good(R"({"format": "oris-example", "version": 1})");
    EXPECT_EQ(jsonio::read_document(good.path, "example", "oris-example")["version"], 1);
    const std::string fmt = message_of([&] { (void)jsonio::read_document(good.path, "example", "oris-other"); });
    EXPECT_NE(fmt.find(good.path.string() + ": format: expected \"oris-other\""), std::string::npos) << fmt;
    const TempFile broken("{\"format\": ");
    const std::string parse = message_of([&] { (void)jsonio::read_file(broken.path, "example"); });
    EXPECT_NE(parse.find(broken.path.string() + ": not valid JSON"), std::string::npos) << parse;
    const std::string missing = message_of([] { (void)jsonio::read_file("/nonexistent/x.json", "example file"); });
    EXPECT_NE(missing.find("/nonexistent/x.json: cannot open example file"), std::string::npos) << missing;
}

TEST(Text, LowerExtension) {
    EXPECT_EQ(lower_extension("clip.MP4"), ".mp4");
    EXPECT_EQ(lower_extension("/a.b/track"), "");
    EXPECT_EQ(to_lower_ascii("AH0 Sil"), "ah0 sil");
}

TEST(Text, Utf8IsWhatJsonCanHold) {
    for (const std::string& ok : std::vector<std::string>{"", "s1", "Jos\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x98\x80", "\xf4\x8f\xbf\xbf",
                                 std::string("a\0b", 3)}) {
        EXPECT_TRUE(is_utf8(ok)) << ok;
        EXPECT_NO_THROW((void)nlohmann::json(ok).dump()) << ok;
    }
    // Latin-1, a lone continuation, overlong, a surrogate, past U+10FFFF, cut short
    for (const std::string& bad : std::vector<std::string>{"Jos\xe9", "\x80", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80",
                                  "\xf5\x80\x80\x80", "\xe2\x82", "\xf0\x9f\x98"}) {
        EXPECT_FALSE(is_utf8(bad)) << bad;
        EXPECT_THROW((void)nlohmann::json(bad).dump(), nlohmann::json::type_error) << bad;
    }
}

// What a reader's message shows of a bad field: the UTF-8 as it is, each other byte and NUL as
// \xNN (so the message is UTF-8 itself); and what is wrong with it.
TEST(Text, ShowBytesAndTextDefect) {
    EXPECT_EQ(show_bytes("Jos\xe9 \xc3\xa9"), "Jos\\xE9 \xc3\xa9");
    EXPECT_EQ(show_bytes(std::string("a\0b", 3)), "a\\x00b");
    EXPECT_EQ(show_bytes("\xe2\x82"), "\\xE2\\x82");  // a sequence cut short: byte by byte
    const std::string long_bad(200, '\xff');
    EXPECT_TRUE(is_utf8(show_bytes(long_bad)));
    EXPECT_LT(show_bytes(long_bad).size(), 100u) << "cut after about 80 bytes";
    EXPECT_EQ(text_defect("s1"), "");
    EXPECT_EQ(text_defect("Jos\xe9"), "is not UTF-8 text ('Jos\\xE9')");
    EXPECT_EQ(text_defect(std::string("a\0b", 3)), "holds a NUL byte ('a\\x00b')");
}

// The writers' check before dump(): the first string or key that is not UTF-8 is named by its
// path in the document; a UTF-8 document (NUL included: JSON escapes it) passes.
TEST(JsonIo, CheckUtf8NamesTheField) {
    nlohmann::ordered_json j = {{"id", "s1"}, {"mesh", {{"path", "Jos\xe9.obj"}}}};
    EXPECT_EQ(message_of([&] { jsonio::check_utf8(j, "r.json"); }),
              "r.json: mesh.path: 'Jos\\xE9.obj' is not UTF-8 text; a JSON file holds UTF-8 only (rename the "
              "file, or pass UTF-8)");
    j = {{"sources", {"a.mpg", "b\xff.mpg"}}};
    EXPECT_NE(message_of([&] { jsonio::check_utf8(j, "t.json"); }).find("t.json: sources[1]: 'b\\xFF.mpg'"),
              std::string::npos);
    j = {{"shapes", {{"jaw\xe9", 1}}}};
    EXPECT_NE(message_of([&] { jsonio::check_utf8(j, "m.json"); }).find("m.json: shapes (a key): 'jaw\\xE9'"),
              std::string::npos);
    j = {{"id", std::string("a\0b", 3)}, {"x", {1, 2.5, nullptr, true}}, {"name", "Jos\xc3\xa9"}};
    EXPECT_NO_THROW(jsonio::check_utf8(j, "ok.json"));
    EXPECT_NO_THROW((void)j.dump());
}

}  // namespace
}  // namespace oris
