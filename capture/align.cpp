// Forced alignment with pocketsphinx 5prealpha (see align.h). The decoder's "words" are the
// phones themselves (a dictionary mapping each ARPAbet phone to itself), and the text becomes a
// linear JSGF grammar of its phones with optional sil between words.

#include "capture/align.h"

#include <pocketsphinx.h>
#include <sphinxbase/err.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "rig/vocab/errors.h"


namespace oris::capture {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPhones[] = {"aa", "ae", "ah", "ao", "aw", "ay", "b",  "ch", "d",  "dh",
                                   "eh", "er", "ey", "f",  "g",  "hh", "ih", "iy", "jh", "k",
                                   "l",  "m",  "n",  "ng", "ow", "oy", "p",  "r",  "s",  "sh",
                                   "t",  "th", "uh", "uw", "v",  "w",  "y",  "z",  "zh"};

// Peak below this (of 32767) is silence: -54 dBFS, below any recording's noise floor with speech.
constexpr int kSilentPeak = 64;
// Shortest audio worth aligning: 10 frames.
constexpr std::size_t kMinSamples = kAlignSampleRate / 10;

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

fs::path temp_path(const std::string& suffix) {
    static std::mt19937_64 rng{std::random_device{}()};
    return fs::temp_directory_path() /
           ("oris-align-" + std::to_string(rng() % 1000000000ULL) + suffix);
}

struct TempFile {
    fs::path path;
    ~TempFile() {
        std::error_code ignored;
        fs::remove(path, ignored);
    }
};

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
        std::string w = word;
        std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) {
            return static_cast<char>(std::tolower(c));
        });
        if (w == "(null)") continue;  // the grammar's null transitions
        if (w == "<sil>" || w == "<s>" || w == "</s>" || w == "[noise]" || w.empty() ||
            w.front() == '+')
            w = "sil";
        out.segments.push_back({sf / kAlignFrameRate, (ef + 1) / kAlignFrameRate, w});
    }
    out.ok = !out.segments.empty();
    return out;
}

}  // namespace

std::vector<std::int16_t> read_audio_16k(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw IoError(path.string() + ": no such audio file");
    TempFile err{temp_path(".err")};
    // headerless .raw is pocketsphinx's convention: 16 kHz mono 16-bit little-endian
    const std::string raw = path.extension() == ".raw" ? "-f s16le -ar 16000 -ac 1 " : "";
    const std::string cmd = "ffmpeg -nostdin -v error " + raw + "-i " + shell_quote(path.string()) +
                            " -vn -ac 1 -ar " + std::to_string(kAlignSampleRate) +
                            " -f s16le -acodec pcm_s16le - 2>" + shell_quote(err.path.string());
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) throw IoError(path.string() + ": cannot run ffmpeg to decode the audio");
    std::vector<std::int16_t> samples;
    std::int16_t buf[8192];
    std::size_t n = 0;
    while ((n = std::fread(buf, sizeof buf[0], std::size(buf), pipe)) > 0)
        samples.insert(samples.end(), buf, buf + n);
    const int status = pclose(pipe);
    if (status != 0 || samples.empty()) {
        std::ifstream in(err.path);
        std::string line;
        std::getline(in, line);
        throw InvalidInput(path.string() + ": not an audio file FFmpeg can decode" +
                           (line.empty() ? std::string(" (no audio stream)") : ": " + line));
    }
    return samples;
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

    // the expected phones
    std::vector<std::string> words;
    std::vector<std::vector<std::string>> word_phones;
    if (text) {
        words = text_words(*text);
        if (words.empty()) throw InvalidInput("--text: no words to align");
        const auto dict = PronouncingDictionary::load(options.dictionary);
        std::string missing;
        for (const auto& w : words) {
            auto p = dict.phones(w);
            if (!p || p->empty()) {
                missing += (missing.empty() ? "" : ", ") + w;
                word_phones.emplace_back();
            } else {
                word_phones.push_back(*p);
            }
        }
        if (!missing.empty())
            throw InvalidInput("--text: not in the pronouncing dictionary " +
                               options.dictionary.string() + ": " + missing);
    }

    err_set_logfp(nullptr);  // pocketsphinx logs to stderr otherwise; libraries do not print
    TempFile dict_file{temp_path(".dict")};
    {
        std::ofstream d(dict_file.path);
        for (auto p : kPhones) {
            std::string up = p;
            for (auto& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
            d << p << ' ' << up << '\n';
        }
        d << "sil SIL\n";
        if (!d) throw IoError(dict_file.path.string() + ": cannot write the phone dictionary");
    }
    Alignment out;
    out.audio_s = static_cast<double>(samples.size()) / kAlignSampleRate;
    if (!text) {
        Decoder free_dec = make_decoder(options, dict_file.path, kPhoneLoopBeam, kPhoneLoopBeam,
                                        kPhoneLoopWeight);
        if (ps_set_allphone_file(free_dec.ps, "allphone", options.phone_lm.c_str()) < 0)
            throw IoError(options.phone_lm.string() + ": cannot load the phone language model");
        out.recognised = true;
        out.phones = decode(free_dec, "allphone", samples).segments;
        return out;
    }

    std::ostringstream g;
    const char* opt_sil = options.optional_silences ? " [ sil ]" : "";
    g << "#JSGF V1.0;\ngrammar align;\npublic <utt> = [ sil ]";
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i > 0) g << opt_sil;
        for (const auto& p : word_phones[i]) g << ' ' << p;
    }
    g << " [ sil ];\n";
    Decoder dec = make_decoder(options, dict_file.path, kAlignBeam, kAlignWordBeam, "6.5");
    if (ps_set_jsgf_string(dec.ps, "align", g.str().c_str()) < 0)
        throw IoError("pocketsphinx: cannot build the phone grammar for --text");
    const Decoded forced = decode(dec, "align", samples);
    if (!forced.ok) {
        // the grammar cannot be matched at all: a low-confidence, evenly spaced alignment
        out.low_confidence = true;
        out.short_phone_share = 1;
        std::size_t n = 0;
        for (const auto& wp : word_phones) n += wp.size();
        const double step = out.audio_s / static_cast<double>(n);
        double t = 0;
        for (std::size_t i = 0; i < words.size(); ++i) {
            const double w0 = t;
            for (const auto& p : word_phones[i]) {
                out.phones.push_back({t, t + step, p});
                t += step;
            }
            out.words.push_back({w0, t, words[i]});
        }
        return out;
    }
    out.phones = forced.segments;
    // words: the non-silence segments follow the expected phones one to one
    std::size_t k = 0;
    for (std::size_t i = 0; i < words.size(); ++i) {
        while (k < out.phones.size() && out.phones[k].label == "sil") ++k;
        if (k >= out.phones.size()) break;
        const double start = out.phones[k].start_s;
        k += word_phones[i].size();
        const double end = out.phones[std::min(k, out.phones.size()) - 1].end_s;
        out.words.push_back({start, end, words[i]});
    }
    std::size_t speech = 0, short_phones = 0;
    for (const auto& p : out.phones) {
        if (p.label == "sil") continue;
        ++speech;
        if (p.end_s - p.start_s < kShortPhoneS) ++short_phones;
    }
    out.short_phone_share = speech ? static_cast<double>(short_phones) / speech : 1.0;
    out.low_confidence = out.short_phone_share > kLowConfidenceShortShare;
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

}  // namespace oris::capture
