// The C interface (capi/oris.h) over rig, speech and library: every entry point catches every
// exception and turns it into a status and a per-thread message.

#include "capi/oris.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <string_view>

#include "library/morph_names.h"
#include "library/posture.h"
#include "library/starter.h"
#include "library/stream.h"
#include "rig/deform.h"
#include "rig/eyelids.h"
#include "rig/measure.h"
#include "rig/rig_io.h"
#include "rig/vocab/errors.h"
#include "speech/phonemes.h"

static_assert(ORIS_CHANNEL_COUNT == oris::rig::kEyeActuatorCount + oris::rig::kTongueActuatorCount);

struct oris_face {
    oris::rig::RiggedFace face;
    oris::rig::Deformer deformer;
    // the face's channels (rig/eyelids.h), or why it has none (an eye or mouth landmark absent)
    std::optional<oris::rig::Eyelids> channels;
    std::string no_channels;
    explicit oris_face(oris::rig::RiggedFace f) : face(std::move(f)), deformer(face.rig, face.mesh) {
        try {
            channels = oris::rig::make_eyelids(face.rig, face.mesh.positions);
        } catch (const oris::InvalidInput& e) {
            no_channels = e.what();
        }
    }
};
struct oris_library {
    oris::library::VisemeLibrary lib;
};
struct oris_stream {
    oris::library::StreamAnimator animator;
    std::vector<double> weights;
    std::vector<glm::dvec3> posed;
};

