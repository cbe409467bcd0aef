// Head pose by solvePnP (see head_pose.h).

#include "capture/detail/head_pose.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace oris::capture::detail {
namespace {

// Points 17..47 of the generic face, mm, origin between the outer eye corners, +x toward the
// subject's left, +y up, +z out of the face: the bundled MediaPipe canonical face (Apache-2.0,
// samples/mediapipe) at its landmarks.json vertices.
constexpr std::array<std::array<double, 3>, 31> kGenericFace{{
    {{-57.21, 15.91, -3.43}},  // 17
    {{-49.86, 21.38, 5.79}},  // 18
    {{-39.87, 24.45, 12.93}},  // 19
    {{-27.60, 24.37, 18.43}},  // 20
    {{-13.96, 23.48, 21.43}},  // 21
    {{13.96, 23.48, 21.43}},  // 22
    {{27.60, 24.37, 18.43}},  // 23
    {{39.87, 24.45, 12.93}},  // 24
    {{49.86, 21.38, 5.79}},  // 25
    {{57.21, 15.91, -3.43}},  // 26
    {{0.00, 6.07, 20.63}},  // 27
    {{0.00, -9.36, 31.43}},  // 28
    {{0.00, -16.05, 36.01}},  // 29
    {{0.00, -31.27, 44.13}},  // 30
    {{-12.36, -42.50, 23.07}},  // 31
    {{-6.62, -44.83, 26.90}},  // 32
    {{0.00, -47.53, 28.85}},  // 33
    {{6.62, -44.83, 26.90}},  // 34
    {{12.36, -42.50, 23.07}},  // 35
    {{-44.46, 0.00, 0.00}},  // 36
    {{-36.70, 2.64, 5.51}},  // 37
    {{-27.24, 2.98, 6.98}},  // 38
    {{-18.56, -0.79, 5.84}},  // 39
    {{-27.24, -3.48, 6.04}},  // 40
    {{-36.70, -3.04, 4.62}},  // 41
    {{18.56, -0.79, 5.84}},  // 42
    {{27.24, 2.98, 6.98}},  // 43
    {{36.70, 2.64, 5.51}},  // 44
    {{44.46, 0.00, 0.00}},  // 45
    {{36.70, -3.04, 4.62}},  // 46
    {{27.24, -3.48, 6.04}},  // 47
}};

constexpr double kRadToDeg = 57.29577951308232;

}  // namespace

std::optional<HeadPose> estimate_head_pose(const Points68& p,
                                           cv::Size size,
                                           const std::optional<HeadPose>& guess) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    object.reserve(kGenericFace.size());
    image.reserve(kGenericFace.size());
    for (std::size_t i = 0; i < kGenericFace.size(); ++i) {
        const auto& g = kGenericFace[i];
        // OpenCV's camera frame: x right, y down, z away from the camera; a frontal face has the
        // identity rotation in this object frame.
        object.emplace_back(g[0], -g[1], -g[2]);
        image.emplace_back(p[i + 17].x, p[i + 17].y);
    }
    const double f = static_cast<double>(size.width);
    const cv::Matx33d K(f, 0, 0.5 * size.width, 0, f, 0.5 * size.height, 0, 0, 1);
    cv::Mat rvec, tvec;
    if (guess) {
        rvec = (cv::Mat_<double>(3, 1) << guess->rotation.x, guess->rotation.y, guess->rotation.z);
        tvec = (cv::Mat_<double>(3, 1) << guess->translation_mm.x, guess->translation_mm.y,
                guess->translation_mm.z);
    } else {
        // Start frontal, at the distance where the generic eye corners span the image's: an
        // unguided solve can converge to the mirror solution behind the camera.
        const double model_eyes = kGenericFace[45 - 17][0] - kGenericFace[36 - 17][0];
        const double image_eyes = std::max(1.0, std::hypot(p[45].x - p[36].x, p[45].y - p[36].y));
        const double z = f * model_eyes / image_eyes;
        const double u = 0.5 * (p[36].x + p[45].x), v = 0.5 * (p[36].y + p[45].y);
        rvec = (cv::Mat_<double>(3, 1) << 0.0, 0.0, 0.0);
        tvec = (cv::Mat_<double>(3, 1) << (u - 0.5 * size.width) * z / f, (v - 0.5 * size.height) * z / f, z);
    }
    if (!cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE))
        return std::nullopt;
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    HeadPose out;
    out.rotation = {rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)};
    out.translation_mm = {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)};
    // R = Rz(roll) Ry(yaw) Rx(pitch).
    out.yaw_deg = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * kRadToDeg;
    out.pitch_deg = std::atan2(R(2, 1), R(2, 2)) * kRadToDeg;
    out.roll_deg = std::atan2(R(1, 0), R(0, 0)) * kRadToDeg;
    for (double v : {out.yaw_deg, out.pitch_deg, out.roll_deg, out.translation_mm.z})
        if (!std::isfinite(v)) return std::nullopt;
    if (out.translation_mm.z <= 0) return std::nullopt;  // behind the camera: a bad solve
    return out;
}

}  // namespace oris::capture::detail
