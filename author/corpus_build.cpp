// A viseme library from many clips: the map (per clip), the reduce (pool) and the fit.

#include "author/corpus_build.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "capture/mouth_crops.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"
#include "speech/labels.h"
#include "speech/phonemes.h"

namespace oris::author {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A transcript ending this much after the clip, or before this share of it, is another clip's.
constexpr double kTranscriptOverrunS = 0.2;
constexpr double kTranscriptMinShare = 0.5;

// pocketsphinx keeps process-wide state (its log sink); one alignment at a time.
std::mutex& align_mutex() {
    static std::mutex m;
    return m;
}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

std::optional<std::string> grid_sentence(const std::filesystem::path& clip) {
    const std::string stem = lower(clip.stem().string());
    if (stem.size() < 6) return std::nullopt;
    const std::string code = stem.substr(stem.size() - 6);
    if (stem.size() > 6 && std::isalnum(static_cast<unsigned char>(stem[stem.size() - 7]))) return std::nullopt;
    auto pick = [](char c, std::string_view keys, std::initializer_list<const char*> words) -> std::optional<std::string> {
        const auto i = keys.find(c);
        if (i == std::string_view::npos) return std::nullopt;
        return std::string(*(words.begin() + i));
    };
    const auto command = pick(code[0], "blps", {"bin", "lay", "place", "set"});
    const auto colour = pick(code[1], "bgrw", {"blue", "green", "red", "white"});
    const auto prep = pick(code[2], "abiw", {"at", "by", "in", "with"});
    const char letter = code[3];
    const auto digit = pick(code[4], "z123456789", {"zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine"});
    const auto adverb = pick(code[5], "anps", {"again", "now", "please", "soon"});
    if (!command || !colour || !prep || !digit || !adverb || letter < 'a' || letter > 'z' || letter == 'w')
        return std::nullopt;
    return *command + " " + *colour + " " + *prep + " " + std::string(1, letter) + " " + *digit + " " + *adverb;
}

std::string talker_from_name(const std::filesystem::path& clip) {
    const std::string stem = clip.stem().string();
    const auto us = stem.find('_');
    if (us == std::string::npos || us < 2 || stem[0] != 's') return "";
    for (std::size_t i = 1; i < us; ++i)
        if (!std::isdigit(static_cast<unsigned char>(stem[i]))) return "";
    return stem.substr(0, us);
}

fit::VisemeTargets clip_targets(const LipTrack& track,
                                const std::vector<capture::KeyPosture>& keys,
                                const std::string& talker,
                                const fit::PoolOptions& options) {
    fit::VisemeTargets part;
    part.phone_set = "arpabet";
    part.source = track.source;
    const double s_mm = track.face_scale_px * track.mm_per_px;
    fit::TargetSource src{track.source, talker, std::nullopt};
    if (s_mm > 0 && std::isfinite(s_mm)) src.face_scale_mm = s_mm;
    part.sources.push_back(src);
    std::map<std::string, fit::VisemeTarget> by_label;
    for (const auto& k : keys) {
        if (!k.frame) continue;
        const auto& f = track.frames[static_cast<std::size_t>(*k.frame)];
        auto& t = by_label[k.segment.label];
        t.label = k.segment.label;
        t.observations.push_back({track.source, *k.frame, f.mm, f.normalised});
    }
    for (auto& [label, t] : by_label) part.targets.push_back(std::move(t));
    return fit::pool_viseme_targets({part}, {track.source}, options);
}

ClipResult map_clip(capture::Capturer& capturer, const ClipSpec& spec, const CorpusOptions& options) {
    ClipResult r;
    r.spec = spec;
    const std::string clip = spec.video.string();
    r.record.clip = clip;
    r.record.talker = spec.talker.empty() ? talker_from_name(spec.video) : spec.talker;
    auto t0 = Clock::now();
    capture::CaptureStats stats;
    LipTrack track = capturer.capture(spec.video, &stats);
    r.times.capture_s = since(t0);
    r.record.frames = stats.frames;
    r.record.valid = stats.valid;
    const double duration = track.fps > 0 ? static_cast<double>(track.frames.size()) / track.fps : 0.0;

    t0 = Clock::now();
    if (spec.transcript) {
        r.phones = speech::read_phone_segments(*spec.transcript, speech::LabelKind::Auto, options.dictionary);
        r.record.timings = "transcript " + spec.transcript->string();
        const double end = r.phones.empty() ? 0.0 : r.phones.back().end_s;
        if (duration > 0 && (end > duration + kTranscriptOverrunS || end < kTranscriptMinShare * duration))
            throw InvalidInput(clip + ": its transcript " + spec.transcript->string() + " ends at " + fixed(end, 2) +
                               " s but the clip lasts " + fixed(duration, 2) +
                               " s: a transcript of another clip? (left out)");
    } else {
        std::optional<std::string> text = spec.text;
        std::string how = "its text aligned on the clip's audio";
        if (!text) {
            text = grid_sentence(spec.video);
            if (text) how = "the GRID sentence of its name, \"" + *text + "\", aligned on the clip's audio";
        }
        if (!text && !options.recognise)
            throw InvalidInput(clip + ": no transcript, no text and no GRID name (phone recognition is off)");
        if (!text) how = "phone recognition on the clip's audio";
        speech::Alignment a;
        {
            const std::lock_guard<std::mutex> lock(align_mutex());
            try {
                a = speech::align_audio(spec.video, text, options.align);
            } catch (const std::exception& e) {
                throw InvalidInput(clip + ": no phone timings: " + e.what());
            }
        }
        if (a.low_confidence)
            r.notes.push_back("low-confidence alignment (short phones " + fixed(a.short_phone_share, 2) +
                              ", silenced speech " + fixed(a.silenced_speech_share, 2) + ")");
        r.phones = a.phones;
        r.record.timings = how;
    }
    r.times.timings_s = since(t0);

    t0 = Clock::now();
    r.keys = capture::key_postures(track, r.phones);
    int keyed = 0;
    for (const auto& k : r.keys) keyed += k.frame ? 1 : 0;
    r.record.segments = static_cast<int>(r.keys.size());
    r.record.key_postures = keyed;
    if (keyed == 0) throw InvalidInput(clip + ": no phone segment holds a valid frame (left out)");
    r.targets = clip_targets(track, r.keys, r.record.talker, options.pool);
    r.times.key_postures_s = since(t0);
    r.record.status = r.notes.empty() ? "used" : "used; " + r.notes.front();
    r.track = std::move(track);
    return r;
}

std::vector<library::CoverageRow> coverage_table(const BuildReport& report, const fit::VisemeTargets& pooled) {
    std::map<std::string, const fit::VisemeTarget*> by_label;
    for (const auto& t : pooled.targets) by_label[t.label] = &t;
    const auto set = speech::parse_phone_set(pooled.phone_set);
    std::vector<library::CoverageRow> rows;
    for (int v = 0; v < library::kVisemeCount; ++v) {
        library::CoverageRow row;
        row.code = std::string(library::kVisemeCodes[static_cast<std::size_t>(v)]);
        const auto& e = report.library.visemes[static_cast<std::size_t>(v)];
        for (const auto& t : pooled.targets)
            if (speech::map_phone(t.label, set) == v) row.labels.push_back(t.label);
        for (const auto& f : report.fitted)
            if (f.code == row.code) {
                const auto* t = by_label.at(f.label);
                row.observed = t->samples;
                row.outliers = static_cast<int>(t->outliers.size());
                row.residual_mm = f.max_residual_mm;
            }
        for (const auto& f : report.filled)
            if (f.code == row.code) row.residual_mm = f.max_residual_mm;
        row.method = e.provenance ? e.provenance->method : "rest";
        rows.push_back(std::move(row));
    }
    return rows;
}

std::map<std::string, EntryFrames> video_key_frames(const CorpusBuild& build, int per_entry, int size) {
    std::map<std::string, const ClipResult*> by_clip;
    for (const auto& c : build.clips)
        if (c.track) by_clip[c.record.clip] = &c;
    std::map<std::string, const fit::VisemeTarget*> by_label;
    for (const auto& t : build.pooled.targets) by_label[t.label] = &t;
    // code -> chosen observations; clip -> frames wanted
    std::map<std::string, std::vector<fit::TargetObservation>> chosen;
    std::map<std::string, std::vector<int>> wanted;
    for (const auto& f : build.report.fitted) {
        const auto it = by_label.find(f.label);
        if (it == by_label.end()) continue;
        const auto& obs = it->second->observations;
        const std::size_t n = std::min<std::size_t>(obs.size(), static_cast<std::size_t>(std::max(per_entry, 0)));
        for (std::size_t k = 0; k < n; ++k) {
            const auto& o = obs[k * obs.size() / n];
            chosen[f.code].push_back(o);
            wanted[o.clip].push_back(o.frame);
        }
    }
    std::map<std::string, std::map<int, capture::RgbImage>> crops;
    for (const auto& [clip, frames] : wanted) {
        const auto c = by_clip.find(clip);
        if (c == by_clip.end()) continue;
        crops[clip] = capture::mouth_crops(c->second->spec.video, *c->second->track, frames, size);
    }
    std::map<std::string, EntryFrames> out;
    for (const auto& [code, obs] : chosen)
        for (const auto& o : obs) {
            const auto c = crops.find(o.clip);
            if (c == crops.end()) continue;
            const auto img = c->second.find(o.frame);
            if (img == c->second.end()) continue;
            out[code].images.push_back({img->second.width, img->second.height, img->second.rgb});
            out[code].captions.push_back(std::filesystem::path(o.clip).filename().string() + "@" + std::to_string(o.frame));
        }
    return out;
}

CorpusBuild build_from_clips(const rig::RiggedFace& face,
                             const std::vector<ClipSpec>& clips,
                             const CorpusOptions& options) {
    const auto t_all = Clock::now();
    if (clips.empty()) throw InvalidInput("build: no clips");
    CorpusBuild out;
    out.clips.resize(clips.size());
    std::set<std::string> seen;
    std::vector<bool> duplicate(clips.size(), false);
    for (std::size_t i = 0; i < clips.size(); ++i)
        duplicate[i] = !seen.insert(std::filesystem::weakly_canonical(clips[i].video).string()).second;

    std::atomic<std::size_t> next{0};
    std::mutex error_mutex;
    std::string fatal;
    auto worker = [&] {
        std::optional<capture::Capturer> capturer;
        try {
            capturer.emplace(options.capture);
        } catch (const std::exception& e) {
            const std::lock_guard<std::mutex> lock(error_mutex);
            fatal = e.what();
            return;
        }
        for (std::size_t i = next++; i < clips.size(); i = next++) {
            ClipResult& r = out.clips[i];
            if (duplicate[i]) {
                r.spec = clips[i];
                r.record.clip = clips[i].video.string();
                r.record.status = "warning: " + r.record.clip + ": listed twice (left out)";
                continue;
            }
            try {
                r = map_clip(*capturer, clips[i], options);
            } catch (const std::exception& e) {
                const std::string clip = clips[i].video.string();
                std::string msg = e.what();
                if (msg.rfind(clip, 0) != 0) msg = clip + ": " + msg;
                r.spec = clips[i];
                r.targets.reset();
                r.record.clip = clip;
                if (r.record.talker.empty())
                    r.record.talker = clips[i].talker.empty() ? talker_from_name(clips[i].video) : clips[i].talker;
                r.record.status = "warning: " + msg;
            }
        }
    };
    const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(clips.size())));
    std::vector<std::thread> pool;
    for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (!fatal.empty()) throw IoError(fatal);

    std::vector<fit::VisemeTargets> parts;
    std::vector<std::string> names;
    for (const auto& r : out.clips) {
        out.times.capture_s += r.times.capture_s;
        out.times.timings_s += r.times.timings_s;
        out.times.key_postures_s += r.times.key_postures_s;
        if (r.targets) {
            parts.push_back(*r.targets);
            names.push_back(r.record.clip);
        }
    }
    if (parts.empty()) {
        std::string why;
        for (const auto& r : out.clips) why += "\n  " + r.record.status;
        throw InvalidInput("build: no clip could be used:" + why);
    }
    auto t0 = Clock::now();
    out.pooled = fit::pool_viseme_targets(parts, names, options.pool);
    out.times.pool_s = since(t0);

    t0 = Clock::now();
    out.report = build_library(face, out.pooled, "pool", options.build);
    out.times.fit_s = since(t0);
    library::BuildRecord rec;
    for (const auto& r : out.clips) rec.clips.push_back(r.record);
    rec.coverage = coverage_table(out.report, out.pooled);
    out.report.library.build = rec;
    out.times.total_s = since(t_all);
    return out;
}

}  // namespace oris::author
