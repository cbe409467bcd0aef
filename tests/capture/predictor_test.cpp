// The shape predictor (capture/detail/landmark_predictor.h, our cascade over dlib's repacked
// model) against dlib's own dlib::shape_predictor on real GRID frames: the same 68 points. And
// the face detector (capture/detail/face_detector.h, dlib's five HOG filters with the front one
// first) against dlib's frontal_face_detector: the same largest box.

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <random>
#include <vector>

#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_processing/shape_predictor.h>
#include <dlib/opencv/cv_image.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/detail/face_detector.h"
#include "capture/detail/landmark_predictor.h"
#include "clips.h"

namespace oris::capture {
namespace {

// Both give whole pixels (dlib rounds its points), and ours does dlib's arithmetic in the same
// order, so the points must be equal: any difference would be a whole pixel.
constexpr double kSamePointTolPx = 0.01;
constexpr int kFramesPerClip = 75;
constexpr double kBoxJitter = 0.08;  // box centre shift and size change, fraction of its size

struct Reference {
    dlib::shape_predictor dlib_predictor;
    std::unique_ptr<detail::LandmarkPredictor> ours_baseline, ours_avx2;
};

const Reference& reference() {
    static std::unique_ptr<Reference> r;
    if (!r) {
        r = std::make_unique<Reference>();
        dlib::deserialize(std::string(kDefaultModelPath)) >> r->dlib_predictor;
        r->ours_baseline = detail::load_landmark_predictor(kDefaultModelPath, false);
        if (detail::cpu_has_avx2()) r->ours_avx2 = detail::load_landmark_predictor(kDefaultModelPath, true);
    }
    return *r;
}

// The box-to-image transform with pinv taken once (detail::box_to_image) against dlib's own
// unnormalizing_tform, on boxes of every size and place a 4K frame holds, negative corners
// included: the same doubles, compared bit for bit.
TEST(BoxToImage, SameDoublesAsDlibsUnnormalizingTform) {
    std::mt19937 rng(12);
    std::uniform_int_distribution<long> corner(-200, 3840), side(1, 2000);
    for (int k = 0; k < 20000; ++k) {
        const long x = corner(rng), y = corner(rng);
        const dlib::rectangle r(x, y, x + side(rng) - 1, y + side(rng) - 1);
        const auto ours = detail::box_to_image(r), theirs = dlib::impl::unnormalizing_tform(r);
        for (long i = 0; i < 2; ++i) {
            for (long j = 0; j < 2; ++j) ASSERT_EQ(ours.get_m()(i, j), theirs.get_m()(i, j)) << r;
            ASSERT_EQ(ours.get_b()(i), theirs.get_b()(i)) << r;
        }
    }
}

class PredictorMatchesDlib : public ::testing::TestWithParam<std::string> {
protected:
    void SetUp() override {
        if (!test::have_model()) GTEST_SKIP() << "dlib model not installed (libdlib-data)";
    }
};

// Every frame of the clip, on the detector's box of the first frame and on jittered copies of it
// (some reaching past the picture's edge, where feature pixels read 0).
TEST_P(PredictorMatchesDlib, SamePointsOnGridFrames) {
    const Reference& ref = reference();
    EXPECT_STREQ(ref.ours_baseline->build(), "baseline");
    if (ref.ours_avx2) {
        EXPECT_STREQ(ref.ours_avx2->build(), "avx2");
    }
    cv::VideoCapture cap((test::data() / (GetParam() + ".mpg")).string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(cap.isOpened());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-kBoxJitter, kBoxJitter);
    dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
    std::optional<dlib::rectangle> face;
    cv::Mat img, grey;
    int frames = 0, predictions = 0;
    double worst = 0;
    while (cap.read(img) && !img.empty()) {
        cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
        dlib::cv_image<unsigned char> dimg(grey);
        if (!face) {
            const auto faces = detector(dimg);
            ASSERT_FALSE(faces.empty()) << "no face on the first frame";
            face = faces.front();
        }
        std::vector<dlib::rectangle> boxes{*face};
        for (int k = 0; k < 2; ++k) {
            const double w = static_cast<double>(face->width());
            const double s = 1.0 + jitter(rng), cx = dlib::center(*face).x() + w * jitter(rng) * 3,
                         cy = dlib::center(*face).y() + w * jitter(rng);
            const long half = std::lround(0.5 * w * s);
            boxes.emplace_back(std::lround(cx) - half, std::lround(cy) - half, std::lround(cx) + half,
                               std::lround(cy) + half);
        }
        if (frames == 0) {  // the face box moved half out of the picture at each edge
            const long w = static_cast<long>(face->width()), h = static_cast<long>(face->height());
            const long W = grey.cols, H = grey.rows;
            for (const auto& [x, y] : {std::pair{-w / 2, face->top()}, std::pair{W - w / 2, face->top()},
                                       std::pair{face->left(), -h / 2}, std::pair{face->left(), H - h / 2}})
                boxes.emplace_back(x, y, x + w - 1, y + h - 1);
        }
        for (const auto& b : boxes) {
            const auto expected = ref.dlib_predictor(dimg, b);
            const cv::Rect box(static_cast<int>(b.left()), static_cast<int>(b.top()), static_cast<int>(b.width()),
                               static_cast<int>(b.height()));
            for (const auto* ours : {ref.ours_baseline.get(), ref.ours_avx2.get()}) {
                if (!ours) continue;
                const auto got = ours->predict(grey, box);
                for (unsigned i = 0; i < 68; ++i) {
                    const double d = std::max(std::abs(got[i].x - static_cast<double>(expected.part(i).x())),
                                              std::abs(got[i].y - static_cast<double>(expected.part(i).y())));
                    worst = std::max(worst, d);
                    ASSERT_LE(d, kSamePointTolPx) << GetParam() << " frame " << frames << " point " << i << " ("
                                                  << ours->build() << " build), box " << b;
                }
                ++predictions;
            }
        }
        ++frames;
    }
    EXPECT_EQ(frames, kFramesPerClip);
    std::cout << "[ same     ] " << GetParam() << ": " << predictions << " predictions, worst difference "
              << worst << " px\n";
}

INSTANTIATE_TEST_SUITE_P(Grid, PredictorMatchesDlib, ::testing::ValuesIn(test::grid_clips()));

// The front filter first, the other four only when it finds nothing: on every frame of the
// bundled clips (and on a flat grey frame, and the clips' frames turned upside down, where the
// front filter finds nothing) the largest box is dlib's own, and so is finding none.
TEST(FrontFilterFirst, SameLargestBoxAsDlibsDetector) {
    dlib::frontal_face_detector dlib_detector = dlib::get_frontal_face_detector();
    const auto ours = detail::make_face_detector();
    auto largest = [](const auto& boxes) {
        std::optional<std::array<long, 4>> best;
        long area = -1;
        for (const auto& b : boxes) {
            const long l = b.left, t = b.top, r = b.right, btm = b.bottom;
            const long a = (r - l + 1) * (btm - t + 1);
            if (a > area) {
                area = a;
                best = std::array<long, 4>{l, t, r, btm};
            }
        }
        return best;
    };
    struct Rect {
        long left, top, right, bottom;
    };
    int frames = 0, found = 0;
    auto check = [&](const cv::Mat& grey, const std::string& what) {
        std::vector<Rect> theirs;
        for (const auto& r : dlib_detector(dlib::cv_image<unsigned char>(grey)))
            theirs.push_back({r.left(), r.top(), r.right(), r.bottom()});
        const auto mine = ours->detect(grey);
        const auto a = largest(theirs), b = largest(mine);
        ASSERT_EQ(a.has_value(), b.has_value()) << what;
        if (a) {
            EXPECT_EQ(*a, *b) << what;
            ++found;
        }
        ++frames;
    };
    check(cv::Mat(288, 360, CV_8UC1, cv::Scalar(128)), "flat grey frame");
    for (const auto& clip : test::grid_clips()) {
        cv::VideoCapture cap((test::data() / (clip + ".mpg")).string(), cv::CAP_FFMPEG);
        ASSERT_TRUE(cap.isOpened());
        cv::Mat img, grey, flipped;
        for (int i = 0; cap.read(img) && !img.empty(); ++i) {
            cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
            check(grey, clip + " frame " + std::to_string(i));
            if (i % 25 == 0) {
                cv::flip(grey, flipped, 0);
                check(flipped, clip + " frame " + std::to_string(i) + " upside down");
            }
        }
    }
    std::cout << "[ same     ] " << frames << " frames, a face on " << found << "\n";
    EXPECT_GT(found, 4 * kFramesPerClip - 4);
}

}  // namespace
}  // namespace oris::capture
