// The baseline build of the shape predictor, and the run-time choice between the builds.

#include "capture/detail/landmark_predictor.h"

#define ORIS_PREDICTOR_LOADER load_baseline
#define ORIS_PREDICTOR_BUILD "baseline"
#include "capture/detail/landmark_predictor_impl.inc"

namespace oris::capture::detail {

std::unique_ptr<LandmarkPredictor> load_landmark_predictor(const std::filesystem::path& model) {
    if (!std::filesystem::is_regular_file(model))
        throw IoError(model.string() +
                      ": dlib landmark model not found (Debian package libdlib-data installs "
                      "/usr/share/dlib/shape_predictor_68_face_landmarks.dat)");
#if defined(ORIS_HAVE_AVX2_PREDICTOR)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return impl::load_avx2(model);
#endif
    return impl::load_baseline(model);
}

}  // namespace oris::capture::detail
