// Lip closure (capture/detail/lip_closure.h): synthetic mouths with known pictures, and the
// bilabial closure of a bundled GRID clip.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "capture/detail/lip_closure.h"
#include "capture/key_postures.h"
#include "speech/labels.h"
#include "clips.h"

namespace oris::capture {
namespace {

using detail::ClosurePoints;

// A synthetic face region at GRID's size: face scale 65 px, a mouth 40 px wide centred at
// (100, 100), lips 16 px tall, on skin. The inner points are `gap_px` apart across the midline.
constexpr double kScale = 65.0;
constexpr double kCx = 100.0, kCy = 100.0, kHalfWidth = 20.0, kLipHalfHeight = 8.0;
const cv::Scalar kSkin(110, 170, 215), kLip(100, 110, 200), kMeetingLine(70, 75, 140);  // BGR
const cv::Scalar kCavity(25, 25, 40), kTeeth(175, 205, 215);

ClosurePoints mouth_points(double gap_px) {
    ClosurePoints p{};
    p[36] = {kCx - kScale / 2, kCy - 60};  // eye corners: |P36-P45| = the face scale
    p[45] = {kCx + kScale / 2, kCy - 60};
    // Outer contour 48..59 on an ellipse, from the right-of-image corner 48 (subject's right,
    // image left) over the top and back under the bottom.
    for (int k = 0; k < 12; ++k) {
        const double a = M_PI - k * (2 * M_PI / 12);
        p[static_cast<std::size_t>(48 + k)] = {kCx + kHalfWidth * std::cos(a), kCy - kLipHalfHeight * std::sin(a)};
    }
    // Inner contour: corners 60, 64; upper 61-63, lower 65-67 (67 under 61, 66 under 62, 65 under 63).
    const double h = 0.5 * gap_px, iw = 0.8 * kHalfWidth;
    p[60] = {kCx - iw, kCy};
    p[64] = {kCx + iw, kCy};
    const double xs[3] = {kCx - 0.5 * iw, kCx, kCx + 0.5 * iw};
    for (int k = 0; k < 3; ++k) {
        p[static_cast<std::size_t>(61 + k)] = {xs[k], kCy - h};
        p[static_cast<std::size_t>(67 - k)] = {xs[k], kCy + h};
    }
    return p;
}

// Skin, red lips, and between the inner lips (a band of `opening_px` on the midline) `inside`.
cv::Mat mouth_picture(double opening_px, const cv::Scalar& inside) {
    cv::Mat img(200, 200, CV_8UC3, kSkin);
    cv::ellipse(img, cv::Point(static_cast<int>(kCx), static_cast<int>(kCy)),
                cv::Size(static_cast<int>(kHalfWidth), static_cast<int>(kLipHalfHeight)), 0, 0, 360, kLip, cv::FILLED);
    if (opening_px > 0)
        cv::ellipse(img, cv::Point(static_cast<int>(kCx), static_cast<int>(kCy)),
                    cv::Size(static_cast<int>(0.8 * kHalfWidth), std::max(1, static_cast<int>(0.5 * opening_px))), 0, 0, 360,
                    inside, cv::FILLED);
    else  // closed: the lips' dark-red meeting line, one pixel
        cv::line(img, {static_cast<int>(kCx - 0.8 * kHalfWidth), static_cast<int>(kCy)},
                 {static_cast<int>(kCx + 0.8 * kHalfWidth), static_cast<int>(kCy)}, kMeetingLine, 1);
    return img;
}

TEST(LipClosure, ClosedSyntheticMouthReadsClosed) {
    // dlib's inner points 3 px apart (as on GRID's closures) around lips that meet.
    const auto e = detail::lip_closure(mouth_picture(0, kLip), mouth_points(3.0), kScale);
    ASSERT_TRUE(e.measured);
    EXPECT_TRUE(e.closed) << "gap " << e.gap << " redness " << e.redness_share << " luminance " << e.luminance_share;
    EXPECT_LE(e.gap, detail::kClosureMaxGap);
}

TEST(LipClosure, OpenSyntheticMouthsDoNotReadClosed) {
    // The same small inner gap, but a dark cavity or teeth between the lips.
    for (const auto& inside : {kCavity, kTeeth}) {
        const auto e = detail::lip_closure(mouth_picture(4.0, inside), mouth_points(3.0), kScale);
        ASSERT_TRUE(e.measured);
        EXPECT_FALSE(e.closed) << "redness " << e.redness_share << " luminance " << e.luminance_share;
    }
    // Lip-coloured all through, but dlib's gap too wide for a closure (an opening whatever the
    // picture shows: the inner points stand kClosureMaxGap * 1.5 apart).
    const auto wide = detail::lip_closure(mouth_picture(0, kLip), mouth_points(1.5 * detail::kClosureMaxGap * kScale), kScale);
    EXPECT_FALSE(wide.closed);
}

TEST(LipClosure, NoColourOrMouthAtTheBorderIsNotMeasured) {
    cv::Mat grey(200, 200, CV_8UC1, cv::Scalar(128));
    EXPECT_FALSE(detail::lip_closure(grey, mouth_points(3.0), kScale).measured);
    auto p = mouth_points(3.0);
    for (auto& q : p) q.x -= 95;  // the mouth's left half outside the picture
    EXPECT_FALSE(detail::lip_closure(mouth_picture(0, kLip), p, kScale).measured);
}

TEST(LipClosure, CloseInnerLipsMeetsOnTheMidline) {
    auto p = mouth_points(4.0);
    detail::close_inner_lips(p);
    EXPECT_DOUBLE_EQ(p[62].y, p[66].y);
    EXPECT_DOUBLE_EQ(p[62].y, kCy);
    EXPECT_DOUBLE_EQ(p[61].x, p[67].x);
    EXPECT_DOUBLE_EQ(p[60].x, kCx - 0.8 * kHalfWidth);  // the corners stay
}

// swwp2s ("set white with p two soon"): the /p/ of "p" closes the lips (by eye on its mouth
// crops); with closure its key posture's openness is 0, without it dlib's (above 0.5 mm). Its
// open vowel /ay/ of "white" is not closed.
TEST(LipClosure, BundledClipsBilabialReadsClosedAndItsVowelOpen) {
    if (!test::have_model()) GTEST_SKIP() << "dlib model not installed (libdlib-data)";
    const auto phones = speech::read_phone_segments(test::data() / "swwp2s.align", speech::LabelKind::Words,
                                                    speech::kDefaultDictionaryPath);
    auto key = [&](const LipTrack& t, const std::string& phone) {
        for (const auto& k : key_postures(t, phones))
            if (k.segment.label == phone && k.frame) return t.frames[static_cast<std::size_t>(*k.frame)];
        ADD_FAILURE() << "no key posture of " << phone;
        return LipFrame{};
    };
    CaptureOptions on, off;
    on.lip_closure = true;
    const LipTrack a = capture_video(test::data() / "swwp2s.mpg", on);
    const LipTrack b = capture_video(test::data() / "swwp2s.mpg", off);
    EXPECT_EQ(a.lip_closure.rfind("on: ", 0), 0u) << a.lip_closure;
    EXPECT_EQ(b.lip_closure, "off");
    const LipFrame p_on = key(a, "p"), p_off = key(b, "p");
    ASSERT_TRUE(p_on.mm[LipDim::Openness] && p_off.mm[LipDim::Openness]);
    EXPECT_DOUBLE_EQ(*p_on.mm[LipDim::Openness], 0.0);
    EXPECT_GT(*p_off.mm[LipDim::Openness], 0.5);  // dlib alone keeps the closed lips apart
    const LipFrame ay = key(a, "ay");
    ASSERT_TRUE(ay.mm[LipDim::Openness]);
    EXPECT_GT(*ay.mm[LipDim::Openness], 5.0);  // the open vowel stays open (13.4 mm without closure)
}

}  // namespace
}  // namespace oris::capture