namespace {

thread_local std::string g_error;

struct BadArgument : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

template <class Fn>
oris_status guard(Fn&& fn) noexcept {
    try {
        fn();
        g_error.clear();
        return ORIS_OK;
    } catch (const BadArgument& e) {
        g_error = e.what();
        return ORIS_INVALID_ARGUMENT;
    } catch (const oris::InvalidInput& e) {
        g_error = e.what();
        return ORIS_INVALID_INPUT;
    } catch (const oris::IoError& e) {
        g_error = e.what();
        return ORIS_IO_ERROR;
    } catch (const std::bad_alloc&) {
        g_error = "out of memory";
        return ORIS_OUT_OF_MEMORY;
    } catch (const std::exception& e) {
        g_error = e.what();
        return ORIS_INTERNAL;
    } catch (...) {
        g_error = "unknown error";
        return ORIS_INTERNAL;
    }
}

template <class T>
T* need(T* p, const char* what) {
    if (!p) throw BadArgument(std::string(what) + " is NULL");
    return p;
}

oris::Activations read_contractions(const double* c) {
    need(c, "contractions");
    oris::Activations a;
    for (int i = 0; i < oris::kActuatorCount; ++i) a[i] = c[i];
    return a;
}

void write_contractions(const oris::Activations& a, double* out) {
    for (int i = 0; i < oris::kActuatorCount; ++i) out[i] = a[i];
}

void write_vertices(const std::vector<glm::dvec3>& v, double* out, size_t capacity) {
    need(out, "vertices");
    if (capacity < 3 * v.size())
        throw BadArgument("vertices: capacity " + std::to_string(capacity) + " < " + std::to_string(3 * v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
        out[3 * i] = v[i].x;
        out[3 * i + 1] = v[i].y;
        out[3 * i + 2] = v[i].z;
    }
}

int emotion_or_throw(const char* name) {
    const int e = oris::library::emotion_index(name);
    if (e < 0) throw oris::InvalidInput(std::string("'") + name + "' is not an emotion");
    return e;
}

const oris::library::MorphTable* table_of(const char* id) {
    static const auto oculus = oris::library::oculus_morphs();
    static const auto dectalk = oris::library::dectalk_morphs();
    if (!id) return nullptr;
    const std::string s(id);
    if (s == "oculus") return &oculus;
    if (s == "dectalk") return &dectalk;
    return nullptr;
}

}  // namespace

extern "C" {

const char* oris_version(void) { return ORIS_VERSION; }
const char* oris_last_error(void) { return g_error.c_str(); }

const char* oris_actuator_name(int id) {
    if (id < 0 || id >= oris::kActuatorCount) return nullptr;
    return oris::kActuatorNames[static_cast<std::size_t>(id)].data();
}
int oris_actuator_index(const char* name) {
    if (!name) return -1;
    const auto id = oris::find_actuator(name);
    return id ? id->value : -1;
}
const char* oris_lip_dimension_name(int i) {
    if (i < 0 || i >= oris::kLipDimCount) return nullptr;
    return oris::kLipDimNames[static_cast<std::size_t>(i)].data();
}
int oris_viseme_index(const char* code) { return code ? oris::speech::viseme_index(code) : -1; }
int oris_emotion_index(const char* name) { return name ? oris::library::emotion_index(name) : -1; }

const char* oris_channel_name(int i) {
    static const auto names = [] {
        std::array<std::string, ORIS_CHANNEL_COUNT> n;
        for (int k = 0; k < oris::rig::kEyeActuatorCount; ++k) n[static_cast<std::size_t>(k)] = oris::rig::kEyeActuatorNames[static_cast<std::size_t>(k)];
        for (int k = 0; k < oris::rig::kTongueActuatorCount; ++k)
            n[static_cast<std::size_t>(oris::rig::kEyeActuatorCount + k)] = oris::rig::kTongueActuatorNames[static_cast<std::size_t>(k)];
        return n;
    }();
    return i >= 0 && i < ORIS_CHANNEL_COUNT ? names[static_cast<std::size_t>(i)].c_str() : nullptr;
}
int oris_channel_index(const char* name) {
    if (!name) return -1;
    for (int i = 0; i < ORIS_CHANNEL_COUNT; ++i)
        if (std::string_view(oris_channel_name(i)) == name) return i;
    return -1;
}

oris_status oris_face_load(const char* rig_path, oris_face** out) {
    return guard([&] {
        need(out, "out");
        *out = nullptr;
        *out = new oris_face(oris::rig::load_rigged_face(need(rig_path, "rig_path")));
    });
}
void oris_face_free(oris_face* face) { delete face; }
size_t oris_face_vertex_count(const oris_face* face) { return face ? face->deformer.rest().size() : 0; }

oris_status oris_face_pose(const oris_face* face, const double* contractions, double* vertices, size_t capacity) {
    return guard([&] {
        need(face, "face");
        write_vertices(face->deformer.pose(read_contractions(contractions)), vertices, capacity);
    });
}

oris_status oris_face_pose_channels(const oris_face* face, const double* contractions, const double* channels,
                                    double* vertices, size_t capacity) {
    return guard([&] {
        need(face, "face");
        auto posed = face->deformer.pose(read_contractions(contractions));
        if (channels) {
            oris::rig::EyeActivations c{};
            for (int k = 0; k < ORIS_CHANNEL_COUNT; ++k)
                if (!std::isfinite(channels[k]))
                    throw oris::InvalidInput(std::string("channel ") + oris_channel_name(k) + " is not a finite number");
            for (int k = 0; k < oris::rig::kEyeActuatorCount; ++k) c[static_cast<std::size_t>(k)] = channels[k];
            if (std::any_of(c.begin(), c.end(), [](double x) { return x != 0; })) {
                if (!face->channels) throw oris::InvalidInput(face->no_channels);
                oris::rig::pose_eyelids(*face->channels, c, posed);
            }
        }
        write_vertices(posed, vertices, capacity);
    });
}

oris_status oris_face_measure(const oris_face* face, const double* contractions, double* lips_mm) {
    return guard([&] {
        need(face, "face");
        need(lips_mm, "lips_mm");
        const auto posed = face->deformer.pose(read_contractions(contractions));
        const auto lips = oris::rig::measure_lips(face->face.rig, posed, face->deformer.rest());
        for (int i = 0; i < oris::kLipDimCount; ++i)
            lips_mm[i] = lips.mm[static_cast<std::size_t>(i)].value_or(std::nan(""));
    });
}

oris_status oris_library_load(const char* path, oris_library** out) {
    return guard([&] {
        need(out, "out");
        *out = nullptr;
        *out = new oris_library{oris::library::read_library(need(path, "path"))};
    });
}
void oris_library_free(oris_library* library) { delete library; }

oris_status oris_library_posture(const oris_library* library, const oris_face* face, int code,
                                 const char* emotion, double emotion_weight, double speech_weight,
                                 double* contractions) {
    return guard([&] {
        need(library, "library");
        need(face, "face");
        need(contractions, "contractions");
        if (code < 0 || code >= oris::library::kVisemeCount)
            throw oris::InvalidInput("viseme code " + std::to_string(code) + " outside 0-55");
        oris::library::EmotionTrack mood;
        if (emotion && *emotion) {
            if (!(emotion_weight >= 0 && emotion_weight <= 1))
                throw oris::InvalidInput("emotion weight outside [0, 1]");
            mood.keys.push_back({0.0, emotion_or_throw(emotion), emotion_weight});
        }
        if (!(speech_weight >= 0 && speech_weight <= 1)) throw oris::InvalidInput("speech weight outside [0, 1]");
        write_contractions(oris::library::posture(library->lib, face->face.rig, code, mood, speech_weight),
                           contractions);
    });
}

void oris_stream_options_default(oris_stream_options* options) {
    if (!options) return;
    options->mode = ORIS_INTERPOLATE;
    options->cubic = 1;
    options->fps = 30;
    options->speech_weight = 1;
    options->blinks = 1;
}

oris_status oris_stream_new(const oris_library* library, const oris_face* face,
                            const oris_stream_options* options, oris_stream** out) {
    return guard([&] {
        need(out, "out");
        *out = nullptr;
        need(library, "library");
        oris_stream_options o;
        oris_stream_options_default(&o);
        if (options) o = *options;
        oris::library::AnimateOptions ao;
        switch (o.mode) {
            case ORIS_INTERPOLATE: ao.mode = oris::library::TransitionMode::Interpolate; break;
            case ORIS_COARTICULATE: ao.mode = oris::library::TransitionMode::Coarticulate; break;
            case ORIS_DYNAMICS: ao.mode = oris::library::TransitionMode::Dynamics; break;
            default: throw oris::InvalidInput("mode " + std::to_string(static_cast<int>(o.mode)) + ": expected 0, 1 or 2");
        }
        ao.interpolation = o.cubic ? oris::library::Interpolation::MonotoneCubic : oris::library::Interpolation::Linear;
        ao.fps = o.fps;
        ao.speech_weight = o.speech_weight;
        ao.blinks = o.blinks != 0;
        if (face) ao.limits = oris::library::rig_limits(face->face.rig);
        *out = new oris_stream{oris::library::StreamAnimator(library->lib, ao), {}, {}};
    });
}
void oris_stream_free(oris_stream* stream) { delete stream; }

oris_status oris_stream_push_phone(oris_stream* stream, double start_s, double end_s, const char* phone) {
    return guard([&] {
        need(stream, "stream");
        const std::string label(need(phone, "phone"));
        auto code = oris::speech::map_phone(label, oris::speech::PhoneSet::Arpabet);
        if (!code) code = oris::speech::map_phone(label, oris::speech::PhoneSet::Dectalk);
        if (!code) throw oris::InvalidInput("'" + label + "' is not a phone (ARPAbet or a DECtalk code)");
        if (end_s < 0)
            stream->animator.push_phone(start_s, *code);
        else
            stream->animator.push_phone(start_s, end_s, *code);
    });
}

oris_status oris_stream_push_emotion(oris_stream* stream, double t, const char* emotion, double weight) {
    return guard([&] {
        need(stream, "stream");
        stream->animator.push_emotion(t, emotion_or_throw(need(emotion, "emotion")), weight);
    });
}

oris_status oris_stream_advance(oris_stream* stream, double t) {
    return guard([&] { need(stream, "stream")->animator.advance_to(t); });
}

oris_status oris_stream_finish(oris_stream* stream, double end_s) {
    return guard([&] {
        need(stream, "stream");
        if (end_s < 0)
            stream->animator.finish();
        else
            stream->animator.finish(end_s);
    });
}

double oris_stream_final_until(const oris_stream* stream) {
    return stream ? stream->animator.final_until() : -std::numeric_limits<double>::infinity();
}

oris_status oris_stream_contractions(oris_stream* stream, double t, double* contractions) {
    return guard([&] {
        need(stream, "stream");
        need(contractions, "contractions");
        write_contractions(stream->animator.contractions(t), contractions);
    });
}

int oris_morph_count(const char* table) {
    const auto* t = table_of(table);
    return t ? static_cast<int>(t->names.size()) : -1;
}
const char* oris_morph_name(const char* table, int i) {
    const auto* t = table_of(table);
    if (!t || i < 0 || i >= static_cast<int>(t->names.size())) return nullptr;
    return t->names[static_cast<std::size_t>(i)].c_str();
}

oris_status oris_stream_weights(oris_stream* stream, double t, const char* table, double* weights, size_t capacity) {
    return guard([&] {
        need(stream, "stream");
        need(weights, "weights");
        const auto* tab = table_of(table);
        if (!tab) throw oris::InvalidInput(std::string("morph table '") + (table ? table : "(null)") + "': expected oculus or dectalk");
        if (capacity < tab->names.size())
            throw BadArgument("weights: capacity " + std::to_string(capacity) + " < " + std::to_string(tab->names.size()));
        stream->animator.morph_weights(t, *tab, stream->weights);
        for (std::size_t i = 0; i < stream->weights.size(); ++i) weights[i] = stream->weights[i];
    });
}

oris_status oris_stream_pose(oris_stream* stream, const oris_face* face, double t, double* vertices, size_t capacity) {
    return guard([&] {
        need(stream, "stream");
        need(face, "face");
        stream->animator.pose(t, face->deformer, stream->posed);
        write_vertices(stream->posed, vertices, capacity);
    });
}

oris_status oris_stream_channels(oris_stream* stream, double t, double* channels, size_t capacity) {
    return guard([&] {
        need(stream, "stream");
        need(channels, "channels");
        if (capacity < ORIS_CHANNEL_COUNT)
            throw BadArgument("channels: capacity " + std::to_string(capacity) + " < " + std::to_string(ORIS_CHANNEL_COUNT));
        const auto c = stream->animator.channels(t);
        for (std::size_t k = 0; k < c.face.size(); ++k) channels[k] = c.face[k];
        for (std::size_t k = 0; k < c.tongue.size(); ++k) channels[c.face.size() + k] = c.tongue[k];
    });
}
double oris_stream_channels_final_until(const oris_stream* stream) {
    return stream ? stream->animator.channels_final_until() : -std::numeric_limits<double>::infinity();
}

}  // extern "C"
