# oris::gltf: glTF 2.0 binary export of a rigged face (morph targets named by library/
# morph_targets.h, the jaw as a joint, animations). Writes its JSON with nlohmann-json.
oris_add_module(gltf
  SOURCES
    glb.cpp
    viewer.cpp
  PUBLIC oris::library oris::rig
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(oris_gltf PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
