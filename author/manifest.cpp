// The clip manifest (author/manifest.h).

#include "author/manifest.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "rig/vocab/errors.h"
#include "rig/vocab/text.h"
#include "rig/vocab/utf8.h"

namespace oris::author {

std::vector<ClipSpec> read_manifest(const std::filesystem::path& path) {
    std::vector<ClipSpec> out;
    const auto dir = path.parent_path();
    auto resolve = [&](const std::string& p) {
        const std::filesystem::path q(p);
        return q.is_absolute() || dir.empty() ? q : dir / q;
    };
    for_each_line(path, "cannot open the manifest", [&](const std::string& line, int number) {
        if (line.empty() || line[0] == '#') return;
        std::vector<std::string> f;
        std::string cell;
        std::istringstream in(line);
        while (std::getline(in, cell, '\t')) f.push_back(cell);
        if (f.empty() || f[0].empty()) {
            if (std::all_of(line.begin(), line.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); })) return;
            throw InvalidInput(path.string() + ":" + std::to_string(number) + ": the first field (the video) is empty");
        }
        if (number == 1 && f[0] == "video") return;  // a header
        static constexpr const char* kField[] = {"video", "transcript", "text", "talker"};
        for (std::size_t i = 0; i < f.size() && i < 4; ++i) {
            // each field goes on into JSON outputs (the library's sources, the build report) and
            // the paths to the file system
            if (const auto defect = text_defect(f[i]); !defect.empty())
                throw InvalidInput(path.string() + ":" + std::to_string(number) + ": field " + std::to_string(i + 1) +
                                   " (" + kField[i] + ") " + defect);
        }
        if (f.size() > 4)
            throw InvalidInput(path.string() + ":" + std::to_string(number) + ": " + std::to_string(f.size()) +
                               " fields (expected video, transcript, text, talker; tab-separated)");
        auto given = [&](std::size_t i) { return i < f.size() && !f[i].empty() && f[i] != "-"; };
        ClipSpec c;
        c.video = resolve(f[0]);
        if (given(1)) c.transcript = resolve(f[1]);
        if (given(2)) c.text = f[2];
        if (given(3)) c.talker = f[3];
        out.push_back(std::move(c));
    });
    if (out.empty()) throw InvalidInput(path.string() + ": no clips");
    return out;
}

}  // namespace oris::author
