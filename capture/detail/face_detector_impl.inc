// dlib's frontal face detector, included by face_detector.cpp (baseline) and
// face_detector_avx2.cpp (AVX2, with dlib renamed so its template instantiations cannot be
// merged with the baseline ones at link time). Defines ORIS_DETECTOR_MAKER.

#include <algorithm>
#include <utility>
#include <vector>

#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/opencv/cv_image.h>
#include <dlib/serialize.h>

namespace oris::capture::detail {
namespace {

// dlib's frontal_face_detector is five HOG filters (front, left, right, front rotated left and
// right) over one feature pyramid; dlib runs them all and keeps the best-scoring boxes that do
// not overlap (non-maximum suppression). Here the pyramid is built once, the front filter runs
// first, and the other four only when it finds nothing. When it finds nothing the result is
// dlib's exactly (the same detections in the same order); when it finds a face, the four are
// skipped, which saves ~40 % of a detection (the filtering is half its cost). The largest box
// (the one the tracker takes) is then still dlib's own on every frame of the bundled GRID clips
// (`ctest -R FrontFilterFirst`) and of the GRID and broadcast clips in the project's data.
class DlibDetector final : public FaceDetector {
public:
    explicit DlibDetector(const std::string& serialized) {
        dlib::frontal_face_detector d;
        std::istringstream in(serialized);
        dlib::deserialize(d, in);
        scanner_.copy_configuration(d.get_scanner());
        overlap_ = d.get_overlap_tester();
        for (unsigned long i = 0; i < d.num_detectors(); ++i) {
            filters_.push_back(scanner_.build_fhog_filterbank(d.get_w(i)));
            thresholds_.push_back(d.get_w(i)(static_cast<long>(scanner_.get_num_dimensions())));
        }
    }
    std::vector<FaceBox> detect(const cv::Mat& grey) override {
        dlib::cv_image<unsigned char> img(grey);
        scanner_.load(img);
        std::vector<dlib::rect_detection> found;
        run(0, 1, found);
        if (found.empty()) run(1, filters_.size(), found);
        // dlib's non-maximum suppression: best first, skip any box overlapping one kept.
        std::sort(found.rbegin(), found.rend());
        std::vector<dlib::rectangle> kept;
        for (const auto& f : found) {
            if (std::any_of(kept.begin(), kept.end(), [&](const dlib::rectangle& k) { return overlap_(k, f.rect); }))
                continue;
            kept.push_back(f.rect);
        }
        std::vector<FaceBox> out;
        for (const auto& r : kept) out.push_back({r.left(), r.top(), r.right(), r.bottom()});
        return out;
    }
    const char* build() const override { return ORIS_DETECTOR_BUILD; }

private:
    using Scanner = dlib::frontal_face_detector::image_scanner_type;

    // Filters [from, to) on the loaded pyramid, as dlib's object_detector runs each of them.
    void run(std::size_t from, std::size_t to, std::vector<dlib::rect_detection>& found) {
        std::vector<std::pair<double, dlib::rectangle>> dets;
        for (std::size_t i = from; i < to; ++i) {
            scanner_.detect(filters_[i], dets, thresholds_[i]);
            for (const auto& [score, rect] : dets) {
                dlib::rect_detection r;
                r.detection_confidence = score - thresholds_[i];
                r.weight_index = i;
                r.rect = rect;
                found.push_back(r);
            }
        }
    }

    Scanner scanner_;
    dlib::test_box_overlap overlap_;
    std::vector<Scanner::fhog_filterbank> filters_;
    std::vector<double> thresholds_;
};

}  // namespace

namespace impl {
std::unique_ptr<FaceDetector> ORIS_DETECTOR_MAKER(const std::string& serialized) {
    return std::make_unique<DlibDetector>(serialized);
}
}  // namespace impl

}  // namespace oris::capture::detail
