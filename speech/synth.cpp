// libespeak-ng synthesis with word and phoneme events (see speech_synth.h).

#include "speech/synth.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "speech/phonemes.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"

namespace oris::speech {
namespace {

struct Collector {
    std::vector<std::int16_t>* samples;
    std::vector<espeak_EVENT> events;
};

int on_synth(short* wav, int count, espeak_EVENT* events) {
    if (!events) return 0;
    auto* c = static_cast<Collector*>(events->user_data);
    if (!c) return 0;
    if (wav && count > 0) c->samples->insert(c->samples->end(), wav, wav + count);
    for (auto* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e)
        if (e->type == espeakEVENT_WORD || e->type == espeakEVENT_PHONEME) c->events.push_back(*e);
    return 0;  // continue
}

// Byte offset of the (1-based) `chars`-th UTF-8 character of `s`.
std::size_t utf8_offset(const std::string& s, int chars) {
    std::size_t i = 0;
    for (int n = 1; i < s.size() && n < chars; ++n) {
        ++i;
        while (i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) ++i;
    }
    return i;
}

std::string utf8_substr(const std::string& s, int first_char, int length_chars) {
    const auto a = utf8_offset(s, first_char);
    const auto b = utf8_offset(s, first_char + length_chars);
    return s.substr(a, b > a ? b - a : 0);
}

// libespeak-ng is a process-wide singleton, and 1.51 hangs in espeak_Initialize when it is called
// again after espeak_Terminate: it is initialised once, on first use, and terminated at exit.
// Bit 0 of the options: phoneme events with espeak (not IPA) names. Returns the sample rate.
int espeak_session() {
    static const int rate = [] {
        const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 200, nullptr, 0x0001);
        if (r > 0) std::atexit([] { espeak_Terminate(); });
        return r;
    }();
    if (rate <= 0) throw IoError("espeak-ng: cannot initialise (is espeak-ng-data installed?)");
    return rate;
}

}  // namespace

Synthesis synthesise(const std::string& text, const SpeechOptions& options) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        throw InvalidInput("say: the text is empty");
    if (options.rate_wpm < espeakRATE_MINIMUM || options.rate_wpm > espeakRATE_MAXIMUM)
        throw InvalidInput("--rate " + std::to_string(options.rate_wpm) + ": expected " +
                           std::to_string(espeakRATE_MINIMUM) + " to " +
                           std::to_string(espeakRATE_MAXIMUM) + " words per minute");
    const int rate = espeak_session();
    if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK)
        throw InvalidInput("--voice \"" + options.voice +
                           "\": espeak-ng has no such voice (list them: espeak-ng --voices)");
    espeak_SetParameter(espeakRATE, options.rate_wpm, 0);
    espeak_SetSynthCallback(on_synth);

    Synthesis out;
    out.sample_rate = rate;
    Collector c{&out.samples, {}};
    const auto err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                  espeakCHARS_UTF8, nullptr, &c);
    if (err != EE_OK) throw IoError("espeak-ng: synthesis failed (error " +
                                    std::to_string(static_cast<int>(err)) + ")");
    espeak_Synchronize();

    const double end = out.duration_s();
    auto at = [&](const espeak_EVENT& e) {
        return std::clamp(e.audio_position / 1000.0, 0.0, end);
    };
    for (const auto& e : c.events) {
        if (e.type == espeakEVENT_WORD) {
            out.words.push_back({at(e), utf8_substr(text, e.text_position, e.length), {}});
        } else {
            std::string name(e.id.string, strnlen(e.id.string, sizeof e.id.string));
            if (name.empty()) continue;
            out.phones.push_back({at(e), name});
            if (!out.words.empty() && name.front() != '_' &&  // _ _: _! are pauses and marks
                out.phones.back().start_s >= out.words.back().start_s)
                out.words.back().phones.push_back(out.phones.size() - 1);
        }
    }
    // events come in time order; keep them monotone against rounding to milliseconds
    for (std::size_t i = 1; i < out.phones.size(); ++i)
        out.phones[i].start_s = std::max(out.phones[i].start_s, out.phones[i - 1].start_s);
    return out;
}

std::string espeak_phonemes(const std::string& text, const std::string& voice) {
    espeak_session();
    if (espeak_SetVoiceByName(voice.c_str()) != EE_OK)
        throw InvalidInput("--voice \"" + voice +
                           "\": espeak-ng has no such voice (list them: espeak-ng --voices)");
    std::string out;
    const void* rest = text.c_str();
    // phonememode 0: espeak's ASCII mnemonics; one call per clause until the text is used up
    while (rest) {
        const char* clause = espeak_TextToPhonemes(&rest, espeakCHARS_UTF8, 0);
        if (!clause) break;  // a decoding error: espeak leaves `rest` where it was
        if (!*clause) continue;
        if (!out.empty()) out += ' ';
        out.append(clause);
    }
    return out;
}

PhonemeTimeline synthesis_timeline(const Synthesis& s) {
    PhonemeTimeline t;
    const double end = s.duration_s();
    auto push = [&](double a, double b, int code, const std::string& label) {
        if (b <= a) return;
        if (!t.phones.empty() && t.phones.back().code == 0 && code == 0) {
            t.phones.back().end_s = b;  // merge pauses
            return;
        }
        t.phones.push_back({a, b, code, label});
    };
    double prev = 0;
    for (std::size_t i = 0; i < s.phones.size(); ++i) {
        const double a = s.phones[i].start_s;
        const double b = i + 1 < s.phones.size() ? s.phones[i + 1].start_s : end;
        push(prev, a, 0, "_");  // leading silence before the first event
        const auto code = map_phone(s.phones[i].name, PhoneSet::Espeak);
        push(a, b, code.value_or(0), s.phones[i].name);
        prev = std::max(prev, b);
    }
    push(prev, end, 0, "_");
    return t;
}

void write_wav(const std::filesystem::path& path,
               const std::vector<std::int16_t>& samples,
               int sample_rate) {
    auto u32 = [](std::ostream& o, std::uint32_t v) {
        const char b[4] = {char(v & 0xff), char(v >> 8 & 0xff), char(v >> 16 & 0xff),
                           char(v >> 24 & 0xff)};
        o.write(b, 4);
    };
    auto u16 = [](std::ostream& o, std::uint16_t v) {
        const char b[2] = {char(v & 0xff), char(v >> 8 & 0xff)};
        o.write(b, 2);
    };
    const auto data_bytes = static_cast<std::uint32_t>(samples.size() * 2);
    write_file_atomically(
        path,
        [&](std::ostream& o) {
            o.write("RIFF", 4);
            u32(o, 36 + data_bytes);
            o.write("WAVEfmt ", 8);
            u32(o, 16);
            u16(o, 1);  // PCM
            u16(o, 1);  // mono
            u32(o, static_cast<std::uint32_t>(sample_rate));
            u32(o, static_cast<std::uint32_t>(sample_rate) * 2);
            u16(o, 2);
            u16(o, 16);
            o.write("data", 4);
            u32(o, data_bytes);
            for (auto v : samples) u16(o, static_cast<std::uint16_t>(v));
        },
        true);
}

}  // namespace oris::speech
