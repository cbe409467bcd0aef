# oris::media: pictures and video of a face — rendered face images and contact sheets, plots,
# H.264 MP4 writing with FFmpeg's libraries (Debian libav*-dev). FFmpeg stays private.
oris_add_module(media
  SOURCES
    face_image.cpp
    plot.cpp
    video_encoder.cpp
  PUBLIC oris::rig oris::render)
target_compile_options(oris_media PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
find_package(PkgConfig REQUIRED)
pkg_check_modules(ORIS_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale libswresample)
get_target_property(_libav_inc PkgConfig::ORIS_LIBAV INTERFACE_INCLUDE_DIRECTORIES)
if(_libav_inc)
  set_target_properties(PkgConfig::ORIS_LIBAV PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_libav_inc}")
endif()
target_link_libraries(oris_media PRIVATE PkgConfig::ORIS_LIBAV)
