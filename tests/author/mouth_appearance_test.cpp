// The mouth-appearance feature of the identification observer (author/mouth_appearance.h) on
// drawn pictures with a known dark area, and the rig's mouth render it reads (media::render_mouth:
// the projected landmarks land on the lips; an open jaw shows more cavity than the rest).

#include <gtest/gtest.h>

#include <cmath>

#include "author/mouth_appearance.h"
#include "author_support.h"
#include "media/face_image.h"
#include "rig/deform.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::author {
namespace {

constexpr double kAreaTol = 0.02;  // relative: pixel centres on the polygon's edge

// A 100 x 100 skin-coloured picture with a dark rectangle [x0, x1) x [y0, y1); the outer lip
// contour is the square 20..80 (12 points around it).
struct Picture {
    int w = 100, h = 100;
    std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(100 * 100 * 3);
    std::array<glm::dvec2, kMouthPointCount> mouth{};
    Picture(int x0, int x1, int y0, int y1, std::array<std::uint8_t, 3> inside) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const bool in = x >= x0 && x < x1 && y >= y0 && y < y1;
                const std::array<std::uint8_t, 3> c = in ? inside : std::array<std::uint8_t, 3>{220, 170, 140};
                for (int k = 0; k < 3; ++k) rgb[static_cast<std::size_t>((y * w + x) * 3 + k)] = c[static_cast<std::size_t>(k)];
            }
        const double sq[12][2] = {{20, 50}, {20, 20}, {40, 20}, {50, 20}, {60, 20}, {80, 20},
                                  {80, 50}, {80, 80}, {60, 80}, {50, 80}, {40, 80}, {20, 80}};
        for (int i = 0; i < 12; ++i) mouth[static_cast<std::size_t>(i)] = {sq[i][0], sq[i][1]};
    }
};

TEST(MouthAppearance, MeasuresTheDarkAreaInsideTheLipContourPerFaceScaleSquared) {
    const Picture p(30, 70, 45, 55, {20, 10, 10});  // 40 x 10 px of cavity
    const auto a = mouth_appearance(p.w, p.h, p.rgb, p.mouth, 50.0);
    EXPECT_NEAR(a.cavity, 400.0 / 2500.0, kAreaTol * 400.0 / 2500.0);
    EXPECT_EQ(a.teeth, 0.0);
    // Twice the face scale: a quarter of the area.
    EXPECT_NEAR(mouth_appearance(p.w, p.h, p.rgb, p.mouth, 100.0).cavity, a.cavity / 4, 1e-12);
    // Dark outside the lip contour does not count.
    const Picture outside(0, 15, 0, 100, {20, 10, 10});
    EXPECT_EQ(mouth_appearance(outside.w, outside.h, outside.rgb, outside.mouth, 50.0).cavity, 0.0);
    // Bright grey inside is teeth, not cavity; red lips are neither.
    const Picture teeth(30, 70, 45, 55, {235, 230, 222});
    const auto t = mouth_appearance(teeth.w, teeth.h, teeth.rgb, teeth.mouth, 50.0);
    EXPECT_EQ(t.cavity, 0.0);
    EXPECT_NEAR(t.teeth, 400.0 / 2500.0, kAreaTol * 400.0 / 2500.0);
    const Picture lips(20, 80, 20, 80, {190, 60, 70});
    const auto l = mouth_appearance(lips.w, lips.h, lips.rgb, lips.mouth, 50.0);
    EXPECT_EQ(l.cavity + l.teeth, 0.0);
}

TEST(MouthAppearance, RejectsBadInput) {
    const Picture p(30, 70, 45, 55, {20, 10, 10});
    EXPECT_THROW(mouth_appearance(p.w, p.h + 1, p.rgb, p.mouth, 50.0), InvalidInput);
    EXPECT_THROW(mouth_appearance(p.w, p.h, p.rgb, p.mouth, 0.0), InvalidInput);
}

TEST(MouthAppearance, TheRigsMouthRenderShowsMoreCavityWithTheJawOpen) {
    const auto face = rig::load_rigged_face(oris::test::samples() / "makehuman" / "rig.json");
    render::Renderer renderer(96, 96, render::kStillSamples);
    const rig::Deformer deformer(face.rig, face.mesh);
    std::vector<glm::dvec3> rest, open;
    deformer.pose(Activations{}, rest);
    Activations a{};
    a[kJawId] = 0.6;
    deformer.pose(a, open);
    const auto r = media::render_mouth(renderer, face, rest);
    const auto o = media::render_mouth(renderer, face, open);
    // framed like a video crop: the mouth spans about half the picture, centred
    const double width_px = glm::length(r.mouth_px[0] - r.mouth_px[6]);
    EXPECT_GT(width_px, 0.3 * 96);
    EXPECT_LT(width_px, 0.7 * 96);
    EXPECT_NEAR(0.5 * (r.mouth_px[0].x + r.mouth_px[6].x), 48.0, 4.0);
    EXPECT_GT(r.face_scale_px, width_px);
    const auto ra = mouth_appearance(r.image.width, r.image.height, r.image.rgb, r.mouth_px, r.face_scale_px);
    const auto oa = mouth_appearance(o.image.width, o.image.height, o.image.rgb, o.mouth_px, o.face_scale_px);
    EXPECT_GT(oa.cavity, ra.cavity + 0.005);
}

}  // namespace
}  // namespace oris::author
