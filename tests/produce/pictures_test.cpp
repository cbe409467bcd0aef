// Pictures: the lip plot has the requested size and shows its curves; library sheet tiles carry
// their labels (the label corner differs from an unlabelled render, the rest does not).

#include <gtest/gtest.h>

#include <cmath>

#include "library/posture.h"
#include "media/face_image.h"
#include "media/plot.h"
#include "produce/pose.h"
#include "produce_support.h"
#include "rig/deform.h"

namespace oris::produce {
namespace {

//! A labelled corner changes at least this many pixels (a one-character label at 96 px).
constexpr int kMinLabelPixels = 40;
//! Share of a plot's pixels that are not background: axes, grid, text and curves.
constexpr double kMinInkShare = 0.02;
//! The label plate stays within this many pixels of a tile's top edge at 96 px.
constexpr int kLabelBand = 32;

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

TEST(LibrarySheet, TilesAreLabelled) {
    const auto& face = test::makehuman_face();
    const auto& lib = test::makehuman_library();
    constexpr int kTile = 96, kGap = 4, kColumns = 8;
    const auto sheet = library_sheet(lib, face, SheetContent::Visemes, {}, kTile, kColumns);
    ASSERT_EQ(sheet.tiles, static_cast<std::size_t>(library::kVisemeCount));
    const int rows = (library::kVisemeCount + kColumns - 1) / kColumns;
    ASSERT_EQ(sheet.image.width, kColumns * kTile + (kColumns + 1) * kGap);
    ASSERT_EQ(sheet.image.height, rows * kTile + (rows + 1) * kGap);
    // the same tiles unlabelled: viseme 0 (top left) and viseme 9 "ah" (second row, second tile)
    const rig::Deformer deformer(face.rig, face.mesh);
    render::Renderer renderer(kTile, kTile);
    for (const int v : {0, 9}) {
        const auto plain = media::render_face(
            renderer, face, deformer.pose(library::posture(lib, face.rig, v, {}, 1.0)),
            render::View::Front, false);
        const int ox = kGap + (v % kColumns) * (kTile + kGap),
                  oy = kGap + (v / kColumns) * (kTile + kGap);
        int in_band = 0, outside = 0;
        for (int y = 0; y < kTile; ++y)
            for (int x = 0; x < kTile; ++x)
                if (pixel(sheet.image, ox + x, oy + y) != pixel(plain, x, y))
                    ++(y < kLabelBand && x < kTile / 2 + kLabelBand ? in_band : outside);
        EXPECT_GE(in_band, kMinLabelPixels) << "viseme " << v << " has no label";
        EXPECT_EQ(outside, 0) << "viseme " << v << ": the label spills over the face";
    }
}

TEST(LibrarySheet, EmotionsMakeTwoRowsOfThree) {
    const auto sheet = library_sheet(test::makehuman_library(),
                                     test::makehuman_face(),
                                     SheetContent::Emotions,
                                     {},
                                     64,
                                     8);
    EXPECT_EQ(sheet.tiles, static_cast<std::size_t>(library::kEmotionCount));
    EXPECT_EQ(sheet.image.width, 3 * 64 + 4 * 4);
    EXPECT_EQ(sheet.image.height, 2 * 64 + 3 * 4);
}

}  // namespace
}  // namespace oris::produce
