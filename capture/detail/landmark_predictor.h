#pragma once
//! \file Private: dlib's 68-point shape predictor behind a small interface, built twice: for the
//! x86-64 baseline and for AVX2+FMA (3x faster: its regression-tree sums vectorise). The build
//! for the CPU at hand is chosen at run time; only that one loads the model.

#include <array>
#include <filesystem>
#include <memory>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace oris::capture::detail {

class LandmarkPredictor {
public:
    virtual ~LandmarkPredictor() = default;
    //! The 68 points (image pixels) of the face in `box` of an 8-bit grey image.
    virtual std::array<glm::dvec2, 68> predict(const cv::Mat& grey, const cv::Rect& box) const = 0;
    //! "avx2" or "baseline".
    virtual const char* build() const = 0;
};

//! \throw oris::IoError when the model is missing, unreadable or not a 68-point predictor.
std::unique_ptr<LandmarkPredictor> load_landmark_predictor(const std::filesystem::path& model);

namespace impl {
std::unique_ptr<LandmarkPredictor> load_baseline(const std::filesystem::path& model);
std::unique_ptr<LandmarkPredictor> load_avx2(const std::filesystem::path& model);  // x86-64 only
}  // namespace impl

}  // namespace oris::capture::detail
