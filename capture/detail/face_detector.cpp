// The baseline build of the face detector, and the run-time choice between the builds.

#include "capture/detail/face_detector.h"

#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <string>

#include <dlib/revision.h>

#include "capture/detail/landmark_predictor.h"
#include "capture/detail/model_cache.h"

#define ORIS_DETECTOR_MAKER make_detector_baseline
#define ORIS_DETECTOR_BUILD "baseline"
#include "capture/detail/face_detector_impl.inc"

namespace oris::capture::detail {

namespace {

// dlib's detector serialised: built once per process, and kept in the model cache, since
// dlib builds it by decompressing an embedded string (most of a short capture's start-up:
// ~0.4 s of CPU). The cache file is named by dlib's version, whose detector it is.
const std::string& serialised_detector() {
    static std::once_flag once;
    static std::string text;
    std::call_once(once, [] {
        const auto dir = model_cache_dir();
        const auto file = dir.empty() ? dir
                                      : dir / ("face-detector-dlib-" + std::to_string(DLIB_MAJOR_VERSION) + "." +
                                               std::to_string(DLIB_MINOR_VERSION) + "." +
                                               std::to_string(DLIB_PATCH_VERSION) + ".bin");
        if (!file.empty()) {
            std::ifstream in(file, std::ios::binary);
            std::string cached{std::istreambuf_iterator<char>(in), {}};
            // A damaged file fails to deserialise in the check below and is written again.
            if (!cached.empty()) {
                try {
                    dlib::frontal_face_detector probe;
                    std::istringstream s(cached);
                    dlib::deserialize(probe, s);
                    if (s.peek() == std::char_traits<char>::eof()) {
                        text = std::move(cached);
                        return;
                    }
                } catch (const std::exception&) {
                }
            }
        }
        std::ostringstream s;
        dlib::serialize(dlib::get_frontal_face_detector(), s);
        text = s.str();
        if (!file.empty()) write_cache_file(file, [](std::ostream& out) { out << text; });
    });
    return text;
}

}  // namespace

std::unique_ptr<FaceDetector> make_face_detector() {
    // dlib builds its detector from a compressed string with code compiled into libdlib; the
    // AVX2 build (dlib renamed) cannot call that, so it gets the detector serialised.
    const std::string& s = serialised_detector();
#if defined(ORIS_HAVE_AVX2_PREDICTOR)
    if (cpu_has_avx2()) return impl::make_detector_avx2(s);
#endif
    return impl::make_detector_baseline(s);
}

}  // namespace oris::capture::detail
