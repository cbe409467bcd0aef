// The transcript formats, listed once: names, extensions, reader and writer of each.

#include <array>

#include "rig/vocab/errors.h"
#include "speech/formats/formats.h"

namespace oris::speech::formats {
namespace {

using F = TranscriptFormat;

// In TranscriptFormat order.
const std::array<FormatCodec, 8> kFormats = {{
    {F::HtkLab, "lab", {"htk", ""}, {".lab", ""}, read_htk_lab, write_htk_lab},
    {F::TextGrid, "textgrid", {"", ""}, {".textgrid", ""}, read_textgrid, write_textgrid},
    {F::TextGridShort, "textgrid-short", {"", ""}, {"", ""}, read_textgrid, write_textgrid_short},
    {F::MfaJson, "mfa", {"mfa-json", ""}, {".json", ""}, read_json, write_mfa_json},
    {F::RhubarbTsv, "rhubarb-tsv", {"", ""}, {"", ""}, read_rhubarb_tsv, write_rhubarb_tsv},
    {F::RhubarbJson, "rhubarb-json", {"rhubarb", ""}, {"", ""}, read_json, write_rhubarb_json},
    {F::GridAlign, "align", {"grid", ""}, {".align", ""}, read_grid_align, write_grid_align},
    {F::Tsv, "tsv", {"", ""}, {".tsv", ".txt"}, read_tsv, write_tsv},
}};

}  // namespace

std::span<const FormatCodec> transcript_formats() { return kFormats; }

const FormatCodec& codec(TranscriptFormat format) {
    const auto& c = kFormats[static_cast<std::size_t>(format)];
    ORIS_CHECK(c.format == format, "transcript format registry out of order");
    return c;
}

}  // namespace oris::speech::formats
