#include "produce/animate_to_video.h"

#include "library/tongue.h"
#include "rig/eyelids.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "gltf/glb.h"
#include "library/starter.h"
#include "media/face_image.h"
#include "media/plot.h"
#include "media/video_encoder.h"
#include "rig/deform.h"
#include "rig/measure.h"
#include "rig/mesh.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/json_utf8.h"
#include "speech/audio.h"
#include "speech/phone_table.h"
#include "speech/synth.h"

namespace oris::produce {
namespace {

namespace fs = std::filesystem;

// The temporary WAV of in-memory audio (synthesised speech: `oris say`) beside the MP4.
constexpr const char* kSpeechWavSuffix = ".say.tmp.wav";

// The worst (largest) openness at the middle of the timeline's /p b m/ phones, or -inf.
double worst_bilabial_openness(const speech::PhonemeTimeline& timeline,
                               const std::vector<LipDimensions>& lips,
                               double fps) {
    double worst = -INFINITY;
    for (const auto& p : timeline.phones) {
        if (speech::lip_class(p.code) != speech::LipClass::Bilabial) continue;
        const double t = (p.start_s + p.end_s) / 2;
        const auto i = std::min(lips.size() - 1, static_cast<std::size_t>(std::lround(t * fps)));
        worst = std::max(worst, lips[i][LipDim::Openness].value_or(NAN));
    }
    return worst;
}

void write_plot(const fs::path& path,
                const std::string& title,
                const speech::PhonemeTimeline& timeline,
                const std::vector<library::AnimationFrame>& frames,
                const std::vector<LipDimensions>& lips) {
    std::vector<double> times;
    media::PlotSeries w{"lip width", {40, 90, 200}, {}}, h{"lip openness", {210, 50, 40}, {}};
    for (std::size_t i = 0; i < frames.size(); ++i) {
        times.push_back(frames[i].time_s);
        w.values.push_back(lips[i][LipDim::Width].value_or(NAN));
        h.values.push_back(lips[i][LipDim::Openness].value_or(NAN));
    }
    std::vector<media::PlotLabel> labels;
    for (const auto& p : timeline.phones)
        labels.push_back({p.start_s,
                          p.end_s,
                          std::string(library::kVisemeCodes[static_cast<std::size_t>(p.code)])});
    render::write_png(path, media::plot_lips(times, {w, h}, labels, title));
}

// The animation as a .glb (AnimateOutputs::glb) and its audio beside it.
void write_speech_glb(const AnimateOutputs& outputs,
                      const rig::RiggedFace& face,
                      const std::vector<library::AnimationFrame>& frames,
                      double fps,
                      std::vector<std::string>& written) {
    gltf::GlbRequest request;
    request.targets = outputs.glb_targets;
    request.mesh_extras_json = outputs.glb_mesh_extras_json;
    if (outputs.glb_parts) request.parts = &*outputs.glb_parts;
    const std::size_t named = request.targets.size();
    for (auto& e : library::muscle_entries(face.rig)) request.targets.push_back(std::move(e));
    const std::size_t channels = request.targets.size();
    for (auto& e : library::channel_entries()) request.targets.push_back(std::move(e));
    request.jaw_joint = true;
    gltf::Animation anim;
    anim.fps = fps;
    const rig::Deformer clamp(face.rig, face.mesh);
    for (const auto& f : frames) {
        const Activations c = clamp.clamped(f.contractions);
        std::vector<double> w(request.targets.size(), 0.0);
        // the jaw's morph target stays at 0: the joint turns it (a rotation is no linear blend)
        for (int id = 1; id < kActuatorCount; ++id) {
            const double hi = face.rig.clamp(id)[1];
            w[named + static_cast<std::size_t>(id)] = hi > 0 ? c[id] / hi : 0.0;
        }
        // the eyelid, cheek and tongue channels are linear in their contractions, targets at 1
        for (int k = 0; k < rig::kEyeActuatorCount; ++k)
            w[channels + library::channel_entry_of_eye(k)] = rig::clamp_eye(k, f.eyes[static_cast<std::size_t>(k)]);
        for (int k = 0; k < rig::kTongueActuatorCount; ++k)
            w[channels + library::channel_entry_of_tongue(k)] = f.tongue[static_cast<std::size_t>(k)];
        anim.weights.push_back(std::move(w));
        anim.jaw.push_back(c[kJawId]);
    }
    request.animation = anim;
    const fs::path wav = glb_audio_path(outputs.glb);
    nlohmann::ordered_json extras = {{"fps", fps}, {"frames", frames.size()}};
    if (outputs.audio) extras["audio"] = wav.filename().string();
    // the viewer reads the audio's name back from the .glb: one JSON cannot hold is refused
    // before the WAV is written
    jsonio::check_utf8(extras, outputs.glb.string() + ": asset.extras");
    if (outputs.audio) {
        if (outputs.audio->file.empty()) {
            speech::write_wav(wav, outputs.audio->samples, outputs.audio->sample_rate);
        } else {
            const auto pcm = speech::decode_audio(outputs.audio->file, {0, 1, 0, speech::SampleFormat::Int16});
            speech::write_wav(wav, pcm.int16, pcm.sample_rate);
        }
    }
    request.asset_extras_json = extras.dump();
    gltf::write_glb(outputs.glb, face, request);
    written.push_back(outputs.glb.string());
    if (outputs.audio) written.push_back(wav.string());
}

}  // namespace

fs::path glb_audio_path(const fs::path& glb) { return fs::path(glb).replace_extension(".wav"); }

void write_curves(const fs::path& path,
                  const std::vector<library::AnimationFrame>& frames,
                  const std::vector<LipDimensions>& lips,
                  CurveColumns columns) {
    const bool contractions = columns == CurveColumns::ContractionsAndLipDimensions;
    write_file_atomically(path, [&](std::ostream& out) {
        out << "time_s";
        if (contractions) {
            for (auto n : kActuatorNames) out << ',' << n;
            for (auto n : rig::kEyeActuatorNames) out << ',' << n;
            for (auto n : rig::kTongueActuatorNames) out << ',' << n;
        }
        for (auto n : kLipDimNames) out << ',' << n << "_mm";
        out << '\n';
        for (std::size_t i = 0; i < frames.size(); ++i) {
            out << general(frames[i].time_s);
            if (contractions) {
                for (int p = 0; p < kActuatorCount; ++p)
                    out << ',' << general(frames[i].contractions[p]);
                for (int k = 0; k < rig::kEyeActuatorCount; ++k)
                    out << ',' << general(rig::clamp_eye(k, frames[i].eyes[static_cast<std::size_t>(k)]));
                for (double c : frames[i].tongue) out << ',' << general(c);
            }
            for (int d = 0; d < kLipDimCount; ++d) {
                const auto& v = lips[i].mm[static_cast<std::size_t>(d)];
                out << ',';
                if (v && std::isfinite(*v)) out << general(*v);
            }
            out << '\n';
        }
    });
}

library::VisemeLibrary library_or_starter(const fs::path& path, const rig::RiggedFace& face) {
    if (!path.empty()) return library::read_library(path);
    return library::starter_library(rig::Deformer(face.rig, face.mesh));
}

AnimateReport animate_to_video(const speech::PhonemeTimeline& timeline,
                               const library::VisemeLibrary& lib,
                               const rig::RiggedFace& face,
                               const library::EmotionTrack& mood,
                               library::AnimateOptions options,
                               const AnimateOutputs& outputs) {
    options.limits = library::rig_limits(face.rig);
    const auto frames = library::animate(timeline, lib, mood, options);
    const rig::Deformer deformer(face.rig, face.mesh);
    AnimateReport report;
    report.frames = frames.size();
    report.lips.resize(frames.size());

    // Poses every frame, measures its lips, and hands it to the encoder and the meshes folder.
    std::vector<double> times;
    for (const auto& f : frames) times.push_back(f.time_s);
    auto pose_frames = [&](media::VideoEncoder* video, render::Renderer* renderer) {
        if (!outputs.meshes.empty()) fs::create_directories(outputs.meshes);
        const rig::MouthParts* parts = video && outputs.video->parts ? &*outputs.video->parts : nullptr;
        const auto lids = rig::make_eyelids(face.rig, face.mesh.positions, parts);
        std::vector<glm::dvec3> posed;
        for (std::size_t i = 0; i < frames.size(); ++i) {
            deformer.pose(frames[i].contractions, posed);
            rig::pose_eyelids(lids, frames[i].eyes, posed);
            report.lips[i] = rig::measure_lips(face.rig, posed, face.mesh.positions);
            if (video && parts) {
                const auto extra = media::extra_parts(
                    *parts, rig::pose_mouth_parts(*parts, deformer, frames[i].contractions, frames[i].tongue));
                video->add(media::render_face(*renderer, face, posed, outputs.video->view, false, &extra));
            } else if (video) {
                video->add(media::render_face(*renderer, face, posed, outputs.video->view, false));
            }
            if (!outputs.meshes.empty()) {
                char name[32];
                std::snprintf(name, sizeof name, "frame_%05zu.obj", i);
                rig::write_mesh(outputs.meshes / name, face.mesh, posed);
            }
        }
    };
    if (const auto& v = outputs.video) {
        std::optional<TemporaryFile> wav;
        std::optional<fs::path> audio;
        if (v->audio && v->audio->file.empty()) {
            wav.emplace(v->path, kSpeechWavSuffix);
            speech::write_wav(wav->path(), v->audio->samples, v->audio->sample_rate);
            audio = wav->path();
        } else if (v->audio) {
            audio = v->audio->file;
        }
        replace_file_atomically(v->path, [&](const fs::path& tmp) {
            render::Renderer renderer(v->width, v->height);  // one for all frames
            media::VideoEncoder video(tmp, v->width, v->height, options.fps, audio);
            pose_frames(&video, &renderer);
            video.finish();
        });
        report.written.push_back(v->path.string());
    } else {
        pose_frames(nullptr, nullptr);
    }
    if (!outputs.meshes.empty()) report.written.push_back(outputs.meshes.string());
    if (!outputs.curves.empty()) {
        switch (outputs.curves_format) {
            case CurvesFormat::Oris:
                write_curves(outputs.curves, frames, report.lips, outputs.curve_columns);
                break;
            case CurvesFormat::Oculus:
                write_oculus_curves(outputs.curves, times, oculus_weights(timeline, lib, times));
                break;
            case CurvesFormat::Arkit:
                if (outputs.arkit_shapes.empty())
                    throw InvalidInput("--curves-format arkit: no ARKit shapes to fit the frames to");
                write_arkit_curves(outputs.curves, frames, outputs.arkit_shapes, options.fps);
                break;
            case CurvesFormat::Rhubarb: write_rhubarb_cues(outputs.curves, timeline); break;
        }
        report.written.push_back(outputs.curves.string());
    }
    if (!outputs.plot.empty()) {
        write_plot(outputs.plot, outputs.plot_title, timeline, frames, report.lips);
        report.written.push_back(outputs.plot.string());
    }
    if (!outputs.glb.empty()) write_speech_glb(outputs, face, frames, options.fps, report.written);
    const double worst = worst_bilabial_openness(timeline, report.lips, options.fps);
    if (std::isfinite(worst)) report.max_bilabial_openness_mm = worst;
    return report;
}

}  // namespace oris::produce
