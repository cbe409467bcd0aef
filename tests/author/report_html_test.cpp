// author::validation_report_html: one entry per library entry, valid embedded PNGs, the same
// bytes for the same inputs; author::base64 against RFC 4648's vectors.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "author/report_html.h"
#include "author/validate.h"
#include "author_support.h"

namespace oris::author::test {
namespace {


constexpr int kWidth = 80, kHeight = 60;  // small renders: the test is about the page

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

//! Decodes standard base64; nullopt for a character outside the alphabet or a bad length.
std::optional<std::vector<std::uint8_t>> decode_base64(const std::string& s) {
    if (s.size() % 4 != 0) return std::nullopt;
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<std::uint8_t> out;
    for (std::size_t i = 0; i < s.size(); i += 4) {
        unsigned v = 0;
        int pad = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const char c = s[i + k];
            if (c == '=' && i + 4 == s.size() && k >= 2) {
                ++pad;
                v <<= 6;
                continue;
            }
            const int x = value(c);
            if (x < 0 || pad > 0) return std::nullopt;
            v = (v << 6) | static_cast<unsigned>(x);
        }
        out.push_back(static_cast<std::uint8_t>(v >> 16));
        if (pad < 2) out.push_back(static_cast<std::uint8_t>(v >> 8));
        if (pad < 1) out.push_back(static_cast<std::uint8_t>(v));
    }
    return out;
}

std::uint32_t big_endian(const std::vector<std::uint8_t>& b, std::size_t at) {
    return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) |
           (std::uint32_t(b[at + 2]) << 8) | std::uint32_t(b[at + 3]);
}

std::size_t count(const std::string& page, const std::string& what) {
    std::size_t n = 0;
    for (auto at = page.find(what); at != std::string::npos; at = page.find(what, at + 1)) ++n;
    return n;
}

TEST(Base64, Rfc4648Vectors) {
    EXPECT_EQ(base64(bytes("")), "");
    EXPECT_EQ(base64(bytes("f")), "Zg==");
    EXPECT_EQ(base64(bytes("fo")), "Zm8=");
    EXPECT_EQ(base64(bytes("foo")), "Zm9v");
    EXPECT_EQ(base64(bytes("foob")), "Zm9vYg==");
    EXPECT_EQ(base64(bytes("fooba")), "Zm9vYmE=");
    EXPECT_EQ(base64(bytes("foobar")), "Zm9vYmFy");
    const std::vector<std::uint8_t> all = {0x00, 0xff, 0xfe, 0x80, 0x7f};
    EXPECT_EQ(decode_base64(base64(all)), all);
}

//! The report of the library built on `face` with viseme aa's jaw opened too far.
std::string page(const std::string& face) {
    auto lib = built(face).library;
    lib.visemes[static_cast<std::size_t>(library::viseme_index("aa"))].contractions[0] += 0.3;
    const auto v = validate_library(lib, rigged(face), kFitToleranceMm);
    return validation_report_html(v, "lib<&>.json", rigged(face), kWidth, kHeight);
}

TEST_P(AuthorTest, OneEntryPerLibraryEntryWithValidPngs) {
    const std::string p = page(GetParam());
    constexpr std::size_t kEntries = library::kVisemeCount + library::kEmotionCount;
    EXPECT_EQ(count(p, "<div class=entry>"), kEntries);
    EXPECT_EQ(count(p, " (viseme): "), static_cast<std::size_t>(library::kVisemeCount));
    EXPECT_EQ(count(p, " (emotion): "), static_cast<std::size_t>(library::kEmotionCount));
    EXPECT_EQ(count(p, "<h3 class=fail>aa (viseme): FAIL</h3>"), 1u);
    EXPECT_NE(p.find("lib&lt;&amp;&gt;.json"), std::string::npos);  // the name escaped
    EXPECT_EQ(p.find("lib<&>.json"), std::string::npos);
    const std::string prefix = "src=\"data:image/png;base64,";
    std::size_t images = 0;
    for (auto at = p.find(prefix); at != std::string::npos; at = p.find(prefix, at + 1)) {
        const auto begin = at + prefix.size();
        const auto end = p.find('"', begin);
        ASSERT_NE(end, std::string::npos);
        const auto png = decode_base64(p.substr(begin, end - begin));
        ASSERT_TRUE(png) << "image " << images << " is not base64";
        ASSERT_GE(png->size(), 24u);
        const std::vector<std::uint8_t> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png->begin())) << images;
        EXPECT_EQ(big_endian(*png, 16), static_cast<std::uint32_t>(kWidth)) << images;  // IHDR
        EXPECT_EQ(big_endian(*png, 20), static_cast<std::uint32_t>(kHeight)) << images;
        ++images;
    }
    EXPECT_EQ(images, 2 * kEntries);  // front and profile
}

// Names from input files (library path, rig id, entry names, reasons) are text, never markup.
TEST_P(AuthorTest, HostileNamesAreEscaped) {
    const std::string hostile = "<script>alert('x')</script>";
    auto face = rigged(GetParam());
    face.rig.id = hostile;
    auto v = validate_library(built(GetParam()).library, face, kFitToleranceMm);
    ASSERT_GE(v.verdicts.size(), 2u);
    v.verdicts[0].name = hostile;
    v.verdicts[1].checked = false;
    v.verdicts[1].why = "source " + hostile + " & \"quoted\"";
    const std::string p = validation_report_html(v, hostile + ".json", face, kWidth, kHeight);
    EXPECT_EQ(p.find("<script"), std::string::npos);
    EXPECT_EQ(p.find("alert('x')"), std::string::npos);
    EXPECT_GE(count(p, "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"), 4u);  // title, library, rig, entry
    EXPECT_NE(p.find("source &lt;script&gt;"), std::string::npos);
    EXPECT_NE(p.find("&amp; &quot;quoted&quot;"), std::string::npos);
}

TEST_P(AuthorTest, TheSameInputsGiveTheSameBytes) {
    EXPECT_EQ(page(GetParam()), page(GetParam()));
}

}  // namespace
}  // namespace oris::author::test
