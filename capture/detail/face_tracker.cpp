// dlib face detection and landmarks, followed from frame to frame (see face_tracker.h).

#include "capture/detail/face_tracker.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <utility>

#include <dlib/geometry/rectangle.h>
#include <opencv2/imgproc.hpp>

#include "capture/detail/face_detector.h"
#include "capture/detail/landmark_predictor.h"
#include "rig/vocab/errors.h"

namespace oris::capture::detail {
namespace {

// The appearance patch: eyes, brows and nose (points that do not move in speech), warped so the
// outer eye corners land on fixed pixels. Small, so the check costs a few microseconds.
constexpr int kPatchW = 40, kPatchH = 40;
const cv::Point2d kPatchEyeR{6.0, 12.0}, kPatchEyeL{34.0, 12.0};  // subject's right on the left

// The shape predictor was trained on boxes from dlib's detector; the box is kept relative to
// the stable landmarks (centroid and eye-corner distance) measured on the detection frame.
struct BoxModel {
    glm::dvec2 offset{0.0};  // (box centre - centroid) / scale
    double size = 0;         // box side / scale
};

glm::dvec2 stable_centroid(const Landmarks68& p) {
    glm::dvec2 c{0.0};
    for (int i = 17; i <= 47; ++i) c += p[static_cast<std::size_t>(i)];
    return c / 31.0;
}

double eye_scale(const Landmarks68& p) { return glm::length(p[45] - p[36]); }

double ncc(const cv::Mat& a, const cv::Mat& b) {
    cv::Scalar ma, sa, mb, sb;
    cv::meanStdDev(a, ma, sa);
    cv::meanStdDev(b, mb, sb);
    if (sa[0] < 1.0 || sb[0] < 1.0) return 0.0;  // a blank patch matches nothing
    cv::Mat fa, fb;
    a.convertTo(fa, CV_64F, 1.0, -ma[0]);
    b.convertTo(fb, CV_64F, 1.0, -mb[0]);
    return fa.dot(fb) / (sa[0] * sb[0] * static_cast<double>(a.total()));
}

}  // namespace

struct FaceTracker::Impl {
    TrackerSettings settings;
    std::unique_ptr<FaceDetector> detector = make_face_detector();
    std::unique_ptr<LandmarkPredictor> predictor;
    std::optional<Landmarks68> previous;
    BoxModel box;
    cv::Mat reference;  // appearance patch of the last detection
    std::vector<cv::Mat> skipped;  // frames the search skipped since its last failure, in order
    int skip = 0;                  // frames the search still skips
    std::vector<std::pair<int, TrackResult>> backfill;
    int since_detection = 0;
    int detector_runs = 0;
    int lost = 0;

    cv::Mat patch(const cv::Mat& grey, const Landmarks68& p) const {
        // Similarity taking the eye corners of the image to the patch's eye corners.
        const cv::Point2d src_r{p[36].x, p[36].y}, src_l{p[45].x, p[45].y};
        const cv::Point2d d_src = src_l - src_r, d_dst = kPatchEyeL - kPatchEyeR;
        const double len_src = std::hypot(d_src.x, d_src.y);
        const double scale = std::hypot(d_dst.x, d_dst.y) / std::max(len_src, 1e-9);
        const double angle = std::atan2(d_src.y, d_src.x);
        const double c = scale * std::cos(-angle), s = scale * std::sin(-angle);
        cv::Matx23d m(c, -s, 0.0, s, c, 0.0);
        const cv::Point2d moved{c * src_r.x - s * src_r.y, s * src_r.x + c * src_r.y};
        m(0, 2) = kPatchEyeR.x - moved.x;
        m(1, 2) = kPatchEyeR.y - moved.y;
        cv::Mat out;
        cv::warpAffine(grey, out, m, cv::Size(kPatchW, kPatchH), cv::INTER_LINEAR,
                       cv::BORDER_CONSTANT, cv::Scalar(0));
        return out;
    }

    dlib::rectangle predicted_box(const Landmarks68& p) const {
        const double s = eye_scale(p);
        const glm::dvec2 c = stable_centroid(p) + box.offset * s;
        const double half = 0.5 * box.size * s;
        return dlib::rectangle(static_cast<long>(std::lround(c.x - half)),
                               static_cast<long>(std::lround(c.y - half)),
                               static_cast<long>(std::lround(c.x + half)),
                               static_cast<long>(std::lround(c.y + half)));
    }

    static bool eyes_inside(const Landmarks68& p, const cv::Mat& grey) {
        for (int i = 17; i <= 47; ++i) {
            const auto& q = p[static_cast<std::size_t>(i)];
            if (q.x < 0 || q.y < 0 || q.x >= grey.cols || q.y >= grey.rows) return false;
        }
        return true;
    }

    // Runs the detector on the whole frame, or on a region around `around` when given.
    std::optional<dlib::rectangle> detect(const cv::Mat& grey,
                                          const std::optional<dlib::rectangle>& around) {
        ++detector_runs;
        cv::Rect roi(0, 0, grey.cols, grey.rows);
        if (around) {
            const long w = static_cast<long>(around->width()), h = static_cast<long>(around->height());
            cv::Rect r(static_cast<int>(around->left() - w / 2), static_cast<int>(around->top() - h / 2),
                       static_cast<int>(2 * w), static_cast<int>(2 * h));
            roi = r & roi;
            if (roi.width < 80 || roi.height < 80) roi = cv::Rect(0, 0, grey.cols, grey.rows);
        }
        // A region of one grey level (an MPEG stream cut before its key frame decodes to a flat
        // grey picture) has no gradient, so the HOG detector cannot find anything in it.
        double lo = 0, hi = 0;
        cv::minMaxLoc(grey(roi), &lo, &hi);
        if (lo == hi) return std::nullopt;
        std::vector<dlib::rectangle> faces;
        for (const auto& f : detector->detect(grey(roi))) faces.emplace_back(f.left, f.top, f.right, f.bottom);
        if (faces.empty()) return std::nullopt;
        // The largest face (the talker), moved back to frame coordinates.
        auto best = *std::max_element(faces.begin(), faces.end(),
                                      [](const auto& a, const auto& b) { return a.area() < b.area(); });
        return dlib::translate_rect(best, dlib::point(roi.x, roi.y));
    }

