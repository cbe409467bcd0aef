// Forced alignment with pocketsphinx 5prealpha (see align.h). The decoder's "words" are single
// phones: a dictionary maps one token per phone of each word's pronunciation ("w3_1_0": word 3,
// pronunciation 1, phone 0) to that ARPAbet phone, so the segments say which word and which
// pronunciation each phone belongs to. The text becomes a JSGF grammar: the words in order, each
// a choice of its pronunciations, with optional sil between words.

#include "speech/align.h"

#include <pocketsphinx.h>
#include <sphinxbase/err.h>
#include <sphinxbase/jsgf.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/format.h"
#include "rig/vocab/text.h"
#include "speech/audio.h"
#include "speech/formats/formats.h"
#include "speech/synth.h"
#include "speech/phone_table.h"


namespace oris::speech {
namespace {

namespace fs = std::filesystem;


// Stress, syllable and boundary marks in espeak phoneme strings and event names; "_" is a pause.
bool is_espeak_mark(char c) {
    return c == '\'' || c == ',' || c == '%' || c == '=' || c == ';' || c == ' ' || c == '|' ||
           c == '_' || c == '!' || c == '\n' || c == '\t';
}

// Peak below this (of 32767) is silence: -54 dBFS, below any recording's noise floor with speech.
constexpr int kSilentPeak = 64;
// Samples in one 10 ms frame at 16 kHz.
constexpr std::size_t kFrameSamples = kAlignSampleRate / 100;
// Shortest audio worth aligning: 10 frames.
constexpr std::size_t kMinSamples = kAlignSampleRate / 10;

// A new empty file of our own in the temporary folder (created exclusively, so nothing another
// user placed there, such as a link, is ever written through).
fs::path temp_path(const std::string& suffix) {
    std::string name = (fs::temp_directory_path() / ("oris-align-XXXXXX" + suffix)).string();
    const int fd = mkstemps(name.data(), static_cast<int>(suffix.size()));
    if (fd < 0) throw IoError(name + ": cannot create a temporary file: " + std::strerror(errno));
    ::close(fd);
    return name;
}

struct Decoder {
    cmd_ln_t* config = nullptr;
    ps_decoder_t* ps = nullptr;
    Decoder() = default;
    Decoder(Decoder&& o) noexcept : config(o.config), ps(o.ps) {
        o.config = nullptr;
        o.ps = nullptr;
    }
    Decoder& operator=(Decoder&&) = delete;
    ~Decoder() {
        if (ps) ps_free(ps);
        if (config) cmd_ln_free_r(config);
    }
};

// Beams (pocketsphinx's probability ratios): forced alignment searches a linear grammar, so a
// wide beam costs little and avoids pruning the right path in slow or noisy stretches.
constexpr const char* kAlignBeam = "1e-100";
constexpr const char* kAlignWordBeam = "1e-80";
// pocketsphinx's documented beams for allphone phone recognition.
constexpr const char* kPhoneLoopBeam = "1e-20";
constexpr const char* kPhoneLoopWeight = "2.0";

Decoder make_decoder(const AlignOptions& options,
                     const fs::path& dict,
                     const char* beam,
                     const char* word_beam,
                     const char* lm_weight) {
    Decoder dec;
    dec.config = cmd_ln_init(nullptr, ps_args(), TRUE,
                             "-hmm", options.model_dir.c_str(),
                             "-dict", dict.c_str(),
                             "-fsgusefiller", "no",
                             "-bestpath", "no",
                             "-beam", beam,
                             "-wbeam", word_beam,
                             "-pbeam", beam,
                             "-lw", lm_weight,
                             "-remove_silence", "no",
                             "-logfn", "/dev/null",
                             nullptr);
    if (!dec.config) throw IoError("pocketsphinx: bad configuration");
    dec.ps = ps_init(dec.config);
    if (!dec.ps)
        throw IoError(options.model_dir.string() +
                      ": cannot load the pocketsphinx model (is pocketsphinx-en-us installed?)");
    return dec;
}

struct Decoded {
    std::vector<TimedLabel> segments;  // lowercase phones / "sil"
    double score_ln = 0;               // best path log-likelihood, natural log
    bool ok = false;
};

Decoded decode(Decoder& d, const char* search, const std::vector<std::int16_t>& samples) {
    Decoded out;
    if (ps_set_search(d.ps, search) < 0) return out;
    if (ps_start_utt(d.ps) < 0) return out;
    ps_process_raw(d.ps, samples.data(), samples.size(), FALSE, TRUE);
    ps_end_utt(d.ps);
    int32 score = 0;
    if (!ps_get_hyp(d.ps, &score)) return out;
    logmath_t* lmath = ps_get_logmath(d.ps);
    // the best path score: acoustic plus the (small, for a linear grammar) transition scores;
    // ps_seg_prob gives no acoustic scores for FSG searches in 5prealpha
    out.score_ln = logmath_log_to_ln(lmath, score);
    for (ps_seg_t* seg = ps_seg_iter(d.ps); seg; seg = ps_seg_next(seg)) {
        int sf = 0, ef = 0;
        ps_seg_frames(seg, &sf, &ef);
        const char* word = ps_seg_word(seg);
        if (!word || ef < sf) continue;
        std::string w = to_lower_ascii(word);
        if (w == "(null)") continue;  // the grammar's null transitions
        if (w == "<sil>" || w == "<s>" || w == "</s>" || w == "[noise]" || w.empty() ||
            w.front() == '+')
            w = "sil";
        out.segments.push_back({sf / kAlignFrameRate, (ef + 1) / kAlignFrameRate, w});
    }
    out.ok = !out.segments.empty();
    return out;
}

// The samples plus kAlignDitherRms of Gaussian dither from a fixed seed (the same input always
// gives the same alignment), clamped to 16 bits.
std::vector<std::int16_t> dithered(const std::vector<std::int16_t>& samples) {
    std::mt19937 rng(20240531u);
    std::normal_distribution<double> noise(0.0, kAlignDitherRms);
    std::vector<std::int16_t> out(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i)
        out[i] = static_cast<std::int16_t>(
            std::clamp(std::lround(samples[i] + noise(rng)), -32768L, 32767L));
    return out;
}

// ps_set_jsgf_string() as pocketsphinx 5prealpha (Debian 12) has it, less its leak: it never
// frees the parsed grammar (LeakSanitizer: about 10 kB a call; fixed upstream since). The
// grammar's public rule becomes the FSG search `name`, weighted by the decoder's -lw.
int set_grammar(ps_decoder_t* ps, const char* name, const std::string& jsgf_text) {
    jsgf_t* jsgf = jsgf_parse_string(jsgf_text.c_str(), nullptr);
    if (!jsgf) return -1;
    int result = -1;
    if (jsgf_rule_t* rule = jsgf_get_public_rule(jsgf)) {
        fsg_model_t* fsg =
            jsgf_build_fsg(jsgf, rule, ps_get_logmath(ps), cmd_ln_float32_r(ps_get_config(ps), "-lw"));
        if (fsg) {
            result = ps_set_fsg(ps, name, fsg);
            fsg_model_free(fsg);
        }
    }
    jsgf_grammar_free(jsgf);
    return result;
}

// pocketsphinx 5prealpha (Debian 12) leaks the allphone search's last phone segment list: the
// search's free function never releases it (LeakSanitizer: 20 bytes and a list node per phone
// of every `oris align` without --text; fixed upstream since). Each backtrace frees the list
// before building the next one, so an empty utterance (no frames, hence no segments) leaves
// nothing behind for ps_free() to miss.
void free_allphone_segments(Decoder& d) {
    if (ps_start_utt(d.ps) < 0) return;
    ps_end_utt(d.ps);
}

}  // namespace

std::vector<std::string> espeak_to_arpabet(std::string_view phonemes) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < phonemes.size()) {
        if (is_espeak_mark(phonemes[i])) {
            ++i;
            continue;
        }
        const EspeakName* best = nullptr;
        for (const auto& e : kEspeakNames)
            if (!e.arpabet.empty() && phonemes.substr(i, e.name.size()) == e.name &&
                (!best || e.name.size() > best->name.size()))
                best = &e;
        // a lone ':' lengthens the previous phoneme ("_:" pause, "3:" when written apart)
        if (!best && phonemes[i] == ':') {
            ++i;
            continue;
        }
        if (!best)
            throw InvalidInput("espeak-ng phonemes \"" + std::string(phonemes) + "\": '" +
                               std::string(1, phonemes[i]) + "' (at " + std::to_string(i) +
                               ") is not an en-us phoneme oris knows");
        std::istringstream arpa{std::string(best->arpabet)};
        for (std::string p; arpa >> p;) out.push_back(p);
        i += best->name.size();
    }
    return out;
}

