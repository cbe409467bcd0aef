# oris::author: libraries built from posed targets, refit, validation and its HTML report.
add_executable(author_test
  build_test.cpp
  refit_validate_test.cpp
  report_html_test.cpp
  corpus_build_test.cpp
  eval_corpus_test.cpp
  mouth_appearance_test.cpp
  eval_scans_test.cpp
  calibrate_test.cpp
  arkit_test.cpp)
target_link_libraries(author_test PRIVATE oris::author oris::produce nlohmann_json::nlohmann_json GTest::gtest_main oris_warnings)
target_compile_definitions(author_test PRIVATE ${ORIS_TEST_DEFS})
target_include_directories(author_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(author_test PRIVATE -Wno-maybe-uninitialized)  # OpenMesh, as on oris_rig
gtest_discover_tests(author_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS author)
# The evaluations of issue 12 as CTest cases: they print the README's resynthesis tables
# (within talker s1 and across the six GRID talkers) and fail when the command fails; across
# talkers they also draw each clip's openness (--plots) into resynth_plots_<face>/ here.
foreach(face makehuman mediapipe)
  add_test(NAME eval_resynth_within_talker_${face}
           COMMAND oris eval resynth --rig ${PROJECT_SOURCE_DIR}/samples/${face}/rig.json
                   --manifest ${PROJECT_SOURCE_DIR}/samples/grid/s1_clips.tsv --jobs 2)
  add_test(NAME eval_resynth_across_talkers_${face}
           COMMAND oris eval resynth --rig ${PROJECT_SOURCE_DIR}/samples/${face}/rig.json
                   --manifest ${PROJECT_SOURCE_DIR}/samples/grid/six_talkers.tsv --jobs 2
                   --plots ${CMAKE_CURRENT_BINARY_DIR}/resynth_plots_${face})
  set_tests_properties(eval_resynth_within_talker_${face} eval_resynth_across_talkers_${face}
                       PROPERTIES LABELS eval)
endforeach()
# The identification test on every bundled face (README's table: the image and the --json land
# in this build directory). With Python, samples/tools/identify_observers.py --check then
# re-implements the observer from the --json alone and fails unless it gives the command's
# answers, rates and leave-one-clip-out figure; EvalCorpus.IdentificationReportRoundTrips in
# author_test checks the report's consistency through the API.
find_package(Python3 COMPONENTS Interpreter)
foreach(face makehuman mediapipe ict)
  set(identify_json ${CMAKE_CURRENT_BINARY_DIR}/identify_${face}.json)
  set(identify_cmd "$<TARGET_FILE:oris> eval identify --rig ${PROJECT_SOURCE_DIR}/samples/${face}/rig.json --manifest ${PROJECT_SOURCE_DIR}/samples/grid/s1_clips.tsv --jobs 2 --image ${CMAKE_CURRENT_BINARY_DIR}/identify_confusion_${face}.png --json > ${identify_json}")
  if(Python3_FOUND)
    string(APPEND identify_cmd " && ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/samples/tools/identify_observers.py --check ${identify_json}")
  endif()
  add_test(NAME eval_identify_${face} COMMAND sh -c "${identify_cmd}")
  set_tests_properties(eval_identify_${face} PROPERTIES LABELS eval)
endforeach()
# Where --lip-closure's resynthesis loses (README, "Lip closure"): the within-talker resynthesis
# without and with closure, as --json with every compared frame's series, then
# samples/tools/resynth_closure.py, which fails unless the series reproduce the command's r.
if(Python3_FOUND)
  set(resynth_off ${CMAKE_CURRENT_BINARY_DIR}/resynth_makehuman.json)
  set(resynth_on ${CMAKE_CURRENT_BINARY_DIR}/resynth_makehuman_lip_closure.json)
  set(resynth_cmd "$<TARGET_FILE:oris> eval resynth --rig ${PROJECT_SOURCE_DIR}/samples/makehuman/rig.json --manifest ${PROJECT_SOURCE_DIR}/samples/grid/s1_clips.tsv --jobs 2")
  add_test(NAME eval_resynth_lip_closure_makehuman
           COMMAND sh -c "${resynth_cmd} --json > ${resynth_off} && ${resynth_cmd} --lip-closure --json > ${resynth_on} && ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/samples/tools/resynth_closure.py --check ${resynth_off} ${resynth_on}")
  set_tests_properties(eval_resynth_lip_closure_makehuman PROPERTIES LABELS eval)
endif()
