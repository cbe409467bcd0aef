// The readers the fuzz targets drive (fuzz/readers.h): each reads a path the way the oris
// commands do.

#include "fuzz/readers.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "author/manifest.h"
#include "author/shape_map.h"
#include "capture/detail/mpeg_ps.h"
#include "cli/common.h"
#include "fit/activation_track_io.h"
#include "fit/viseme_targets.h"
#include "gltf/viewer.h"
#include "library/animate.h"
#include "library/viseme_library.h"
#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/place.h"
#include "rig/rig_io.h"
#include "rig/track_io.h"
#include "rig/vocab/errors.h"
#include "speech/audio.h"
#include "speech/pronouncing_dictionary.h"
#include "speech/transcript.h"

namespace oris::fuzz {
namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::string mesh(const fs::path& p) {
    (void)rig::read_mesh(p, rig::parse_unit("cm"));
    return p.string();
}

// The bundled MediaPipe rig, which --set names and the shape map's contractions are checked
// against.
const rig::Rig& sample_rig() {
    static const rig::Rig r = rig::read_rig(fs::path(ORIS_SAMPLES_DIR) / "mediapipe" / "rig.json");
    return r;
}

template <speech::TranscriptFormat F>
std::string transcript(const fs::path& p) {
    speech::TranscriptOptions o;
    o.format = F;
    (void)speech::read_transcript(p, o);
    return p.string();
}

// The manifest's clips go on into JSON outputs (the targets' and library's sources, the build
// report): what the reader accepts must be writable there.
std::string manifest(const fs::path& p) {
    for (const auto& c : author::read_manifest(p)) {
        nlohmann::json j = {c.video.string(), c.transcript ? c.transcript->string() : "", c.text.value_or(""),
                            c.talker};
        (void)j.dump();
    }
    return p.string();
}

using speech::TranscriptFormat;

constexpr Reader kReaders[] = {
    {"mesh_obj", ".obj", mesh},
    {"mesh_ply", ".ply", mesh},
    {"mesh_off", ".off", mesh},
    {"mesh_stl", ".stl", mesh},
    {"rig", ".json", [](const fs::path& p) { (void)rig::read_rig(p); return p.string(); }},
    {"landmarks", ".json",
     [](const fs::path& p) { (void)rig::read_landmarks(p, 500); return p.string(); }},
    {"library", ".json", [](const fs::path& p) { (void)library::read_library(p); return p.string(); }},
    {"targets", ".json", [](const fs::path& p) { (void)fit::read_viseme_targets(p); return p.string(); }},
    {"lip_track_json", ".json", [](const fs::path& p) { (void)read_lip_track(p); return p.string(); }},
    {"activation_track", ".json",
     [](const fs::path& p) { (void)fit::read_activation_track(p); return p.string(); }},
    {"emotion_track", ".tsv",
     [](const fs::path& p) { (void)library::read_emotion_track(p); return p.string(); }},
    {"transcript_lab", ".lab", transcript<TranscriptFormat::HtkLab>},
    {"transcript_textgrid", ".TextGrid", transcript<TranscriptFormat::TextGrid>},
    {"transcript_mfa", ".json", transcript<TranscriptFormat::MfaJson>},
    {"transcript_rhubarb_tsv", ".tsv", transcript<TranscriptFormat::RhubarbTsv>},
    {"transcript_rhubarb_json", ".json", transcript<TranscriptFormat::RhubarbJson>},
    {"transcript_align", ".align", transcript<TranscriptFormat::GridAlign>},
    {"transcript_tsv", ".tsv", transcript<TranscriptFormat::Tsv>},
    {"mpeg_ps", ".mpg",
     [](const fs::path& p) {
         const auto c = capture::detail::check_program_stream(p);
         (void)capture::detail::describe(c);
         return p.string();
     }},
    {"lip_line", ".txt", [](const fs::path& p) { (void)rig::read_vertex_loop(p.string()); return p.string(); }},
    {"dictionary", ".dict",
     [](const fs::path& p) { (void)speech::PronouncingDictionary::read(p); return p.string(); }},
    {"glb", ".glb", [](const fs::path& p) { (void)gltf::read_glb_summary(p); return p.string(); }},
    {"audio", ".wav", [](const fs::path& p) { (void)speech::decode_audio(p); return p.string(); }},
    {"manifest", ".tsv", manifest},
    {"shape_map", ".json",
     [](const fs::path& p) { (void)author::read_shape_map(p, sample_rig()); return p.string(); }},
    {"set_option", ".txt",
     [](const fs::path& p) {
         (void)cli::parse_set(contents(p), sample_rig());
         return std::string("--set");
     },
     "--set"},
    {"emotion_option", ".txt",
     [](const fs::path& p) {
         (void)library::parse_emotion(contents(p));
         return std::string("emotion");
     },
     "emotion"},
};

}  // namespace

std::span<const Reader> readers() { return kReaders; }

const Reader* find_reader(std::string_view name) {
    for (const auto& r : kReaders)
        if (r.name == name) return &r;
    return nullptr;
}

void warm_up(const Reader& reader) {
    if (reader.name.starts_with("transcript_") || reader.name == "dictionary")
        (void)speech::PronouncingDictionary::cmu();
    if (reader.name == "set_option" || reader.name == "shape_map") (void)sample_rig();
}

Outcome feed(const Reader& reader, const fs::path& path) {
    // The name a message must contain: the path for files, the option for option parsers.
    const std::string name = reader.option.empty() ? path.string() : std::string(reader.option);
    auto check_named = [&](const std::exception& e) {
        const std::string what = e.what();
        if (what.find(name) == std::string::npos)
            throw std::logic_error(std::string(reader.name) + ": error message does not name '" + name +
                                   "': " + what);
    };
    try {
        (void)reader.read(path);
        return Outcome::Accepted;
    } catch (const InvalidInput& e) {
        check_named(e);
    } catch (const IoError& e) {
        check_named(e);
    } catch (const std::exception& e) {
        throw std::logic_error(std::string(reader.name) + ": " + path.string() +
                               ": unexpected exception (not InvalidInput/IoError): " + e.what());
    }
    return Outcome::Refused;
}

}  // namespace oris::fuzz
