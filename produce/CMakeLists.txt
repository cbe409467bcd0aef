# oris::produce: media made from the modules below — animate to video (the one function behind
# oris animate, say and sync), posed pictures and labelled library sheets, the demo.
oris_add_module(produce
  SOURCES
    animate_to_video.cpp
    curves_formats.cpp
    pose.cpp
    demo.cpp
  PUBLIC oris::library oris::media oris::speech oris::rig oris::render oris::gltf)
target_compile_options(oris_produce PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
