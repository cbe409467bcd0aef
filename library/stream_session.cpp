#include "library/stream_session.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/limits.h"
#include "rig/vocab/text.h"
#include "rig/vocab/utf8.h"

namespace oris::library {
namespace {

// The DECtalk codes standing for the Oculus visemes, in speech::kMetaVisemeNames order.
constexpr std::array<std::string_view, speech::kMetaVisemeCount> kOculusPhones = {
    "_", "p", "f", "th", "d", "k", "ch", "s", "n", "r", "aa", "eh", "ih", "ow", "uw"};

int oculus_index(std::string_view name) {
    if (name.rfind("viseme_", 0) == 0) name.remove_prefix(7);
    // oris export's target names for ih, oh, ou
    if (name == "I") name = "ih";
    if (name == "O") name = "oh";
    if (name == "U") name = "ou";
    for (int i = 0; i < speech::kMetaVisemeCount; ++i)
        if (speech::kMetaVisemeNames[static_cast<std::size_t>(i)] == name) return i;
    return -1;
}

double number(const nlohmann::json& j, const char* key, const std::string& at) {
    const auto it = j.find(key);
    if (it == j.end()) throw InvalidInput(at + ": no \"" + key + "\"");
    if (!it->is_number()) throw InvalidInput(at + ": \"" + key + "\" is not a number");
    const double v = it->get<double>();
    if (!std::isfinite(v)) throw InvalidInput(at + ": \"" + key + "\" is not finite");
    return v;
}

std::string string_field(const nlohmann::json& j, const char* key, const std::string& at) {
    const auto& v = j.at(key);
    if (!v.is_string()) throw InvalidInput(at + ": \"" + key + "\" is not a string");
    return v.get<std::string>();
}

}  // namespace

int oculus_phone(int meta_viseme) {
    ORIS_CHECK(meta_viseme >= 0 && meta_viseme < speech::kMetaVisemeCount, "oculus_phone: index");
    return viseme_index(kOculusPhones[static_cast<std::size_t>(meta_viseme)]);
}

StreamSession::StreamSession(VisemeLibrary lib, AnimateOptions options, StreamSessionOptions session)
    : animator_(std::move(lib), options), session_(std::move(session)), fps_(options.fps) {
    if (session_.look_ahead_s && !(*session_.look_ahead_s >= 0 && std::isfinite(*session_.look_ahead_s)))
        throw InvalidInput("look-ahead: expected a time >= 0 s");
}

void StreamSession::line(std::string_view text, int number_, const std::string& source, const Emit& emit) {
    const std::string at = source + ":" + std::to_string(number_);
    if (text.find_first_not_of(" \t\r") == std::string_view::npos) return;
    if (ended_) throw InvalidInput(at + ": an event after the end");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
        throw InvalidInput(at + ": not JSON (" + e.what() + ")");
    }
    if (!j.is_object()) throw InvalidInput(at + ": expected a JSON object");
    const double t = number(j, "t", at);
    if (t < 0) throw InvalidInput(at + ": \"t\" is negative");
    if (t < last_t_)
        throw InvalidInput(at + ": t = " + general(t, 9) + " s before the previous event's " +
                           general(last_t_, 9) + " s (events come in time order)");
    // An event that would make the animation longer than the frame limit is refused here, on its
    // own line, rather than when the frames are counted at the end.
    auto within_limit = [&](double until, const char* what) {
        check_limit(Limit::VideoFrames, until * fps_,
                    at + ": " + what + " = " + general(until, 9) + " s at " + fixed(fps_, 2) + " fps: frames");
    };
    within_limit(t, "t");
    const int kinds = static_cast<int>(j.contains("phone")) + static_cast<int>(j.contains("viseme")) +
                      static_cast<int>(j.contains("emotion")) + static_cast<int>(j.contains("weights"));
    const bool is_end = j.contains("end") && j["end"].is_boolean();
    if (kinds + static_cast<int>(is_end) != 1)
        throw InvalidInput(at + ": expected one of \"phone\", \"viseme\", \"emotion\", \"weights\" or \"end\": true");
    for (const auto& [key, value] : j.items())
        if (key != "t" && key != "phone" && key != "viseme" && key != "emotion" && key != "weight" &&
            key != "weights" && key != "end" && key != "duration")
            throw InvalidInput(at + ": unknown field \"" + show_bytes(key) + "\"");
    // a field of another kind of event would be ignored: refused rather than dropped
    const bool phone_like = j.contains("phone") || j.contains("viseme");
    if (j.contains("weight") && !j.contains("emotion"))
        throw InvalidInput(at + ": \"weight\" belongs to an \"emotion\" event (\"weights\" is a weight frame)");
    if (j.contains("duration") && !phone_like)
        throw InvalidInput(at + ": \"duration\" belongs to a \"phone\" or \"viseme\" event");
    if (j.contains("end") && !is_end && !phone_like)
        throw InvalidInput(at + ": \"end\" is true (the end of the input) or a phone's end time");
    if (phone_like && j.contains("end") && j.contains("duration"))
        throw InvalidInput(at + ": give a phone's \"end\" or its \"duration\", not both");
    try {
        if (is_end) {
            if (!j["end"].get<bool>()) throw InvalidInput("\"end\" must be true");
            animator_.finish(t);
            ended_ = true;
        } else if (j.contains("phone") || j.contains("viseme")) {
            int code;
            if (j.contains("phone")) {
                const auto label = string_field(j, "phone", at);
                auto c = speech::map_phone(label, session_.phone_set);
                if (!c) c = speech::map_phone(to_lower_ascii(label), speech::PhoneSet::Dectalk);
                if (!c) throw InvalidInput("\"" + show_bytes(label) + "\" is not a phone (ARPAbet or a DECtalk code)");
                code = *c;
            } else {
                const auto label = string_field(j, "viseme", at);
                const int m = oculus_index(label);
                code = m >= 0 ? oculus_phone(m) : viseme_index(to_lower_ascii(label));
                if (code < 0)
                    throw InvalidInput("\"" + show_bytes(label) + "\" is not an Oculus viseme (viseme_PP, ...) or a DECtalk code");
            }
            std::optional<double> end;
            if (j.contains("end")) end = number(j, "end", at);
            if (j.contains("duration")) {
                const double d = number(j, "duration", at);
                if (d < 0) throw InvalidInput("\"duration\" is negative");
                end = t + d;
            }
            if (end) {
                within_limit(*end, "the phone's end");
                animator_.push_phone(t, *end, code);
            } else {
                animator_.push_phone(t, code);
            }
        } else if (j.contains("emotion")) {
            const auto name = string_field(j, "emotion", at);
            const int e = emotion_index(to_lower_ascii(name));
            if (e < 0)
                throw InvalidInput("\"" + show_bytes(name) + "\" is not an emotion (sadness, fear, contempt, surprise, happiness, anger)");
            const double w = j.contains("weight") ? number(j, "weight", at) : 1.0;
            animator_.push_emotion(t, e, w);
        } else {
            const auto& w = j["weights"];
            if (!w.is_object()) throw InvalidInput("\"weights\" is not an object of name: weight");
            std::vector<double> values(session_.names.names.size(), 0.0);
            for (const auto& [name, value] : w.items()) {
                const int i = session_.names.find(name);
                if (i < 0)
                    throw InvalidInput("weights: \"" + show_bytes(name) + "\" is not a name of table " + session_.names.id);
                if (!value.is_number()) throw InvalidInput("weights: \"" + show_bytes(name) + "\" is not a number");
                values[static_cast<std::size_t>(i)] = value.get<double>();
            }
            animator_.push_weights(t, session_.names, values);
        }
        animator_.advance_to(t);
    } catch (const InvalidInput& e) {
        throw InvalidInput(at + ": " + e.what());
    }
    last_t_ = t;
    ++summary_.events;
    if (ended_) {
        end(emit);
        return;
    }
    double until = animator_.final_until();
    if (session_.look_ahead_s) until = std::max(until, animator_.horizon() - *session_.look_ahead_s);
    emit_ready(until, emit);
}