std::vector<std::int16_t> read_audio_16k(const fs::path& path) {
    return decode_audio(path, {.sample_rate = kAlignSampleRate, .channels = 1}).int16;
}

std::vector<std::string> text_words(const std::string& text) {
    std::vector<std::string> words;
    std::string cur;
    auto flush = [&] {
        while (!cur.empty() && cur.back() == '\'') cur.pop_back();
        while (!cur.empty() && cur.front() == '\'') cur.erase(cur.begin());
        if (!cur.empty()) words.push_back(cur);
        cur.clear();
    };
    for (unsigned char c : text) {
        if (std::isalnum(c) || c == '\'' || c >= 0x80)
            cur += static_cast<char>(std::tolower(c));
        else
            flush();
    }
    flush();
    return words;
}

Alignment align_samples(const std::vector<std::int16_t>& samples,
                        const std::optional<std::string>& text,
                        const AlignOptions& options) {
    if (samples.size() < kMinSamples)
        throw InvalidInput("audio: " + std::to_string(samples.size()) +
                           " samples at 16 kHz; expected at least 0.1 s of speech");
    int peak = 0;
    for (auto s : samples) peak = std::max(peak, std::abs(static_cast<int>(s)));
    if (peak < kSilentPeak) throw InvalidInput("audio: silent (peak " + std::to_string(peak) +
                                               " of 32767): there is no speech to align");

    // the expected words, each with its pronunciations (the dictionary's first one first)
    std::vector<std::string> words;
    std::vector<std::vector<std::vector<std::string>>> prons;
    Alignment out;
    if (text) {
        words = text_words(*text);
        if (words.empty()) throw InvalidInput("--text: no words to align");
        const auto dict = PronouncingDictionary::read(options.dictionary);
        std::string missing;
        for (const auto& w : words) {
            auto p = dict.pronunciations(w, Stress::Drop);
            if (!options.alternate_pronunciations && p.size() > 1) p.resize(1);
            if (p.empty() && options.letter_to_sound) {
                auto guess = options.letter_to_sound(w);
                for (const auto& ph : guess)
                    if (std::find(kArpabetPhones.begin(), kArpabetPhones.end(), ph) == kArpabetPhones.end())
                        throw InvalidInput("--g2p: \"" + w + "\": letter-to-sound gave '" + ph +
                                           "', not an ARPAbet phone");
                if (!guess.empty()) {
                    p.push_back(std::move(guess));
                    if (std::find(out.letter_to_sound_words.begin(),
                                  out.letter_to_sound_words.end(),
                                  w) == out.letter_to_sound_words.end())
                        out.letter_to_sound_words.push_back(w);
                }
            }
            if (p.empty()) missing += (missing.empty() ? "" : ", ") + w;
            prons.push_back(std::move(p));
        }
        if (!missing.empty())
            throw InvalidInput("--text: not in the pronouncing dictionary " +
                               options.dictionary.string() + ": " + missing +
                               (options.letter_to_sound
                                    ? " (and letter-to-sound gave no pronunciation)"
                                    : " (add them to a --dictionary, or use --g2p)"));
    }

    err_set_logfp(nullptr);  // pocketsphinx logs to stderr otherwise; libraries do not print
    // decoder dictionary: each phone of each pronunciation of each word is its own token
    struct Token {
        std::size_t word, pron;
        std::string phone;
    };
    std::vector<Token> tokens;
    auto token_name = [](std::size_t w, std::size_t v, std::size_t k) {
        char b[64];
        std::snprintf(b, sizeof b, "w%zu_%zu_%zu", w, v, k);
        return std::string(b);
    };
    const TemporaryFile dict_file(temp_path(".dict"), ".dict");  // removed on return and on Ctrl-C
    {
        std::ofstream d(dict_file.path());
        auto upper = [](std::string p) {
            for (auto& c : p) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
            return p;
        };
        if (!text)
            for (const auto p : kArpabetPhones) d << p << ' ' << upper(std::string(p)) << '\n';
        for (std::size_t w = 0; w < prons.size(); ++w)
            for (std::size_t v = 0; v < prons[w].size(); ++v)
                for (std::size_t k = 0; k < prons[w][v].size(); ++k) {
                    d << token_name(w, v, k) << ' ' << upper(prons[w][v][k]) << '\n';
                    tokens.push_back({w, v, prons[w][v][k]});
                }
        d << "sil SIL\n";
        if (!d) throw IoError(dict_file.path().string() + ": cannot write the phone dictionary");
    }
    out.audio_s = static_cast<double>(samples.size()) / kAlignSampleRate;
    const auto audio = dithered(samples);
    if (!text) {
        Decoder free_dec = make_decoder(options, dict_file.path(), kPhoneLoopBeam, kPhoneLoopBeam,
                                        kPhoneLoopWeight);
        if (ps_set_allphone_file(free_dec.ps, "allphone", options.phone_lm.c_str()) < 0)
            throw IoError(options.phone_lm.string() + ": cannot load the phone language model");
        out.recognised = true;
        out.phones = decode(free_dec, "allphone", audio).segments;
        free_allphone_segments(free_dec);
        return out;
    }

    std::ostringstream g;
    const char* opt_sil = options.optional_silences ? " [ sil ]" : "";
    g << "#JSGF V1.0;\ngrammar align;\npublic <utt> = [ sil ]";
    for (std::size_t w = 0; w < words.size(); ++w) {
        if (w > 0) g << opt_sil;
        g << " (";
        for (std::size_t v = 0; v < prons[w].size(); ++v) {
            g << (v ? " |" : "");
            for (std::size_t k = 0; k < prons[w][v].size(); ++k) g << ' ' << token_name(w, v, k);
        }
        g << " )";
    }
    g << " [ sil ];\n";
    Decoder dec = make_decoder(options, dict_file.path(), kAlignBeam, kAlignWordBeam, "6.5");
    if (set_grammar(dec.ps, "align", g.str()) < 0)
        throw IoError("pocketsphinx: cannot build the phone grammar for --text");
    const Decoded forced = decode(dec, "align", audio);
    if (!forced.ok) {
        // the grammar cannot be matched at all: a low-confidence, evenly spaced alignment of
        // the first pronunciations
        out.low_confidence = true;
        out.short_phone_share = 1;
        std::size_t n = 0;
        for (const auto& p : prons) n += p.front().size();
        const double step = out.audio_s / static_cast<double>(n);
        double t = 0;
        for (std::size_t i = 0; i < words.size(); ++i) {
            const double w0 = t;
            for (const auto& p : prons[i].front()) {
                out.phones.push_back({t, t + step, p});
                t += step;
            }
            out.words.push_back({w0, t, words[i]});
        }
        return out;
    }
    // segments: "sil" or a token naming its word; phones take the token's phone
    std::vector<std::optional<std::size_t>> word_of;
    for (const auto& seg : forced.segments) {
        if (seg.label == "sil") {
            out.phones.push_back(seg);
            word_of.emplace_back();
            continue;
        }
        std::size_t w = 0, v = 0, k = 0;
        if (std::sscanf(seg.label.c_str(), "w%zu_%zu_%zu", &w, &v, &k) != 3 ||
            w >= prons.size() || v >= prons[w].size() || k >= prons[w][v].size())
            throw IoError("pocketsphinx: unexpected segment \"" + seg.label + "\"");
        out.phones.push_back({seg.start_s, seg.end_s, prons[w][v][k]});
        word_of.emplace_back(w);
    }
    for (std::size_t w = 0; w < words.size(); ++w) {
        double start = -1, end = -1;
        for (std::size_t i = 0; i < out.phones.size(); ++i)
            if (word_of[i] == w) {
                if (start < 0) start = out.phones[i].start_s;
                end = out.phones[i].end_s;
            }
        if (start >= 0) out.words.push_back({start, end, words[w]});
    }
    std::size_t speech = 0, short_phones = 0;
    for (const auto& p : out.phones) {
        if (p.label == "sil") continue;
        ++speech;
        if (p.end_s - p.start_s < kShortPhoneS) ++short_phones;
    }
    out.short_phone_share = speech ? static_cast<double>(short_phones) / speech : 1.0;
    // speech the decoder called silence: frames within kLoudFrameDb of the loud end (95th
    // percentile) of the audio's frame energies that lie inside "sil" segments
    std::vector<double> db;
    for (std::size_t f = 0; (f + 1) * kFrameSamples <= samples.size(); ++f) {
        double e = 0;
        for (std::size_t i = f * kFrameSamples; i < (f + 1) * kFrameSamples; ++i)
            e += static_cast<double>(samples[i]) * samples[i];
        db.push_back(10 * std::log10(e / kFrameSamples + 1));
    }
    if (!db.empty()) {
        auto sorted = db;
        std::sort(sorted.begin(), sorted.end());
        const double loud = sorted[sorted.size() * 95 / 100] - kLoudFrameDb;
        std::vector<bool> in_sil(db.size(), false);
        for (const auto& p : out.phones)
            if (p.label == "sil")
                for (auto f = static_cast<std::size_t>(std::lround(p.start_s * kAlignFrameRate));
                     f < std::min(db.size(),
                                  static_cast<std::size_t>(std::lround(p.end_s * kAlignFrameRate)));
                     ++f)
                    in_sil[f] = true;
        std::size_t n_loud = 0, n_silenced = 0;
        for (std::size_t f = 0; f < db.size(); ++f)
            if (db[f] > loud) {
                ++n_loud;
                if (in_sil[f]) ++n_silenced;
            }
        out.silenced_speech_share = n_loud ? static_cast<double>(n_silenced) / n_loud : 0.0;
    }
    out.low_confidence =
        out.short_phone_share + out.silenced_speech_share > kLowConfidenceScore;
    return out;
}

