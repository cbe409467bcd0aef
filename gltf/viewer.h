#pragma once
//! \file `oris view`: one self-contained HTML page that shows a .glb (oris export or an animation)
//! with three.js: the face lit and framed, a slider per morph target, and, when the file has an
//! animation, play/pause with the audio named in asset.extras.audio (read from beside the .glb)
//! kept in sync (the animation is set to the audio clock every frame). Everything is inlined:
//! three.js (from the installed npm package, web/node_modules/three), the .glb and the audio as
//! base64, so the page fetches nothing.
//!
//! The page reports to scripts (and tests) through `document.body.dataset`: status ("loading",
//! "ready", or "error: ..."), errors (count of console errors and uncaught exceptions), and
//! mouth (the lip material's rest box on screen, "x0 y0 x1 y1" measured from the canvas centre in
//! units of the canvas height, x right, y down: the same in any window, the field of view being
//! vertical). The canvas is the window less the 250-pixel side panel on the right. `#t=SECONDS` in the URL
//! stops the animation at that time instead of playing it.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace oris::gltf {

struct ViewReport {
    std::size_t bytes = 0;
    std::vector<std::string> target_names;
    bool animated = false;
    std::string audio;  //!< the audio file embedded, "" for none
};

//! The JSON chunk of a .glb file, checked for the GLB header. \throw oris::IoError / InvalidInput
std::string read_glb_json(const std::filesystem::path& glb);

//! What `oris view` shows of a .glb: its morph target names (mesh 0's extras.targetNames), whether
//! it is animated, the audio file it names (asset.extras.audio, a path relative to the .glb).
//! \throw oris::IoError / InvalidInput naming the file: not a GLB, a JSON chunk that is not JSON
//!        or nests deeper than the json-depth limit, an audio name that is absolute.
ViewReport read_glb_summary(const std::filesystem::path& glb);

//! Writes the page for `glb` to `html` atomically; `three_dir` is the three npm package folder.
//! \throw oris::IoError naming a missing file (the .glb, its audio, three.js); oris::InvalidInput
//! for a file that is not a GLB.
ViewReport write_viewer(const std::filesystem::path& glb,
                        const std::filesystem::path& html,
                        const std::filesystem::path& three_dir);

}  // namespace oris::gltf