    Landmarks68 predict(const cv::Mat& grey, const dlib::rectangle& r) {
        return predictor->predict(grey, cv::Rect(static_cast<int>(r.left()), static_cast<int>(r.top()),
                                                 static_cast<int>(r.width()), static_cast<int>(r.height())));
    }

    void adopt_detection(const cv::Mat& grey, const dlib::rectangle& r, const Landmarks68& p) {
        const double s = std::max(eye_scale(p), 1e-6);
        const glm::dvec2 centre{0.5 * static_cast<double>(r.left() + r.right()),
                                0.5 * static_cast<double>(r.top() + r.bottom())};
        box.offset = (centre - stable_centroid(p)) / s;
        box.size = static_cast<double>(r.width()) / s;
        reference = patch(grey, p);
        since_detection = 0;
        previous = p;
    }

    TrackResult from_detection(const cv::Mat& grey, const dlib::rectangle& r) {
        TrackResult out;
        const Landmarks68 p = predict(grey, r);
        adopt_detection(grey, r, p);
        out.found = true;
        out.detected = true;
        out.confidence = 1.0;
        out.points = p;
        return out;
    }

    // The skipped frames, tracked backward from `later` (the landmarks of the frame after the
    // last of them) while the appearance check holds; offsets counted from `base`.
    void track_back(Landmarks68 later, int base) {
        for (std::size_t n = skipped.size(); n-- > 0;) {
            const cv::Mat& g = skipped[n];
            const Landmarks68 p = predict(g, predicted_box(later));
            const double score = eyes_inside(p, g) ? ncc(patch(g, p), reference) : 0.0;
            if (score < settings.min_appearance) break;
            TrackResult r;
            r.found = true;
            r.confidence = std::clamp(score, 0.0, 1.0);
            r.points = p;
            backfill.emplace_back(base + static_cast<int>(skipped.size() - n), r);
            later = p;
        }
        skipped.clear();
    }

    // The full-frame search on `grey`; on a miss the next search_every - 1 frames are skipped.
    TrackResult search(const cv::Mat& grey, int base) {
        if (auto r = detect(grey, std::nullopt)) {
            TrackResult out = from_detection(grey, *r);
            if (!eyes_inside(out.points, grey)) {  // a half-visible face cannot be measured
                previous.reset();
                skipped.clear();
                skip = settings.search_every - 1;
                return {};
            }
            track_back(out.points, base);
            return out;
        }
        skipped.clear();
        skip = settings.search_every - 1;
        return {};
    }

    TrackResult track(const cv::Mat& grey) {
        backfill.clear();
        if (!previous && skip > 0) {  // searching for a face, and this frame is skipped
            --skip;
            skipped.push_back(grey.clone());
            return {};
        }
        if (previous) {
            const dlib::rectangle guess = predicted_box(*previous);
            if (++since_detection >= settings.redetect_every) {
                // Periodic confirmation near the face: refreshes the box and the reference patch.
                if (auto r = detect(grey, guess)) return from_detection(grey, *r);
            }
            const Landmarks68 p = predict(grey, guess);
            const double score = eyes_inside(p, grey) ? ncc(patch(grey, p), reference) : 0.0;
            if (score >= settings.min_appearance) {
                previous = p;
                TrackResult out;
                out.found = true;
                out.confidence = std::clamp(score, 0.0, 1.0);
                out.points = p;
                return out;
            }
            ++lost;
            previous.reset();
        }
        return search(grey, 0);
    }

    void finish() {
        backfill.clear();
        if (previous || skipped.empty()) return;
        // The last skipped frame is searched; the ones before it are tracked back from it.
        const cv::Mat last = skipped.back();
        skipped.pop_back();
        skip = 0;
        const TrackResult r = search(last, 0);
        skipped.clear();
        if (r.found) backfill.insert(backfill.begin(), {0, r});
        previous.reset();
    }
};

FaceTracker::FaceTracker(const std::filesystem::path& model, const TrackerSettings& settings)
    : impl_(std::make_unique<Impl>()) {
    impl_->settings = settings;
    impl_->predictor = load_landmark_predictor(model);
}

FaceTracker::~FaceTracker() = default;

TrackResult FaceTracker::track(const cv::Mat& grey) { return impl_->track(grey); }
void FaceTracker::reset() {
    impl_->previous.reset();
    impl_->skipped.clear();
    impl_->skip = 0;
    impl_->backfill.clear();
}
std::vector<std::pair<int, TrackResult>> FaceTracker::take_backfill() { return std::exchange(impl_->backfill, {}); }
void FaceTracker::finish() { impl_->finish(); }
int FaceTracker::detector_runs() const { return impl_->detector_runs; }
int FaceTracker::lost_count() const { return impl_->lost; }

}  // namespace oris::capture::detail
