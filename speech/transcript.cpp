#include "speech/transcript.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "speech/formats/formats.h"
#include "speech/phonemes.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/utf8.h"
#include "rig/vocab/limits.h"
#include "rig/vocab/text.h"
#include "rig/vocab/format.h"

namespace oris::speech {
namespace {

using formats::Raw;
using formats::RawTranscript;
using formats::raw_where;
using formats::where;

constexpr double kOverlapTolS = 1e-6;


// ---- from raw labels to DECtalk phones -------------------------------------------------------

// The phone set that knows the most labels (ties: Arpabet, Timit, Espeak, Dectalk), with how
// many labels it knows and how many labels there are (pauses excluded).
struct SetVote {
    PhoneSet set = PhoneSet::Arpabet;
    std::size_t known = 0, total = 0;
    bool all() const { return known == total; }
};

SetVote vote_set(const std::vector<Raw>& raws) {
    SetVote best;
    bool first = true;
    for (PhoneSet s : {PhoneSet::Arpabet, PhoneSet::Timit, PhoneSet::Espeak, PhoneSet::Dectalk}) {
        SetVote v{s, 0, 0};
        for (const auto& r : raws) {
            if (is_pause_label(r.label)) continue;
            ++v.total;
            if (map_phone(r.label, s)) ++v.known;
        }
        if (first || v.known > best.known) best = v;
        first = false;
    }
    return best;
}

const char* set_name(PhoneSet s) {
    switch (s) {
        case PhoneSet::Arpabet:
            return "ARPAbet";
        case PhoneSet::Timit:
            return "TIMIT";
        case PhoneSet::Espeak:
            return "espeak-ng";
        case PhoneSet::Dectalk:
            return "DECtalk";
    }
    return "";
}

// Maps a run of raw phones (one word, or a stretch between pauses) and appends timed phones.
void map_run(const std::vector<Raw>& run,
             PhoneSet set,
             bool context,
             bool whole_word,
             std::vector<TimedPhone>& out) {
    if (run.empty()) return;
    std::vector<std::string> labels;
    for (const auto& r : run) labels.push_back(r.label);
    std::vector<MappedPhone> mapped;
    if (context) {
        mapped = map_word(labels, set, whole_word);
    } else {
        for (std::size_t i = 0; i < run.size(); ++i) {
            const auto c = map_phone(run[i].label, set);
            mapped.push_back({*c, static_cast<int>(i), static_cast<int>(i)});
        }
    }
    for (std::size_t i = 0; i < mapped.size();) {
        std::size_t j = i;  // outputs sharing the same inputs (a split) share its interval
        while (j < mapped.size() && mapped[j].first == mapped[i].first &&
               mapped[j].last == mapped[i].last)
            ++j;
        const Raw& a = run[static_cast<std::size_t>(mapped[i].first)];
        const Raw& b = run[static_cast<std::size_t>(mapped[i].last)];
        const double span = b.end - a.start;
        std::string label = a.label;
        for (int k = mapped[i].first + 1; k <= mapped[i].last; ++k)
            label += " " + run[static_cast<std::size_t>(k)].label;
        for (std::size_t m = i; m < j; ++m) {
            const double f0 = static_cast<double>(m - i) / static_cast<double>(j - i);
            const double f1 = static_cast<double>(m - i + 1) / static_cast<double>(j - i);
            out.push_back({a.start + f0 * span, a.start + f1 * span, mapped[m].code, label});
        }
        i = j;
    }
}

void check_times(const std::vector<Raw>& raws, const std::string& name) {
    check_limit(Limit::TranscriptEntries, static_cast<double>(raws.size()), name);
    for (std::size_t i = 0; i < raws.size(); ++i) {
        const Raw& r = raws[i];
        check_limit(Limit::TranscriptSeconds, r.end, raw_where(name, r));
        check_limit(Limit::StringBytes, static_cast<double>(r.label.size()), raw_where(name, r) + ": label");
        // labels go on into outputs (transcripts written back, JSON curves and reports) and into
        // messages: every format's labels are held to UTF-8 without NUL here (a JSON format's
        // parser refuses other bytes, but not an escaped \u0000)
        if (const auto defect = text_defect(r.label); !defect.empty())
            throw InvalidInput(raw_where(name, r) + ": label " + defect);
        if (r.start < 0) throw InvalidInput(raw_where(name, r) + ": negative start time");
        if (r.end < r.start)
            throw InvalidInput(raw_where(name, r) + ": end " + std::to_string(r.end) +
                               " s before start " + std::to_string(r.start) + " s");
        if (i > 0 && r.start < raws[i - 1].end - kOverlapTolS)
            throw InvalidInput(raw_where(name, r) + ": starts at " + std::to_string(r.start) +
                               " s, before the previous one ends (" +
                               std::to_string(raws[i - 1].end) + " s)");
    }
}

PhonemeTimeline phones_from_raw(const std::vector<Raw>& raws,
                                const std::optional<std::vector<Raw>>& words,
                                std::optional<PhoneSet> set,
                                const std::string& name) {
    if (!set) set = vote_set(raws).set;  // the offending labels are reported below
    for (const auto& r : raws)
        if (!is_pause_label(r.label) && !map_phone(r.label, *set))
            throw InvalidInput(raw_where(name, r) + ": '" + r.label + "' is not a " +
                               set_name(*set) + " phone");
    PhonemeTimeline tl;
    const bool contextual = *set == PhoneSet::Arpabet || *set == PhoneSet::Timit;
    std::vector<Raw> run;
    std::size_t word_index = 0;
    auto flush = [&] {
        map_run(run, *set, contextual, words.has_value(), tl.phones);
        run.clear();
    };
    for (const auto& r : raws) {
        if (is_pause_label(r.label)) {
            flush();
            tl.phones.push_back({r.start, r.end, 0, r.label});
            continue;
        }
        if (words) {  // a word boundary ends a run
            while (word_index < words->size() &&
                   (*words)[word_index].end <= r.start + kOverlapTolS) {
                ++word_index;
                flush();
            }
        }
        run.push_back(r);
    }
    flush();
    return tl;
}

PhonemeTimeline shapes_from_raw(const std::vector<Raw>& raws, const std::string& name) {
    PhonemeTimeline tl;
    for (const auto& r : raws) {
        const auto c = rhubarb_shape_code(r.label);
        if (!c)
            throw InvalidInput(raw_where(name, r) + ": '" + r.label +
                               "' is not a Rhubarb mouth shape (A-H or X)");
        tl.phones.push_back({r.start, r.end, *c, r.label});
    }
    return tl;
}

void fill_gaps(PhonemeTimeline& tl, std::optional<double> file_end) {
    std::vector<TimedPhone> out;
    double t = 0;
    for (const auto& p : tl.phones) {
        if (p.start_s > t + kGapFillS) out.push_back({t, p.start_s, 0, ""});
        out.push_back(p);
        t = std::max(t, p.end_s);
    }
    if (file_end && *file_end > t + kGapFillS) out.push_back({t, *file_end, 0, ""});
    tl.phones = std::move(out);
}

std::vector<TimedWord> words_from_raw(const std::vector<Raw>& raws) {
    std::vector<TimedWord> w;
    for (const auto& r : raws) w.push_back({r.start, r.end, r.label, r.line});
    return w;
}

}  // namespace

TranscriptFormat format_from_path(const std::filesystem::path& path) {
    const std::string e = lower_extension(path);
    for (const auto& c : formats::transcript_formats())
        for (const auto x : c.extensions)
            if (!x.empty() && x == e) return c.format;
    throw InvalidInput(path.string() +
                       ": unknown transcript extension (expected .lab, .TextGrid, .json, .align, "
                       ".tsv or .txt; or pass the format)");
}

TranscriptFormat parse_transcript_format(std::string_view name) {
    const std::string l = to_lower_ascii(name);
    for (const auto& c : formats::transcript_formats()) {
        if (c.name == l) return c.format;
        for (const auto a : c.aliases)
            if (!a.empty() && a == l) return c.format;
    }
    throw InvalidInput("transcript format \"" + std::string(name) +
                       "\": expected lab, textgrid, textgrid-short, mfa, rhubarb-tsv, "
                       "rhubarb-json, align or tsv");
}

PhonemeTimeline expand_words(const std::vector<TimedWord>& words,
                             const PronouncingDictionary& dict,
                             const std::string& name) {
    PhonemeTimeline tl;
    for (const auto& w : words) {
        const std::string at = where(name, w.line);
        if (w.end_s < w.start_s)
            throw InvalidInput(at + ": word '" + w.word + "' ends before it starts");
        if (is_pause_label(w.word)) {
            tl.phones.push_back({w.start_s, w.end_s, 0, w.word});
            continue;
        }
        const auto phones = dict.lookup(w.word);
        if (!phones)
            throw InvalidInput(at + ": word '" + w.word + "' is not in the pronouncing dictionary");
        std::vector<MappedPhone> mapped;
        try {
            mapped = map_word(*phones, PhoneSet::Arpabet);
        } catch (const InvalidInput& e) {
            throw InvalidInput(at + ": word '" + w.word + "': " + e.what());
        }
        const auto b = phone_boundaries(w.start_s, w.end_s, *phones);
        for (std::size_t i = 0; i < mapped.size(); ++i) {
            const double t = b[static_cast<std::size_t>(mapped[i].first)];
            const double end = b[static_cast<std::size_t>(mapped[i].last) + 1];
            std::string label;
            for (int k = mapped[i].first; k <= mapped[i].last; ++k)
                label += (label.empty() ? "" : " ") + (*phones)[static_cast<std::size_t>(k)];
            tl.phones.push_back({t, end, mapped[i].code, label});
        }
    }
    return tl;
}

PhonemeTimeline parse_transcript(const std::string& text,
                                 const std::string& name,
                                 TranscriptFormat format,
                                 const TranscriptOptions& options) {
    RawTranscript raw = formats::codec(format).read(text, name);
    check_times(raw.phones, name);
    if (raw.words) check_times(*raw.words, name);
    if (raw.end) check_limit(Limit::TranscriptSeconds, *raw.end, name + ": end");
    const std::optional<PhoneSet> set = options.phone_set ? options.phone_set : raw.declared_set;

    PhonemeTimeline tl;
    if (raw.shapes) {
        tl = shapes_from_raw(raw.phones, name);
    } else {
        bool as_words = options.level == TranscriptLevel::Words;
        const std::vector<Raw>* word_raws = nullptr;
        if (options.level == TranscriptLevel::Words) {
            word_raws = raw.words ? &*raw.words : &raw.phones;
        } else if (options.level == TranscriptLevel::Auto) {
            if (raw.phones.empty() && raw.words) {
                as_words = true;
                word_raws = &*raw.words;
            } else if (!raw.words) {
                // one tier: words if some label is no phone of the chosen (or any) set
                // mostly phones: a phone transcript (bad labels are reported as such)
                std::size_t known = 0, total = 0;
                if (set) {
                    for (const auto& r : raw.phones) {
                        if (is_pause_label(r.label)) continue;
                        ++total;
                        known += map_phone(r.label, *set).has_value();
                    }
                } else {
                    const SetVote v = vote_set(raw.phones);
                    known = v.known;
                    total = v.total;
                }
                const bool phones_ok = 2 * known >= total;
                if (!phones_ok || (raw.only_tier_is_words && !set)) {
                    as_words = true;
                    word_raws = &raw.phones;
                }
            }
        }
        if (as_words) {
            const PronouncingDictionary& dict =
                options.dictionary ? *options.dictionary : PronouncingDictionary::cmu();
            tl = expand_words(words_from_raw(*word_raws), dict, name);
        } else {
            tl = phones_from_raw(raw.phones, raw.words, set, name);
        }
    }
    fill_gaps(tl, raw.end);
    return tl;
}

namespace {

std::string read_text(const std::filesystem::path& path) {
    std::string text;
    for_each_line(path, "cannot open the transcript", [&](const std::string& line, int) {
        text += line;
        text += '\n';
        check_limit(Limit::FileBytes, static_cast<double>(text.size()), path.string());
    });
    return text;
}

}  // namespace

PhonemeTimeline read_transcript(const std::filesystem::path& path,
                                const TranscriptOptions& options) {
    const std::string text = read_text(path);
    const TranscriptFormat f = options.format ? *options.format : format_from_path(path);
    return parse_transcript(text, path.string(), f, options);
}

TranscriptLabels read_transcript_labels(const std::filesystem::path& path,
                                        std::optional<TranscriptFormat> format) {
    const std::string text = read_text(path);
    const std::string name = path.string();
    const RawTranscript raw = formats::codec(format ? *format : format_from_path(path)).read(text, name);
    if (raw.shapes)
        throw InvalidInput(name + ": Rhubarb mouth shapes are not phones or words");
    check_times(raw.phones, name);
    if (raw.words) check_times(*raw.words, name);
    TranscriptLabels out;
    const bool words_only = raw.phones.empty() && raw.words;
    out.words = raw.only_tier_is_words || words_only;
    for (const auto& r : words_only ? *raw.words : raw.phones)
        out.labels.push_back({r.start, r.end, r.label});
    return out;
}

std::string format_transcript(const PhonemeTimeline& tl, TranscriptFormat format) {
    for (std::size_t i = 0; i < tl.phones.size(); ++i)
        if (!std::isfinite(tl.phones[i].start_s) || !std::isfinite(tl.phones[i].end_s))
            throw InvalidInput("phone " + std::to_string(i + 1) + ": time is not finite");
    return formats::codec(format).write(tl);
}

void write_transcript(const std::filesystem::path& path,
                      const PhonemeTimeline& tl,
                      TranscriptFormat format) {
    std::string text;
    try {
        text = format_transcript(tl, format);
    } catch (const InvalidInput& e) {
        throw InvalidInput(path.string() + ": " + e.what());
    }
    write_file_atomically(path, [&](std::ostream& o) { o << text; });
}

}  // namespace oris::speech
