// HTK/HTS label files (.lab): `start end label`, times in 100 ns units.

#include "speech/formats/formats.h"

namespace oris::speech::formats {

namespace {
constexpr double kHtkUnitsPerSecond = 1e7;
}  // namespace

RawTranscript read_htk_lab(const std::string& text, const std::string& name) {
    return read_columns(text, name, 1.0 / kHtkUnitsPerSecond, false);
}

std::string write_htk_lab(const PhonemeTimeline& timeline) {
    return write_tick_columns(code_labels(timeline), kHtkUnitsPerSecond);
}

std::string write_htk_lab(std::span<const TimedLabel> labels) {
    return write_tick_columns(labels, kHtkUnitsPerSecond);
}

}  // namespace oris::speech::formats
