# oris::library: the viseme library (data + format), starter libraries, lip checks and the library
# check, postures and the animator. Uses rig and speech only: no Ceres, OpenCV, fit or capture.
oris_add_module(library
  SOURCES
    viseme_library.cpp
    starter.cpp
    lip_checks.cpp
    animate.cpp
    stream.cpp
    morph_names.cpp
    stream_session.cpp
    posture.cpp
    morph_targets.cpp
    check.cpp
    tongue.cpp
    facs_check.cpp
    eyes.cpp
  PUBLIC oris::rig oris::speech
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(oris_library PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