Alignment align_audio(const fs::path& audio,
                      const std::optional<std::string>& text,
                      const AlignOptions& options) {
    const auto samples = read_audio_16k(audio);
    try {
        return align_samples(samples, text, options);
    } catch (const InvalidInput& e) {
        throw InvalidInput(audio.string() + ": " + e.what());
    }
}

std::function<std::vector<std::string>(const std::string& word)> espeak_letter_to_sound() {
    return [](const std::string& word) {
        try {
            return espeak_to_arpabet(espeak_phonemes(word));
        } catch (const InvalidInput& e) {
            throw InvalidInput("--g2p: \"" + word + "\": " + e.what());
        }
    };
}

PhonemeTimeline alignment_timeline(const Alignment& a) {
    PhonemeTimeline t;
    double prev = 0;
    for (const auto& p : a.phones) {
        if (p.start_s > prev) t.phones.push_back({prev, p.start_s, 0, "sil"});
        const double start = std::max(prev, p.start_s);
        if (p.end_s <= start) continue;
        const auto code = map_phone(p.label, PhoneSet::Arpabet);
        t.phones.push_back({start, p.end_s, code.value_or(0), p.label});
        prev = p.end_s;
    }
    if (a.audio_s > prev) t.phones.push_back({prev, a.audio_s, 0, "sil"});
    return t;
}

void write_alignment(const fs::path& path, const Alignment& a) {
    const bool lab = path.extension() == ".lab";
    if (!lab && path.extension() != ".tsv")
        throw InvalidInput(path.string() + ": expected a .lab (HTK) or .tsv transcript name");
    write_file_atomically(path, [&](std::ostream& out) {
        if (lab) {
            out << formats::write_htk_lab(a.phones);
            return;
        }
        out << "# start_s end_s phone (ARPAbet)\n";
        for (const auto& p : a.phones)
            out << general(p.start_s) << '\t' << general(p.end_s) << '\t' << p.label << '\n';
    });
}

std::string_view alignment_mode(const Alignment& a) {
    return a.recognised ? "phone-recognition" : "forced-alignment";
}

}  // namespace oris::speech
