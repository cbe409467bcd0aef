#include "produce/pose.h"

#include <algorithm>

#include "library/eyes.h"
#include "library/posture.h"
#include "library/tongue.h"
#include "media/face_image.h"
#include "rig/deform.h"
#include "rig/mesh.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"
#include "speech/phone_table.h"

namespace oris::produce {

Activations set_on_top(Activations base, const Activations& set) {
    for (int i = 0; i < kActuatorCount; ++i)
        if (set[i] != 0) base[i] = set[i];
    return base;
}

rig::LipMeasurement write_pose(const rig::RiggedFace& face,
                               const Activations& a,
                               const std::filesystem::path& out,
                               const ImageRequest& image,
                               const PoseChannels& channels) {
    const rig::Deformer deformer(face.rig, face.mesh);
    auto posed = deformer.pose(a);
    if (std::any_of(channels.eyes.begin(), channels.eyes.end(), [](double c) { return c != 0; }))
        rig::pose_eyelids(rig::make_eyelids(face.rig, face.mesh.positions, channels.parts), channels.eyes, posed);
    if (lower_extension(out) == ".png") {
        render::Renderer renderer(image.width, image.height, render::kStillSamples);
        if (channels.parts) {
            const auto extra = media::extra_parts(
                *channels.parts, rig::pose_mouth_parts(*channels.parts, deformer, a, channels.tongue));
            render::write_png(
                out, media::render_face(renderer, face, posed, image.view, image.show_muscles, &extra));
        } else {
            render::write_png(out, media::render_face(renderer, face, posed, image.view, image.show_muscles));
        }
    } else {
        rig::write_mesh(out, face.mesh, posed);
    }
    return rig::measure_lips_full(face.rig, posed, face.mesh.positions);
}

rig::LipMeasurement measure_pose(const rig::RiggedFace& face, const Activations& a) {
    const rig::Deformer deformer(face.rig, face.mesh);
    return rig::measure_lips_full(face.rig, deformer.pose(a), face.mesh.positions);
}

std::string viseme_example(int code) {
    std::string word(speech::kPhoneTable[static_cast<std::size_t>(code)].example);
    std::erase(word, '*');  // the table marks examples oris chose; a caption needs only the word
    return code == 0 ? word : "as in \"" + word + "\"";
}

render::Image face_picture(render::Renderer& renderer,
                           const rig::RiggedFace& face,
                           const rig::Deformer& deformer,
                           const Activations& a,
                           const rig::MouthParts* parts,
                           const rig::TongueActivations& tongue,
                           render::View view,
                           const rig::EyeActivations& eyes) {
    auto posed = deformer.pose(a);
    if (std::any_of(eyes.begin(), eyes.end(), [](double c) { return c != 0; }))
        rig::pose_eyelids(rig::make_eyelids(face.rig, face.mesh.positions, parts), eyes, posed);
    if (parts == nullptr) return media::render_face(renderer, face, posed, view, false);
    const auto extra = media::extra_parts(*parts, rig::pose_mouth_parts(*parts, deformer, a, tongue));
    return media::render_face(renderer, face, posed, view, false, &extra);
}

LibrarySheet library_sheet(const library::VisemeLibrary& lib,
                           const rig::RiggedFace& face,
                           SheetContent content,
                           const library::EmotionTrack& mood,
                           int tile_size,
                           int columns,
                           const rig::MouthParts* parts) {
    const rig::Deformer deformer(face.rig, face.mesh);
    render::Renderer renderer(tile_size, tile_size, render::kStillSamples);
    std::vector<media::SheetCell> cells;
    auto cell = [&](const Activations& a, const rig::TongueActivations& tongue, const rig::EyeActivations& eyes,
                    std::string title, std::string detail) {
        cells.push_back({face_picture(renderer, face, deformer, a, parts, tongue, render::View::Front, eyes),
                         std::move(title), std::move(detail)});
    };
    if (content == SheetContent::Visemes) {
        for (int v = 0; v < library::kVisemeCount; ++v)
            cell(library::posture(lib, face.rig, v, mood, 1.0), library::tongue_posture(v),
                 library::posture_channels(v, mood, 1.0),
                 std::string(library::kVisemeCodes[static_cast<std::size_t>(v)]), viseme_example(v));
    } else {
        for (int e = 0; e < library::kEmotionCount; ++e)
            cell(lib.emotions[static_cast<std::size_t>(e)].contractions, {}, library::emotion_eyes(e),
                 std::string(library::kEmotionNames[static_cast<std::size_t>(e)]), "weight " + fixed(1.0, 1));
        columns = std::min(columns, 3);
    }
    return {media::labelled_sheet(cells, columns), cells.size()};
}

std::optional<rig::MouthParts> bundled_mouth_parts(const rig::RiggedFace& face,
                                                   const std::filesystem::path& samples,
                                                   std::string* why) {
    try {
        return rig::place_mouth_parts(
            face.rig, face.mesh, rig::read_parts_asset(rig::bundled_parts_asset(samples), rig::parse_unit("cm")));
    } catch (const InvalidInput& e) {
        if (why) *why = e.what();
    } catch (const IoError& e) {
        if (why) *why = e.what();
    }
    return std::nullopt;
}

}  // namespace oris::produce
