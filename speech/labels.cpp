#include "speech/labels.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <string_view>

#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"
#include "speech/phonemes.h"
#include "speech/transcript.h"

namespace oris::speech {

std::string plain_phone(const std::string& phone) {
    std::string p = to_lower_ascii(phone);
    if (!p.empty() && std::isdigit(static_cast<unsigned char>(p.back()))) p.pop_back();
    return p;
}

bool is_arpabet(const std::string& label) {
    const std::string p = plain_phone(label);
    return std::find(kArpabetPhones.begin(), kArpabetPhones.end(), p) != kArpabetPhones.end();
}

namespace {

std::vector<TimedLabel> lowered_labels(const std::filesystem::path& path, bool* words) {
    auto t = read_transcript_labels(path);
    if (t.labels.empty()) throw InvalidInput(path.string() + ": transcript has no labels");
    for (auto& l : t.labels) l.label = to_lower_ascii(l.label);
    if (words) *words = t.words;
    return std::move(t.labels);
}

}  // namespace

std::vector<TimedLabel> read_timed_labels(const std::filesystem::path& path) {
    return lowered_labels(path, nullptr);
}

std::vector<TimedLabel> read_phone_segments(const std::filesystem::path& path,
                                            LabelKind kind,
                                            const std::filesystem::path& dictionary) {
    bool file_words = false;
    const auto labels = lowered_labels(path, &file_words);
    bool words = kind == LabelKind::Words;
    if (kind == LabelKind::Auto)
        words = file_words || !std::all_of(labels.begin(), labels.end(), [](const auto& l) {
                    return is_arpabet(l.label) || is_pause_label(l.label);
                });
    if (!words) return phones_as_given(labels);
    // The default dictionary is read once per process (a corpus build reads many transcripts).
    if (dictionary == kDefaultDictionaryPath) return expand_to_phones(labels, PronouncingDictionary::cmu());
    return expand_to_phones(labels, PronouncingDictionary::read(dictionary));
}

std::vector<double> phone_boundaries(double start_s, double end_s, const std::vector<std::string>& phones) {
    auto weight = [](const std::string& p) { return is_arpabet_vowel(plain_phone(p)) ? kVowelShare : 1.0; };
    double total = 0;
    for (const auto& p : phones) total += weight(p);
    std::vector<double> b{start_s};
    for (std::size_t i = 0; i < phones.size(); ++i) {
        const double share = weight(phones[i]) / total;
        b.push_back(i + 1 == phones.size() ? end_s : b.back() + share * (end_s - start_s));
    }
    return b;
}

std::vector<TimedLabel> expand_to_phones(const std::vector<TimedLabel>& words, const PronouncingDictionary& dict) {
    std::vector<TimedLabel> out;
    for (const auto& w : words) {
        if (is_pause_label(w.label)) {
            out.push_back({w.start_s, w.end_s, "sil"});
            continue;
        }
        const auto phones = dict.lookup(w.label, Stress::Drop);
        if (!phones) {
            std::ostringstream s;
            s << "transcript: word '" << w.label << "' at " << w.start_s << " s is not in the pronouncing dictionary";
            throw InvalidInput(s.str());
        }
        const auto b = phone_boundaries(w.start_s, w.end_s, *phones);
        for (std::size_t i = 0; i < phones->size(); ++i) out.push_back({b[i], b[i + 1], (*phones)[i]});
    }
    return out;
}

std::vector<TimedLabel> phones_as_given(const std::vector<TimedLabel>& labels) {
    std::vector<TimedLabel> out;
    for (const auto& l : labels) {
        if (is_pause_label(l.label)) {
            out.push_back({l.start_s, l.end_s, "sil"});
            continue;
        }
        if (!is_arpabet(l.label))
            throw InvalidInput("transcript: '" + l.label + "' is not an ARPAbet phone (use a word transcript for words)");
        out.push_back({l.start_s, l.end_s, plain_phone(l.label)});
    }
    return out;
}

}  // namespace oris::speech
