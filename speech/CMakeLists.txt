# oris::speech: the phone table and phoneme sets, the pronouncing dictionary, timelines and
# transcript formats, forced alignment (pocketsphinx), synthesis (espeak-ng), audio decoding.
# Sees only the vocabulary (rig/vocab) below it; pocketsphinx and espeak-ng stay private.
find_package(PkgConfig REQUIRED)
oris_add_module(speech
  SOURCES
    phonemes.cpp
    pronouncing_dictionary.cpp
    labels.cpp
    transcript.cpp
    formats/registry.cpp
    formats/columns.cpp
    formats/htk_lab.cpp
    formats/grid_align.cpp
    formats/tsv.cpp
    formats/rhubarb.cpp
    formats/mfa_json.cpp
    formats/textgrid.cpp
    align.cpp
    synth.cpp
    audio.cpp
  PRIVATE nlohmann_json::nlohmann_json)

pkg_check_modules(ORIS_ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
target_link_libraries(oris_speech PRIVATE PkgConfig::ORIS_ESPEAK)
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which does not exist (the headers are in
# the multiarch folder): keep the include folders that exist, as SYSTEM.
pkg_check_modules(ORIS_POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
set(_ps_inc "")
foreach(_d IN LISTS ORIS_POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${_d}")
    list(APPEND _ps_inc "${_d}")
  endif()
endforeach()
target_include_directories(oris_speech SYSTEM PRIVATE ${_ps_inc})
target_link_libraries(oris_speech PRIVATE ${ORIS_POCKETSPHINX_LINK_LIBRARIES})
# audio decoding with FFmpeg's libraries (Debian libav*-dev), private and SYSTEM
pkg_check_modules(ORIS_SPEECH_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswresample)
get_target_property(_av_inc PkgConfig::ORIS_SPEECH_LIBAV INTERFACE_INCLUDE_DIRECTORIES)
if(_av_inc)
  set_target_properties(PkgConfig::ORIS_SPEECH_LIBAV PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_av_inc}")
endif()
target_link_libraries(oris_speech PRIVATE PkgConfig::ORIS_SPEECH_LIBAV)
