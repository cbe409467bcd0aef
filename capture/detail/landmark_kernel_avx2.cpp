// The AVX2 build of the shape predictor's cascade: its leaf sums run 8 floats a step.
//
// Every header is included first, with the baseline target; only then does `#pragma GCC
// target` switch to AVX2, so the functions compiled for AVX2 are the ones defined after it: the
// kernel's own, private to this file, and run_cascade_avx2. The linker can therefore never pick
// AVX2 code for an inline function the rest of oris shares (which would crash CPUs without AVX2);
// load_landmark_predictor() calls into this file only when the CPU has AVX2 and FMA. (FMA is
// not used: the file is built with -ffp-contract=off, so the sums round as dlib's do.)

#include <cmath>
#include <cstddef>

#include "capture/detail/shape_model.h"

// clang (the sanitizer build) knows neither pragma: there the file is built for the baseline
// instruction set, the same code, only slower.
#if !defined(__clang__)
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
#define ORIS_KERNEL_NAME run_cascade_avx2
#include "capture/detail/landmark_kernel.inc"
#if !defined(__clang__)
#pragma GCC pop_options
#endif
