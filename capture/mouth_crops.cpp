// Mouth crops: decode the clip once, cut the chosen frames around their mouth points.

#include "capture/mouth_crops.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "rig/vocab/errors.h"

namespace oris::capture {

namespace {
// The crop is the mouth's bounding box widened by this share of its larger side each way.
constexpr double kCropMargin = 0.5;
}  // namespace

std::map<int, RgbImage> mouth_crops(const std::filesystem::path& video,
                                    const LipTrack& track,
                                    const std::vector<int>& frames,
                                    int size) {
    std::map<int, RgbImage> out;
    const std::set<int> wanted(frames.begin(), frames.end());
    if (wanted.empty() || size <= 0) return out;
    cv::VideoCapture cap(video.string(), cv::CAP_FFMPEG);
    if (!cap.isOpened()) throw IoError(video.string() + ": cannot open the video for mouth crops");
    cv::Mat img;
    for (int i = 0; cap.read(img) && !img.empty() && i <= *wanted.rbegin(); ++i) {
        if (!wanted.count(i) || i >= static_cast<int>(track.frames.size())) continue;
        const auto& f = track.frames[static_cast<std::size_t>(i)];
        if (!f.valid) continue;
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const auto& p : f.mouth_px) {
            x0 = std::min(x0, p.x);
            y0 = std::min(y0, p.y);
            x1 = std::max(x1, p.x);
            y1 = std::max(y1, p.y);
        }
        const double side = std::max(x1 - x0, y1 - y0) * (1 + 2 * kCropMargin);
        const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
        cv::Rect box(static_cast<int>(std::lround(cx - side / 2)), static_cast<int>(std::lround(cy - side / 2)),
                     std::max(1, static_cast<int>(std::lround(side))), std::max(1, static_cast<int>(std::lround(side))));
        box &= cv::Rect(0, 0, img.cols, img.rows);
        if (box.area() <= 0) continue;
        cv::Mat crop, rgb;
        cv::resize(img(box), crop, cv::Size(size, size), 0, 0, cv::INTER_AREA);
        cv::cvtColor(crop, rgb, cv::COLOR_BGR2RGB);
        RgbImage r;
        r.width = size;
        r.height = size;
        r.rgb.assign(rgb.data, rgb.data + static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 3);
        const double sx = static_cast<double>(size) / box.width, sy = static_cast<double>(size) / box.height;
        for (std::size_t k = 0; k < f.mouth_px.size(); ++k)
            r.mouth_px[k] = {(f.mouth_px[k].x - box.x) * sx, (f.mouth_px[k].y - box.y) * sy};
        r.face_scale_px = track.face_scale_px * sx;
        out.emplace(i, std::move(r));
    }
    return out;
}

}  // namespace oris::capture
