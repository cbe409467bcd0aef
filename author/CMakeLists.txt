# oris::author: authoring a viseme library — building it from viseme targets, refitting it onto
# another rig, validating it (with the HTML report). Above fit, library and media: the one module
# that sees both fit and library.
oris_add_module(author
  SOURCES
    build.cpp
    corpus_build.cpp
    manifest.cpp
    eval_corpus.cpp
    mouth_appearance.cpp
    refit.cpp
    validate.cpp
    report_html.cpp
    eval_scans.cpp
    calibrate.cpp
    shape_map.cpp
    arkit.cpp
  PUBLIC oris::capture oris::fit oris::library oris::media oris::render oris::rig oris::speech)
target_compile_options(oris_author PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
