#pragma once
// Shared by the produce tests: the bundled MakeHuman face with its starter library, a scratch
// folder, and the files a folder holds.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "library/viseme_library.h"
#include "rig/rig_io.h"
#include "support/run_oris.h"

namespace oris::test {

inline const rig::RiggedFace& makehuman_face() {
    static const auto face =
        rig::load_rigged_face(std::filesystem::path(ORIS_SAMPLES_DIR) / "makehuman" / "rig.json");
    return face;
}

inline const library::VisemeLibrary& makehuman_library() {
    static const auto lib = library::read_library(std::filesystem::path(ORIS_SAMPLES_DIR) /
                                                  "makehuman" / "starter_library.json");
    return lib;
}

//! An empty folder of its own for one test.
inline std::filesystem::path fresh_dir(const std::string& name) {
    const auto d = scratch_dir("oris_produce_test") / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

//! The names of the files in `dir` (not recursive), sorted.
inline std::vector<std::string> file_names(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

inline std::string file_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace oris::test
