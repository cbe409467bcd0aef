#pragma once
//! \file Static pictures of a face: one posture written as an image or a mesh (`oris pose`,
//! `oris library pose`), and the labelled contact sheet of a library's visemes or emotions
//! (`oris library sheet`).

#include <filesystem>
#include <optional>
#include <string>

#include "library/animate.h"
#include "library/viseme_library.h"
#include "render/render.h"
#include "rig/eyelids.h"
#include "rig/measure.h"
#include "rig/mouth_parts.h"
#include "rig/rig_io.h"

namespace oris::produce {

struct ImageRequest {
    render::View view = render::View::Front;
    bool show_muscles = false;
    int width = 640, height = 480;
};

//! `base` with every non-zero contraction of `set` put on top (`oris pose --library --set`).
Activations set_on_top(Activations base, const Activations& set);

//! What a posture sets beside the muscles: the eyelid and cheek channels, the tongue postures,
//! and the mouth parts a picture draws (teeth, gums, tongue, eyes; none if null).
struct PoseChannels {
    rig::EyeActivations eyes{};
    rig::TongueActivations tongue{};
    const rig::MouthParts* parts = nullptr;
};

//! Poses `face` with `a` and the eyelid and cheek channels of `channels` and writes it to `out`:
//! rendered as `image` for a .png name (with the mouth parts in their tongue posture, if given),
//! else as a mesh (.obj, .ply, .off, .stl). Returns the posed lips measured against the rest face.
rig::LipMeasurement write_pose(const rig::RiggedFace& face,
                               const Activations& a,
                               const std::filesystem::path& out,
                               const ImageRequest& image,
                               const PoseChannels& channels = {});

//! The lips of `face` posed with `a`, measured against the rest face.
rig::LipMeasurement measure_pose(const rig::RiggedFace& face, const Activations& a);

enum class SheetContent { Visemes, Emotions };

struct LibrarySheet {
    render::Image image;
    std::size_t tiles = 0;
};

//! The caption detail of a viseme: `as in "beat"` (the phone table's example word), "silence".
std::string viseme_example(int code);

//! Every viseme of `lib` (blended with `mood`) or every emotion, one front-view tile of
//! tile_size pixels each with its caption strip (media::labelled_sheet): the DECtalk code and
//! its example word, or the emotion and its weight; `columns` per row (emotions: at most three,
//! so that the six make two rows).
//! `parts`, when given, are drawn too (teeth, gums, tongue in each viseme's tongue posture, eyes).
//! Each emotion has its eyelid and cheek channels (library/eyes.h); visemes those of `mood`.
LibrarySheet library_sheet(const library::VisemeLibrary& lib,
                           const rig::RiggedFace& face,
                           SheetContent content,
                           const library::EmotionTrack& mood,
                           int tile_size,
                           int columns,
                           const rig::MouthParts* parts = nullptr);

//! `face` posed with `a` and its eyelid and cheek channels `eyes` (rig/eyelids.h), its mouth
//! parts (if any) with `a` and `tongue`, rendered front on.
render::Image face_picture(render::Renderer& renderer,
                           const rig::RiggedFace& face,
                           const rig::Deformer& deformer,
                           const Activations& a,
                           const rig::MouthParts* parts,
                           const rig::TongueActivations& tongue = {},
                           render::View view = render::View::Front,
                           const rig::EyeActivations& eyes = {});

//! The bundled teeth, gums, tongue and eyes (rig::bundled_parts_asset under `samples`) placed on
//! `face`; none (and `why` says so, if given) when the asset is missing or cannot be placed.
std::optional<rig::MouthParts> bundled_mouth_parts(const rig::RiggedFace& face,
                                                   const std::filesystem::path& samples,
                                                   std::string* why = nullptr);

}  // namespace oris::produce
