#pragma once
//! \file Private: dlib's 68-point shape predictor behind a small interface. The model file is
//! read with dlib and repacked into flat arrays (detail/shape_model.h); the cascade is ours,
//! built for the x86-64 baseline and for AVX2, the build for the CPU at hand chosen at run
//! time. It gives the same points as dlib::shape_predictor (same arithmetic; see
//! tests/capture/predictor_test.cpp), several times faster.

#include <array>
#include <filesystem>
#include <memory>

#include <dlib/geometry/point_transforms.h>
#include <dlib/geometry/rectangle.h>
#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace oris::capture::detail {

class LandmarkPredictor {
public:
    virtual ~LandmarkPredictor() = default;
    //! The 68 points (image pixels, rounded to whole pixels as dlib rounds them) of the face in
    //! `box` of an 8-bit grey image.
    virtual std::array<glm::dvec2, 68> predict(const cv::Mat& grey, const cv::Rect& box) const = 0;
    //! "avx2" or "baseline".
    virtual const char* build() const = 0;
};

//! dlib's box-to-image transform of its shape predictor (dlib::impl::unnormalizing_tform: the
//! affine map taking (0,0), (1,0), (1,1) to the box's corners), the same doubles. dlib solves
//! it as Q * pinv(P) with an SVD per call; P, the three unit-square corners, is the same for
//! every box, so pinv(P) is taken from dlib once and only the product is formed per box.
dlib::point_transform_affine box_to_image(const dlib::rectangle& box);

//! \throw oris::IoError when the model is missing, unreadable or not a 68-point predictor.
std::unique_ptr<LandmarkPredictor> load_landmark_predictor(const std::filesystem::path& model);

//! As above with the build forced: `avx2` false gives the baseline build on any CPU (tests).
std::unique_ptr<LandmarkPredictor> load_landmark_predictor(const std::filesystem::path& model, bool avx2);

//! Whether this CPU can run the AVX2 build.
bool cpu_has_avx2();

}  // namespace oris::capture::detail
