// Lip geometry in the head frame and the adaptive smoother: properties on synthetic landmarks.

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "capture/lip_geometry.h"
#include "capture/one_euro.h"

namespace oris::capture {
namespace {

constexpr double kExactTol = 1e-9;  // pure arithmetic on doubles

// A frontal face in image pixels: eye corners 100 px apart, mouth below.
Points68 frontal_face(double openness_px) {
    Points68 p{};
    for (int i = 0; i < 68; ++i) p[static_cast<std::size_t>(i)] = {200.0 + 0.3 * i, 150.0 + 0.1 * i};
    p[36] = {150, 100};
    p[39] = {180, 100};
    p[42] = {220, 100};
    p[45] = {250, 100};
    p[48] = {175, 200};
    p[54] = {225, 200};
    p[51] = {200, 190};
    p[57] = {200, 212 + openness_px};
    p[62] = {200, 198};
    p[66] = {200, 198 + openness_px};
    return p;
}

Points68 transform(const Points68& p, double angle, double scale, glm::dvec2 shift) {
    Points68 out{};
    const double c = std::cos(angle), s = std::sin(angle);
    for (std::size_t i = 0; i < p.size(); ++i)
        out[i] = scale * glm::dvec2(c * p[i].x - s * p[i].y, s * p[i].x + c * p[i].y) + shift;
    return out;
}

TEST(LipGeometry, FrontalFaceGivesImageDistances) {
    const auto img = frontal_face(6.0);
    const auto h = to_head_frame(img, 0, 0, 100.0);
    const auto d = lip_dimensions(h, h);
    EXPECT_NEAR(*d[LipDim::Width], 50.0, kExactTol);
    EXPECT_NEAR(*d[LipDim::Openness], 6.0, kExactTol);
    EXPECT_NEAR(*d[LipDim::OuterHeight], 28.0, kExactTol);
    EXPECT_NEAR(*d[LipDim::UpperRaise], 0.0, kExactTol);
    EXPECT_FALSE(d[LipDim::Protrusion].has_value()) << "a frontal view must not invent protrusion";
}

TEST(LipGeometry, InvariantToRollScaleAndShift) {
    const auto img = frontal_face(6.0);
    const auto ref = lip_dimensions(to_head_frame(img, 0, 0, 100.0), to_head_frame(img, 0, 0, 100.0));
    for (double angle : {-0.4, 0.1, 0.3})
        for (double scale : {0.5, 1.7}) {
            const auto moved = transform(img, angle, scale, {31.0, -12.0});
            const auto h = to_head_frame(moved, 0, 0, 100.0);
            const auto d = lip_dimensions(h, h);
            for (auto dim : {LipDim::Width, LipDim::Openness, LipDim::OuterHeight})
                ASSERT_NEAR(*d[dim], *ref[dim], 1e-6) << "angle " << angle << " scale " << scale;
        }
}

TEST(LipGeometry, YawForeshorteningIsUndone) {
    // A head turned by 30 degrees shows horizontal distances times cos(30).
    const double yaw = std::numbers::pi / 6;
    auto img = frontal_face(6.0);
    for (auto& q : img) q.x = 200.0 + (q.x - 200.0) * std::cos(yaw);
    const auto h = to_head_frame(img, yaw, 0, 100.0);
    EXPECT_NEAR(*lip_dimensions(h, h)[LipDim::Width], 50.0, 1e-6);
    EXPECT_NEAR(face_scale_px(img, yaw), 100.0, 1e-6);
}

TEST(LipGeometry, RelativeDimensionsAgainstNeutral) {
    const auto neutral = to_head_frame(frontal_face(0.0), 0, 0, 100.0);
    auto img = frontal_face(10.0);
    img[51].y -= 2.0;  // upper lip up by 2 px
    img[48].y -= 3.0;  // right corner up by 3 px
    const auto d = lip_dimensions(to_head_frame(img, 0, 0, 100.0), neutral);
    EXPECT_NEAR(*d[LipDim::UpperRaise], 2.0, kExactTol);
    EXPECT_NEAR(*d[LipDim::LowerDrop], 10.0, kExactTol);
    EXPECT_NEAR(*d[LipDim::CornerRaiseR], 3.0, kExactTol);
    EXPECT_NEAR(*d[LipDim::CornerRaiseL], 0.0, kExactTol);
}

// The smoother: noise is reduced when still, and a two-frame closure keeps its depth.
constexpr double kRate = 25.0;
constexpr double kClosureKeep = 0.8;  // a /p/ closure must keep >= 80 % of its depth

TEST(OneEuro, ReducesNoiseOfAStillSignal) {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::vector<double> x(200);
    for (auto& v : x) v = 1.0 + noise(rng);
    const auto y = smooth_series(x, kRate, {});
    double ex = 0, ey = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        ex += (x[i] - 1.0) * (x[i] - 1.0);
        ey += (y[i] - 1.0) * (y[i] - 1.0);
    }
    EXPECT_LT(ey, 0.5 * ex) << "rms noise should drop by more than sqrt(2)";
}

TEST(OneEuro, KeepsFastClosuresAndDoesNotLag) {
    // Openness in face-scale units: 0.15 open, closed (0) for two frames at 40 and 41.
    std::vector<double> x(80, 0.15);
    x[40] = x[41] = 0.0;
    const auto y = smooth_series(x, kRate, {});
    const double depth = 0.15 - std::min(y[40], y[41]);
    EXPECT_GE(depth, kClosureKeep * 0.15);
    // No lag: the minimum stays on the closure.
    const auto m = std::min_element(y.begin(), y.end()) - y.begin();
    EXPECT_TRUE(m == 40 || m == 41) << "minimum at frame " << m;
}

TEST(OneEuro, MovingAverageWouldFlattenTheClosure) {
    // The reason for an adaptive filter: a 5-tap moving average keeps only 40 % of the depth.
    std::vector<double> x(80, 0.15);
    x[40] = x[41] = 0.0;
    double avg = 0;
    for (int k = -2; k <= 2; ++k) avg += x[static_cast<std::size_t>(40 + k)] / 5.0;
    EXPECT_LT(0.15 - avg, kClosureKeep * 0.15);
}

}  // namespace
}  // namespace oris::capture
