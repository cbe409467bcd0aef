// The readers the fuzz targets drive (fuzz/readers.h): each reads a path the way the oris
// commands do.

#include "fuzz/readers.h"

#include <cmath>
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
#include "library/starter.h"
#include "library/stream_session.h"
#include "library/viseme_library.h"
#include "rig/landmarks.h"
#include "rig/mesh.h"
#include "rig/place.h"
#include "rig/rig_io.h"
#include "rig/track_io.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/limits.h"
#include "rig/vocab/text.h"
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

// The frames oris stream writes must be JSON (one object a line) whose numbers are all finite,
// at t = n / fps in order. \throw std::logic_error describing a frame that is not.
void check_frame(const std::string& line, long long n, double fps) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("t") || !j["t"].is_number())
        throw std::logic_error("stream_events: frame " + std::to_string(n) + " is not a JSON object with \"t\": " +
                               line.substr(0, 200));
    if (std::abs(j["t"].get<double>() - static_cast<double>(n) / fps) > 1e-6)
        throw std::logic_error("stream_events: frame " + std::to_string(n) + " out of order: " + line.substr(0, 200));
    for (const char* group : {"weights", "channels"})
        for (const auto& [name, v] : j.at(group).items())
            if (!v.is_number() || !std::isfinite(v.get<double>()))
                throw std::logic_error("stream_events: frame " + std::to_string(n) + ": " + group + "." + name +
                                       " is not a finite number: " + line.substr(0, 200));
}

// oris stream's event lines (library/stream_session.h), read the way cmd_stream reads stdin (the
// file's name standing for "stdin" in messages), with the bundled MediaPipe rig and library; the
// frames it writes are checked (check_frame).
std::string stream_events(const fs::path& p) {
    static const library::VisemeLibrary lib =
        library::read_library(fs::path(ORIS_SAMPLES_DIR) / "mediapipe" / "starter_library.json");
    library::AnimateOptions ao;
    ao.limits = library::rig_limits(sample_rig());
    library::StreamSession session(lib, ao, {});
    long long frames = 0;
    const auto emit = [&](const std::string& line) { check_frame(line, frames++, ao.fps); };
    std::ifstream in(p, std::ios::binary);
    for_each_line(in, p.string(), [&](const std::string& line, int number) { session.line(line, number, p.string(), emit); });
    session.end(emit);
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
    {"stream_events", ".jsonl", stream_events},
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
    if (reader.name == "set_option" || reader.name == "shape_map" || reader.name == "stream_events") (void)sample_rig();
    // an event at t makes t * fps frames, each computed: a few thousand (100 s at 30 fps) keep
    // one input within the timeout; the limit's own check is what is fuzzed, not its size
    if (reader.name == "stream_events") set_limit(Limit::VideoFrames, 3000);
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
