// Pictures: the lip plot has the requested size and shows its curves; library sheet cells carry
// their caption strips (the pictures are the unlabelled renders; the strip under each has text),
// and so does every contact sheet PNG the demo writes, read back from disk.

#include <gtest/gtest.h>

#include <cmath>

#include "library/posture.h"
#include "library/tongue.h"
#include "media/face_image.h"
#include "media/plot.h"
#include "produce/demo.h"
#include "produce/pose.h"
#include "produce_support.h"
#include "support/faces.h"
#include "rig/deform.h"

namespace oris::produce {
namespace {

//! Share of a plot's pixels that are not background: axes, grid, text and curves.
constexpr double kMinInkShare = 0.02;

std::array<std::uint8_t, 3> pixel(const render::Image& img, int x, int y) {
    const auto* p = &img.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                              static_cast<std::size_t>(x)) *
                             3];
    return {p[0], p[1], p[2]};
}

bool has_colour(const render::Image& img, const unsigned char rgb[3]) {
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (pixel(img, x, y) == std::array<std::uint8_t, 3>{rgb[0], rgb[1], rgb[2]}) return true;
    return false;
}

TEST(Plot, HasTheRequestedSizeAndShowsItsCurves) {
    std::vector<double> times;
    media::PlotSeries w{"width", {40, 90, 200}, {}}, h{"openness", {210, 50, 40}, {}};
    for (int i = 0; i < 50; ++i) {
        times.push_back(i * 0.04);
        w.values.push_back(50 + 5 * std::sin(i * 0.3));
        h.values.push_back(i == 20 ? NAN : 10 + 8 * std::sin(i * 0.2));  // a gap
    }
    const std::vector<media::PlotLabel> labels = {{0, 1, "_"}, {1, 1.5, "aa"}, {1.5, 2, "m"}};
    for (const auto& [width, height] : {std::pair{900, 400}, std::pair{1280, 520}}) {
        const auto img = media::plot_lips(times, {w, h}, labels, "a test plot", width, height);
        ASSERT_EQ(img.width, width);
        ASSERT_EQ(img.height, height);
        ASSERT_EQ(img.rgb.size(), static_cast<std::size_t>(width * height * 3));
        std::size_t ink = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                if (pixel(img, x, y) != std::array<std::uint8_t, 3>{255, 255, 255}) ++ink;
        EXPECT_GT(static_cast<double>(ink) / (width * height), kMinInkShare);
        EXPECT_TRUE(has_colour(img, w.rgb)) << "the width curve is drawn in its colour";
        EXPECT_TRUE(has_colour(img, h.rgb)) << "the openness curve is drawn in its colour";
    }
}

// A caption strip is drawn: most of its pixels are the strip colour, and its text inks at least
// this many of them (lighter than the strip by kInkStep in every channel; "_" over "silence" on
// a 48-pixel cell, the smallest caption, inks ~25).
constexpr int kMinCaptionTextPixels = 12;
constexpr int kInkStep = 60;
constexpr double kMinStripShare = 0.5;

//! Checks the caption strip under every cell of a labelled sheet read back from disk or memory.
void expect_caption_strips(const render::Image& sheet, int cells, int columns, int tile_w, int tile_h,
                           const std::string& what) {
    const int strip = media::caption_strip_height(tile_w);
    for (int i = 0; i < cells; ++i) {
        const auto [ox, oy] = media::labelled_cell_origin(i, columns, tile_w, tile_h);
        ASSERT_LE(oy + tile_h + strip, sheet.height) << what << " cell " << i;
        int strip_colour = 0, bright = 0;
        for (int y = oy + tile_h; y < oy + tile_h + strip; ++y)
            for (int x = ox; x < ox + tile_w; ++x) {
                const auto p = pixel(sheet, x, y);
                if (p == media::kCaptionStripRgb) ++strip_colour;
                bool ink = true;
                for (int c = 0; c < 3; ++c) ink = ink && p[c] >= media::kCaptionStripRgb[c] + kInkStep;
                if (ink) ++bright;
            }
        EXPECT_GT(strip_colour, kMinStripShare * strip * tile_w) << what << " cell " << i << ": no caption strip";
        EXPECT_GE(bright, kMinCaptionTextPixels) << what << " cell " << i << ": the caption has no text";
    }
}

TEST(LibrarySheet, TilesAreLabelled) {
    const auto& face = test::makehuman_face();
    const auto& lib = test::makehuman_library();
    constexpr int kTile = 96, kGap = 4, kColumns = 8;
    const auto sheet = library_sheet(lib, face, SheetContent::Visemes, {}, kTile, kColumns);
    ASSERT_EQ(sheet.tiles, static_cast<std::size_t>(library::kVisemeCount));
    const int rows = (library::kVisemeCount + kColumns - 1) / kColumns;
    const int strip = media::caption_strip_height(kTile);
    ASSERT_EQ(sheet.image.width, kColumns * kTile + (kColumns + 1) * kGap);
    ASSERT_EQ(sheet.image.height, rows * (kTile + strip) + (rows + 1) * kGap);
    // the pictures are the unlabelled renders: viseme 0 (top left) and viseme 9 "ah"
    const rig::Deformer deformer(face.rig, face.mesh);
    render::Renderer renderer(kTile, kTile, render::kStillSamples);
    for (const int v : {0, 9}) {
        const auto plain = media::render_face(
            renderer, face, deformer.pose(library::posture(lib, face.rig, v, {}, 1.0)),
            render::View::Front, false);
        const auto [ox, oy] = media::labelled_cell_origin(v, kColumns, kTile, kTile);
        int differ = 0;
        for (int y = 0; y < kTile; ++y)
            for (int x = 0; x < kTile; ++x)
                if (pixel(sheet.image, ox + x, oy + y) != pixel(plain, x, y)) ++differ;
        EXPECT_EQ(differ, 0) << "viseme " << v << ": the label spills over the face";
    }
    expect_caption_strips(sheet.image, library::kVisemeCount, kColumns, kTile, kTile, "visemes");
}

