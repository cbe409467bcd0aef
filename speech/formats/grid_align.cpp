// GRID corpus word alignments (.align): `start end word`, times in 1/25000 s (1/1000 of a 25 fps
// video frame).

#include "speech/formats/formats.h"

namespace oris::speech::formats {

RawTranscript read_grid_align(const std::string& text, const std::string& name) {
    RawTranscript raw = read_columns(text, name, 1.0 / kAlignTicksPerSecond, false);
    raw.only_tier_is_words = true;
    return raw;
}

std::string write_grid_align(const PhonemeTimeline& timeline) {
    return write_tick_columns(code_labels(timeline), kAlignTicksPerSecond);
}

}  // namespace oris::speech::formats
