#include "produce/pose.h"

#include <algorithm>

#include "library/posture.h"
#include "media/face_image.h"
#include "rig/deform.h"
#include "rig/mesh.h"
#include "rig/vocab/text.h"

namespace oris::produce {

Activations set_on_top(Activations base, const Activations& set) {
    for (int i = 0; i < kActuatorCount; ++i)
        if (set[i] != 0) base[i] = set[i];
    return base;
}

rig::LipMeasurement write_pose(const rig::RiggedFace& face,
                               const Activations& a,
                               const std::filesystem::path& out,
                               const ImageRequest& image) {
    const rig::Deformer deformer(face.rig, face.mesh);
    const auto posed = deformer.pose(a);
    if (lower_extension(out) == ".png") {
        render::Renderer renderer(image.width, image.height);
        render::write_png(
            out, media::render_face(renderer, face, posed, image.view, image.show_muscles));
    } else {
        rig::write_mesh(out, face.mesh, posed);
    }
    return rig::measure_lips_full(face.rig, posed, face.mesh.positions);
}

rig::LipMeasurement measure_pose(const rig::RiggedFace& face, const Activations& a) {
    const rig::Deformer deformer(face.rig, face.mesh);
    return rig::measure_lips_full(face.rig, deformer.pose(a), face.mesh.positions);
}

LibrarySheet library_sheet(const library::VisemeLibrary& lib,
                           const rig::RiggedFace& face,
                           SheetContent content,
                           const library::EmotionTrack& mood,
                           int tile_size,
                           int columns) {
    const rig::Deformer deformer(face.rig, face.mesh);
    render::Renderer renderer(tile_size, tile_size);
    std::vector<render::Image> tiles;
    std::vector<glm::dvec3> posed;
    auto tile = [&](const Activations& a, std::string_view label) {
        deformer.pose(a, posed);
        tiles.push_back(media::render_face(renderer, face, posed, render::View::Front, false));
        media::label_image(tiles.back(), std::string(label));
    };
    if (content == SheetContent::Visemes) {
        for (int v = 0; v < library::kVisemeCount; ++v)
            tile(library::posture(lib, face.rig, v, mood, 1.0),
                 library::kVisemeCodes[static_cast<std::size_t>(v)]);
    } else {
        for (int e = 0; e < library::kEmotionCount; ++e)
            tile(lib.emotions[static_cast<std::size_t>(e)].contractions,
                 library::kEmotionNames[static_cast<std::size_t>(e)]);
        columns = std::min(columns, 3);
    }
    return {media::contact_sheet(tiles, columns), tiles.size()};
}

}  // namespace oris::produce