void StreamSession::end(const Emit& emit) {
    if (!animator_.finished()) animator_.finish(last_t_);
    ended_ = true;
    const double end = std::max(animator_.timeline().end_s(), last_t_);
    const auto n = static_cast<long long>(frame_times(end, fps_).size());
    summary_.end_s = end;
    if (next_frame_ < n) emit_ready(static_cast<double>(n - 1) / fps_, emit);
    for (const auto& [t, written] : provisional_) {
        animator_.morph_weights(t, session_.names, weights_);
        for (std::size_t i = 0; i < written.size(); ++i)
            summary_.max_provisional_error =
                std::max(summary_.max_provisional_error, std::abs(weights_[i] - written[i]));
    }
    provisional_.clear();
}

void StreamSession::emit_ready(double until, const Emit& emit) {
    for (;;) {
        const double t = static_cast<double>(next_frame_) / fps_;
        if (t > until) break;
        emit(frame_line(t));
        if (t > animator_.final_until()) {
            provisional_.emplace_back(t, weights_);
            ++summary_.provisional_frames;
        }
        const double latency = std::max(0.0, animator_.horizon() - t);
        latency_sum_ += latency;
        ++summary_.frames;
        summary_.max_latency_s = std::max(summary_.max_latency_s, latency);
        summary_.mean_latency_s = latency_sum_ / static_cast<double>(summary_.frames);
        ++next_frame_;
    }
}

std::string StreamSession::frame_line(double t) {
    animator_.morph_weights(t, session_.names, weights_);
    std::string s = "{\"t\":" + general(t, 10) + ",\"weights\":{";
    for (std::size_t i = 0; i < weights_.size(); ++i) {
        if (i) s += ',';
        s += '"' + session_.names.names[i] + "\":" + general(weights_[i], 6);
    }
    s += '}';
    if (session_.channels) {  // the channels that are not muscles, named as oris export's targets
        const auto c = animator_.channels(t);
        s += ",\"channels\":{";
        auto add = [&s](std::string_view name, double value, bool first) {
            if (!first) s += ',';
            s += '"';
            s += name;
            s += "\":";
            s += general(value, 6);
        };
        for (std::size_t k = 0; k < c.face.size(); ++k) add(rig::kEyeActuatorNames[k], c.face[k], k == 0);
        for (std::size_t k = 0; k < c.tongue.size(); ++k) add(rig::kTongueActuatorNames[k], c.tongue[k], false);
        s += '}';
    }
    if (session_.contractions) {
        const auto a = animator_.contractions(t);
        s += ",\"contractions\":{";
        for (int p = 0; p < kActuatorCount; ++p) {
            if (p) s += ',';
            s += '"' + std::string(kActuatorNames[static_cast<std::size_t>(p)]) + "\":" + general(a[p], 6);
        }
        s += '}';
    }
    s += '}';
    return s;
}

}  // namespace oris::library
