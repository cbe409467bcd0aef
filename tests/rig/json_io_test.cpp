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

}  // namespace
}  // namespace oris
