// Plain `start end phoneme` TSV: seconds, whitespace separated, '#' comments, an optional header
// row; the writer declares its phone set (`# phones: dectalk`).

#include <sstream>

#include "rig/vocab/format.h"
#include "speech/formats/formats.h"

namespace oris::speech::formats {

RawTranscript read_tsv(const std::string& text, const std::string& name) {
    return read_columns(text, name, 1.0, true);
}

std::string write_tsv(const PhonemeTimeline& timeline) {
    std::ostringstream out;
    out << "# phones: dectalk\n# start_s\tend_s\tphoneme\n";
    for (const auto& p : timeline.phones)
        out << fixed(p.start_s, 6) << '\t' << fixed(p.end_s, 6) << '\t' << code_label(p.code)
            << '\n';
    return out.str();
}

}  // namespace oris::speech::formats
