#pragma once
// Shared by author's sources: a face with its lip model, a library's entries one by one, and
// whether a set of lip dimensions holds any observed value.

#include <algorithm>
#include <cstddef>
#include <string>

#include "fit/lip_model.h"
#include "library/viseme_library.h"
#include "rig/deform.h"
#include "rig/rig_io.h"
#include "rig/vocab/lip_dimensions.h"

namespace oris::author::detail {

//! A rigged face's deformer and the lip model of its 20 mouth points (the face must outlive it).
struct FaceModel {
    rig::Deformer deformer;
    fit::LipModel model;
    explicit FaceModel(const rig::RiggedFace& face)
        : deformer(face.rig, face.mesh), model(fit::make_lip_model(deformer)) {}
};

//! Calls fn(entry, name, is_viseme) for the visemes in code order, then the emotions.
template <class Library, class Fn>
void for_each_entry(Library& lib, Fn&& fn) {
    for (int v = 0; v < library::kVisemeCount; ++v)
        fn(lib.visemes[static_cast<std::size_t>(v)],
           std::string(library::kVisemeCodes[static_cast<std::size_t>(v)]),
           true);
    for (int k = 0; k < library::kEmotionCount; ++k)
        fn(lib.emotions[static_cast<std::size_t>(k)],
           std::string(library::kEmotionNames[static_cast<std::size_t>(k)]),
           false);
}

inline bool any_observed(const LipDimensions& d) {
    return std::any_of(d.mm.begin(), d.mm.end(), [](const auto& v) { return v.has_value(); });
}

}  // namespace oris::author::detail
