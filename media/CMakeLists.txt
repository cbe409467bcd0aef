# oris::media: pictures and video of a face — rendered face images, labels and contact sheets,
# plots, H.264 MP4 writing with FFmpeg's libraries (Debian libav*-dev). Drawing (plots, labels)
# with Cairo (Debian libcairo2-dev). FFmpeg and Cairo stay private.
oris_add_module(media
  SOURCES
    detail/canvas.cpp
    face_image.cpp
    plot.cpp
    confusion.cpp
    video_encoder.cpp
  PUBLIC oris::rig oris::render
  PRIVATE oris::speech)
target_compile_options(oris_media PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
find_package(PkgConfig REQUIRED)
pkg_check_modules(ORIS_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale libswresample)
pkg_check_modules(ORIS_CAIRO REQUIRED IMPORTED_TARGET cairo)
foreach(_dep PkgConfig::ORIS_LIBAV PkgConfig::ORIS_CAIRO)
  get_target_property(_inc ${_dep} INTERFACE_INCLUDE_DIRECTORIES)
  if(_inc)
    set_target_properties(${_dep} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_inc}")
  endif()
endforeach()
target_link_libraries(oris_media PRIVATE PkgConfig::ORIS_LIBAV PkgConfig::ORIS_CAIRO)
