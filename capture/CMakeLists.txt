# capture: reference video in, per-frame lip measurements (oris::LipTrack) out.
# OpenCV and dlib stay private: capture's public headers see only rig/vocab and std.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio calib3d)
find_package(dlib REQUIRED)
find_package(nlohmann_json REQUIRED)

oris_add_module(capture
  SOURCES
    capture.cpp
    lip_geometry.cpp
    one_euro.cpp
    key_postures.cpp
    mouth_crops.cpp
    detail/face_tracker.cpp
    detail/landmark_predictor.cpp
    detail/landmark_kernel.cpp
    detail/face_detector.cpp
    detail/head_pose.cpp
    detail/chroma.cpp
    detail/mpeg_ps.cpp
    detail/lip_refine.cpp
    detail/lip_closure.cpp
  PUBLIC oris::trackio oris::speech
  PRIVATE ${OpenCV_LIBS} dlib::dlib nlohmann_json::nlohmann_json)
target_include_directories(oris_capture SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# dlib's headers are third-party too (its exported include dirs would otherwise be non-SYSTEM).
get_target_property(_dlib_inc dlib::dlib INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(dlib::dlib PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_dlib_inc}")
# dlib at -O0 is ~300x slower (its templates rely on inlining): the files that call it, and the shape predictor's
# cascade, are optimised in every build (Release keeps its -O3: the leaf sums vectorise).
# The cascade must round as dlib's does: no fused multiply-adds (-ffp-contract=off).
set_source_files_properties(detail/face_tracker.cpp detail/landmark_predictor.cpp detail/face_detector.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>;-ffp-contract=off")
set_source_files_properties(detail/landmark_kernel.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>;-ffp-contract=off")
# The cascade and the face detector are also built for AVX2, chosen at run time by the CPU: see
# detail/landmark_kernel_avx2.cpp and detail/face_detector_avx2.cpp for why this is safe on CPUs
# without AVX2.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(oris_capture PRIVATE detail/landmark_kernel_avx2.cpp detail/face_detector_avx2.cpp)
  target_compile_definitions(oris_capture PRIVATE ORIS_HAVE_AVX2_PREDICTOR)
  set_source_files_properties(detail/landmark_kernel_avx2.cpp detail/face_detector_avx2.cpp PROPERTIES
                              COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>;-ffp-contract=off")
endif()
