// The AVX2 build of dlib's face detector.
//
// Only dlib's code is built for AVX2, and under another name: every standard and OpenCV header
// dlib needs is included first with the baseline target, then `#pragma GCC target` switches to
// AVX2 and `dlib` is renamed, so each function compiled for AVX2 here is either private to this
// file or a dlib template in the renamed namespace. The linker can therefore never pick AVX2
// code for an inline function the rest of oris shares (which would crash CPUs without AVX2);
// make_face_detector() calls into this file only when the CPU has AVX2 and FMA. Built with
// -ffp-contract=off, like the baseline, so no multiply-add is fused.

#include <algorithm>
#include <array>
#include <atomic>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <cfloat>
#include <chrono>
#include <climits>
#include <clocale>
#include <cmath>
#include <complex>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <exception>
#include <fstream>
#include <functional>
#include <future>
#include <iomanip>
#include <iostream>
#include <istream>
#include <iterator>
#include <limits>
#include <list>
#include <locale>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <numeric>
#include <optional>
#include <ostream>
#include <queue>
#include <set>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <tuple>
#include <type_traits>
#include <typeinfo>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/types_c.h>

#include "capture/detail/face_detector.h"

// clang (the sanitizer build) knows neither pragma: there the file is built for the baseline
// instruction set, the same code, only slower.
#if !defined(__clang__)
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
#define dlib oris_dlib_avx2
#define ORIS_DETECTOR_MAKER make_detector_avx2
#define ORIS_DETECTOR_BUILD "avx2"
#include "capture/detail/face_detector_impl.inc"
#if !defined(__clang__)
#pragma GCC pop_options
#endif
