// The shape predictor implementation, included by landmark_predictor.cpp (baseline) and
// landmark_predictor_avx2.cpp (AVX2, with dlib renamed so its template instantiations cannot
// be merged with the baseline ones at link time). Defines ORIS_PREDICTOR_LOADER.

#include <dlib/image_processing/shape_predictor.h>
#include <dlib/opencv/cv_image.h>
#include <dlib/serialize.h>

#include "rig/vocab/errors.h"

namespace oris::capture::detail {
namespace {

class DlibPredictor final : public LandmarkPredictor {
public:
    explicit DlibPredictor(const std::filesystem::path& model) {
        try {
            dlib::deserialize(model.string()) >> predictor_;
        } catch (const std::exception& e) {
            throw IoError(model.string() + ": not a dlib shape predictor model: " + e.what());
        }
        if (predictor_.num_parts() != 68)
            throw IoError(model.string() + ": expected a 68-point shape predictor, got " +
                          std::to_string(predictor_.num_parts()) + " points");
    }
    std::array<glm::dvec2, 68> predict(const cv::Mat& grey, const cv::Rect& box) const override {
        dlib::cv_image<unsigned char> img(grey);
        const dlib::rectangle r(box.x, box.y, box.x + box.width - 1, box.y + box.height - 1);
        const auto shape = predictor_(img, r);
        std::array<glm::dvec2, 68> out{};
        for (unsigned i = 0; i < 68; ++i)
            out[i] = {static_cast<double>(shape.part(i).x()), static_cast<double>(shape.part(i).y())};
        return out;
    }
    const char* build() const override { return ORIS_PREDICTOR_BUILD; }

private:
    dlib::shape_predictor predictor_;
};

}  // namespace

namespace impl {
std::unique_ptr<LandmarkPredictor> ORIS_PREDICTOR_LOADER(const std::filesystem::path& model) {
    return std::make_unique<DlibPredictor>(model);
}
}  // namespace impl

}  // namespace oris::capture::detail