// How many pixels two pictures of one size differ in.
int differing_pixels(const render::Image& a, const render::Image& b) {
    int n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) n += pixel(a, x, y) != pixel(b, x, y) ? 1 : 0;
    return n;
}

// A still with the mouth open shows its teeth and tongue: this many pixels at least differ from
// the same still without them (a 160-pixel frame; the open mouth covers ~400).
constexpr int kMinPartsPixels = 40;

// `oris pose` and `oris library pose` stills draw the teeth, gums, tongue and eyes in the tongue
// posture of the viseme, and the eyelid channels: the PNG write_pose writes is the picture
// face_picture makes (the sheets' cells), and differs from the one without parts.
TEST(PosePicture, DrawsTheMouthPartsAndTheEyelids) {
    const auto& face = test::makehuman_face();
    const auto& lib = test::makehuman_library();
    const auto parts = bundled_mouth_parts(face, test::samples());
    ASSERT_TRUE(parts.has_value());
    const int code = library::viseme_index("th");
    const Activations a = library::posture(lib, face.rig, code, {}, 1.0);
    const auto dir = test::fresh_dir("pose_parts");
    constexpr int kSize = 160;
    const ImageRequest image{render::View::Front, false, kSize, kSize};
    PoseChannels with;
    with.parts = &*parts;
    with.tongue = library::tongue_posture(code);
    (void)write_pose(face, a, dir / "with.png", image, with);
    (void)write_pose(face, a, dir / "without.png", image, {});
    const auto got = render::read_png(dir / "with.png"), bare = render::read_png(dir / "without.png");
    const rig::Deformer deformer(face.rig, face.mesh);
    render::Renderer renderer(kSize, kSize, render::kStillSamples);
    const auto want = face_picture(renderer, face, deformer, a, &*parts, with.tongue);
    EXPECT_EQ(differing_pixels(got, want), 0) << "write_pose draws what the sheets draw";
    EXPECT_GT(differing_pixels(got, bare), kMinPartsPixels) << "the teeth and tongue show";
    // the eyelid channels: a blink shuts the eyes in the still
    PoseChannels shut = with;
    shut.eyes[rig::kBlinkL] = shut.eyes[rig::kBlinkR] = 1.0;
    (void)write_pose(face, a, dir / "shut.png", image, shut);
    EXPECT_GT(differing_pixels(render::read_png(dir / "shut.png"), got), kMinPartsPixels) << "the lids close";
    // a library sheet with the parts draws each cell as face_picture does
    const auto sheet = library_sheet(lib, face, SheetContent::Visemes, {}, 64, 8, &*parts);
    render::Renderer small(64, 64, render::kStillSamples);
    const auto cell = face_picture(small, face, deformer, a, &*parts, with.tongue);
    const auto [ox, oy] = media::labelled_cell_origin(code, 8, 64, 64);
    int differ = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) differ += pixel(sheet.image, ox + x, oy + y) != pixel(cell, x, y) ? 1 : 0;
    EXPECT_EQ(differ, 0) << "the th cell has its teeth and tongue";
}

TEST(LibrarySheet, EmotionsMakeTwoRowsOfThree) {
    const auto sheet = library_sheet(test::makehuman_library(),
                                     test::makehuman_face(),
                                     SheetContent::Emotions,
                                     {},
                                     64,
                                     8);
    EXPECT_EQ(sheet.tiles, static_cast<std::size_t>(library::kEmotionCount));
    const int strip = media::caption_strip_height(64);
    EXPECT_EQ(sheet.image.width, 3 * 64 + 4 * 4);
    EXPECT_EQ(sheet.image.height, 2 * (64 + strip) + 3 * 4);
}

TEST(LibrarySheet, CaptionsNameTheVisemeWithItsExampleWord) {
    EXPECT_EQ(viseme_example(0), "silence");
    EXPECT_EQ(viseme_example(1), "as in \"beat\"");
    EXPECT_EQ(viseme_example(23), "as in \"poor\"") << "the table's * marker is not shown";
}

// The demo's contact sheet files, read back as PNGs: every cell of the muscle, emotion and
// viseme sheets has its caption strip with text in it.
TEST(DemoSheets, EveryContactSheetPngHasItsLabelStrips) {
    const auto out = std::filesystem::temp_directory_path() / "oris_produce_demo_sheets";
    std::filesystem::remove_all(out);
    constexpr int kSize = 96;
    const auto report = run_demo(test::samples(), out, kSize);
    ASSERT_FALSE(report.faces.empty());
    for (const auto& f : report.faces) {
        const auto dir = out / f.name;
        expect_caption_strips(render::read_png(dir / "muscles_contact_sheet.png"), kActuatorCount, 7, kSize, kSize,
                              f.name + " muscles");
        expect_caption_strips(render::read_png(dir / "emotions_contact_sheet.png"), library::kEmotionCount, 3, kSize,
                              kSize, f.name + " emotions");
        expect_caption_strips(render::read_png(dir / "visemes_contact_sheet.png"), library::kVisemeCount, 8,
                              kSize / 2, kSize / 2, f.name + " visemes");
    }
    std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace oris::produce
