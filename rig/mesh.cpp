#include "rig/mesh.h"

// OpenMesh needs its IO header before the kernel header.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/limits.h"
#include "rig/vocab/text.h"

namespace oris::rig {
namespace {

struct MeshTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using OMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;

bool is_mesh_ext(const std::string& e) {
    return e == ".obj" || e == ".ply" || e == ".off" || e == ".stl";
}

// OpenMesh silently skips what it cannot parse; count the vertices the file declares so a
// truncated or garbled file is caught instead of yielding a partial mesh.
long declared_obj_vertices(const std::filesystem::path& path) {
    std::ifstream in(path);
    long n = 0;
    std::string line;
    while (std::getline(in, line))
        if (line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) ++n;
    return n;
}

// OBJ lines OpenMesh would accept but misread: a vertex with fewer than 3 numbers.
void check_obj_syntax(const std::filesystem::path& file, const std::string& name) {
    std::ifstream in(file);
    std::string line;
    int line_no = 0;
    long vertices = 0, faces = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.size() < 2) continue;
        std::istringstream ss(line);
        std::string tag;
        ss >> tag;
        if (tag == "v") {
            double x, y, z;
            if (!(ss >> x >> y >> z))
                throw IoError(name + ":" + std::to_string(line_no) +
                              ": vertex line needs three numbers: '" + line + "'");
            ++vertices;
        } else if (tag == "f") {
            std::string tok;
            int corners = 0;
            while (ss >> tok) {
                ++corners;
                long idx = 0;
                try {
                    idx = std::stol(tok.substr(0, tok.find('/')));
                } catch (const std::exception&) {
                    throw IoError(name + ":" + std::to_string(line_no) +
                                  ": face index is not a number: '" + tok + "'");
                }
                if (idx == 0 || (idx > 0 && idx > vertices) || (idx < 0 && -idx > vertices))
                    throw InvalidInput(name + ":" + std::to_string(line_no) +
                                       ": face references vertex " + std::to_string(idx) +
                                       ", but only " + std::to_string(vertices) +
                                       " vertices are defined before it");
            }
            if (corners < 3)
                throw IoError(name + ":" + std::to_string(line_no) +
                              ": a face needs at least 3 vertices");
            ++faces;
        }
    }
    check_limit(Limit::MeshVertices, static_cast<double>(vertices), name);
    check_limit(Limit::MeshFaces, static_cast<double>(faces), name);
}

// A PLY file checked before OpenMesh sees it, which trusts the header: it loops for ever on an
// `element` line without a count and dereferences a missing element when a `property` comes
// before any `element` (fuzz_mesh_ply; tests/data/fuzz/mesh_ply/). The header must be the PLY
// grammar exactly (`ply`, one `format` line, `element NAME COUNT` each followed by its
// `property` lines, `end_header`; printable text only), and a binary body must hold what the
// header declares: each element's fixed-size properties and each list's count and entries,
// walked through the file, so a cut or inflated file is refused naming the element it ends in.
void check_ply(const std::filesystem::path& file, const std::string& name) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return;  // OpenMesh reports it
    struct Property {
        int size = 0;        // bytes of the value (a list's entries)
        int count_size = 0;  // a list's count, 0 for a single value
        bool count_signed = false;
        bool integer = false;  // the value (a list's entries) is of an integer type
    };
    struct Element {
        std::string name;
        double count = 0;
        int line = 0;
        std::vector<Property> properties;
    };
    auto bad = [&](int line_no, const std::string& what) {
        throw InvalidInput(name + ":" + std::to_string(line_no) + ": PLY header: " + what);
    };
    // bytes of a PLY scalar type, 0 if `t` is none
    const auto type_size = [](const std::string& t) {
        static const std::map<std::string, int> sizes = {
            {"char", 1},   {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2},   {"ushort", 2},
            {"int16", 2},  {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4},   {"uint32", 4},
            {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
        const auto it = sizes.find(t);
        return it == sizes.end() ? 0 : it->second;
    };
    const auto is_integer_type = [](const std::string& t) {
        return t != "float" && t != "float32" && t != "double" && t != "float64";
    };
    constexpr int kMaxHeaderLines = 1000;
    std::vector<Element> elements;
    std::string format;
    std::string line;
    int line_no = 0;
    bool ended = false;
    while (!ended && std::getline(in, line)) {
        ++line_no;
        if (line_no > kMaxHeaderLines) bad(line_no, "no end_header in the first " + std::to_string(kMaxHeaderLines) + " lines");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line_no == 1) {
            // OpenMesh takes a first line with blanks around `ply` for PLY and then loops on
            // its garbled header (fuzz_mesh_ply): a .ply file starts with the line `ply` exactly.
            if (line != "ply") throw IoError(name + ": not a PLY file (its first line must be 'ply')");
            continue;
        }
        std::istringstream ss(line);
        std::string tag;
        ss >> tag;
        const bool free_text = tag == "comment" || tag == "obj_info";
        for (const char c : line) {
            const auto u = static_cast<unsigned char>(c);
            // control bytes (a binary body where the header should be); UTF-8 only in comments
            if ((u < 0x20 && c != '\t') || u == 0x7f || (u >= 0x80 && !free_text))
                bad(line_no, "a byte 0x" + [u] {
                    char b[3];
                    std::snprintf(b, sizeof b, "%02x", u);
                    return std::string(b);
                }() + " in the header (expected a line of text)");
        }
        std::string rest;
        if (tag == "end_header") {
            if (ss >> rest) bad(line_no, "expected 'end_header' alone on its line");
            ended = true;
        } else if (tag == "format") {
            std::string version;
            if (line_no != 2) bad(line_no, "the format line must be the second line");
            if (!(ss >> format >> version) || (format != "ascii" && format != "binary_little_endian" &&
                                               format != "binary_big_endian") ||
                (version != "1.0" && version != "1") || (ss >> rest))
                bad(line_no, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
        } else if (free_text || tag.empty()) {
            continue;
        } else if (format.empty()) {
            bad(line_no, "expected the format line ('format ascii 1.0') before '" + tag.substr(0, 40) + "'");
        } else if (tag == "element") {
            Element e;
            e.line = line_no;
            std::string count;
            if (!(ss >> e.name >> count) || (ss >> rest)) bad(line_no, "expected 'element NAME COUNT'");
            char* stop = nullptr;
            e.count = std::strtod(count.c_str(), &stop);
            if (*stop != '\0' || !(e.count >= 0) || e.count != std::floor(e.count))
                bad(line_no, "element " + e.name.substr(0, 40) + ": count '" + count.substr(0, 40) +
                                 "' is not a whole number");
            if (e.count > static_cast<double>(std::numeric_limits<std::uint32_t>::max()))
                bad(line_no, "element " + e.name.substr(0, 40) + ": count " + count.substr(0, 40) + " is too large");
            for (const auto& other : elements)
                if (other.name == e.name) bad(line_no, "element '" + e.name.substr(0, 40) + "' declared twice");
            if (e.name == "vertex") check_limit(Limit::MeshVertices, e.count, name);
            if (e.name == "face") check_limit(Limit::MeshFaces, e.count, name);
            elements.push_back(std::move(e));
        } else if (tag == "property") {
            if (elements.empty()) bad(line_no, "a property before any element");
            std::string type, count_type, value_type, prop_name;
            Property p;
            if (!(ss >> type)) bad(line_no, "expected 'property TYPE NAME'");
            if (type == "list") {
                if (!(ss >> count_type >> value_type >> prop_name) || (ss >> rest) || !type_size(count_type) ||
                    !type_size(value_type))
                    bad(line_no, "expected 'property list COUNT_TYPE TYPE NAME'");
                if (!is_integer_type(count_type))
                    bad(line_no, "the count of list '" + prop_name.substr(0, 40) + "' must be an integer type, not " +
                                     count_type);
                p.count_size = type_size(count_type);
                p.count_signed = count_type == "char" || count_type == "int8" || count_type == "short" ||
                                 count_type == "int16" || count_type == "int" || count_type == "int32";
                p.size = type_size(value_type);
                p.integer = is_integer_type(value_type);
            } else {
                if (!(ss >> prop_name) || (ss >> rest) || !type_size(type))
                    bad(line_no, "expected 'property TYPE NAME' with TYPE one of char, uchar, short, ushort, int, "
                                 "uint, float, double (or int8 ... float64)");
                p.size = type_size(type);
                p.integer = is_integer_type(type);
            }
            elements.back().properties.push_back(p);
        } else {
            bad(line_no, "unknown keyword '" + tag.substr(0, 40) + "'");
        }
    }
    if (line_no == 0) return;  // empty: OpenMesh reports it
    if (!ended) bad(line_no, "no end_header");
    if (format.empty()) bad(line_no, "no format line");
    for (const auto& e : elements)
        if (e.count > 0 && e.properties.empty())
            bad(e.line, "element " + e.name.substr(0, 40) + " has no properties");
    if (format == "ascii") {
        // OpenMesh reads a text body value by value with stream extraction and trusts every list
        // count (fuzz_mesh_ply: a face whose count it misread made it reserve 2 GiB;
        // tests/data/fuzz/mesh_ply/openmesh_oom_ascii_face_count.ply). So the body is walked the
        // same way first, token by token (no line structure, as OpenMesh reads it): every value a
        // finite number (a whole one for an integer type), every list count a whole number
        // within kMaxPlyListEntries, and the file holds every item the header declares.
        constexpr double kMaxPlyListEntries = 1u << 16;  // a polygon of 65,536 corners
        std::string token;
        const auto number = [&](const Element& e, double item, bool integer) {
            if (!(in >> token))
                throw InvalidInput(name + ": ASCII PLY is cut short: element " + e.name.substr(0, 40) + " (line " +
                                   std::to_string(e.line) + ") declares " +
                                   std::to_string(static_cast<long long>(e.count)) + " items but the file ends in item " +
                                   std::to_string(static_cast<long long>(item)));
            char* stop = nullptr;
            const double v = std::strtod(token.c_str(), &stop);
            if (*stop != '\0' || !std::isfinite(v) || (integer && v != std::floor(v)))
                throw InvalidInput(name + ": ASCII PLY: element " + e.name.substr(0, 40) + " item " +
                                   std::to_string(static_cast<long long>(item)) + ": '" + token.substr(0, 40) +
                                   "' is not " + (integer ? "a whole number" : "a finite number"));
            return v;
        };
        for (const auto& e : elements)
            for (double item = 0; item < e.count; ++item)
                for (const auto& p : e.properties) {
                    if (!p.count_size) {
                        number(e, item, p.integer);
                        continue;
                    }
                    const double n = number(e, item, true);
                    if (n < 0 || n > kMaxPlyListEntries)
                        throw InvalidInput(name + ": ASCII PLY: element " + e.name.substr(0, 40) + " item " +
                                           std::to_string(static_cast<long long>(item)) + ": a list of " +
                                           token.substr(0, 40) + " entries (expected 0 to " +
                                           std::to_string(static_cast<long long>(kMaxPlyListEntries)) + ")");
                    for (double k = 0; k < n; ++k) number(e, item, p.integer);
                }
        return;
    }

    // The binary body, element by element: fixed-size elements are skipped by arithmetic, those
    // with lists are walked reading each list's count.
    const std::streamoff body = in.tellg();
    std::error_code ec;
    const auto size = static_cast<double>(std::filesystem::file_size(file, ec));
    if (ec || body < 0) return;
    const bool big_endian = format == "binary_big_endian";
    double at = static_cast<double>(body);
    auto cut = [&](const Element& e, double item) {
        throw InvalidInput(name + ": binary PLY is cut short: element " + e.name.substr(0, 40) + " (line " +
                           std::to_string(e.line) + ") declares " + std::to_string(static_cast<long long>(e.count)) +
                           " items but the file ends in item " + std::to_string(static_cast<long long>(item)) + " (" +
                           std::to_string(static_cast<long long>(size)) + " bytes)");
    };
    for (const auto& e : elements) {
        double fixed = 0;
        bool lists = false;
        for (const auto& p : e.properties) {
            if (p.count_size) lists = true;
            else fixed += p.size;
        }
        if (!lists) {
            if (at + fixed * e.count > size) cut(e, std::floor((size - at) / fixed));
            at += fixed * e.count;
            continue;
        }
        // walked in order: `at` is where the stream is, bytes before the next count are skipped
        in.clear();
        in.seekg(static_cast<std::streamoff>(at));
        for (double item = 0; item < e.count; ++item) {
            for (const auto& p : e.properties) {
                if (!p.count_size) {
                    at += p.size;
                    in.ignore(p.size);
                    continue;
                }
                unsigned char b[4] = {};
                if (at + p.count_size > size || !in.read(reinterpret_cast<char*>(b), p.count_size)) cut(e, item);
                std::uint32_t u = 0;
                for (int k = 0; k < p.count_size; ++k)
                    u |= static_cast<std::uint32_t>(b[big_endian ? p.count_size - 1 - k : k]) << (8 * k);
                double n = u;
                if (p.count_signed && ((u >> (8 * p.count_size - 1)) & 1u)) n -= std::ldexp(1.0, 8 * p.count_size);
                if (n < 0)
                    throw InvalidInput(name + ": binary PLY: element " + e.name.substr(0, 40) + " item " +
                                       std::to_string(static_cast<long long>(item)) + ": a list of " +
                                       std::to_string(static_cast<long long>(n)) + " entries");
                at += p.count_size + n * p.size;
                if (at > size) cut(e, item);
                in.ignore(static_cast<std::streamsize>(n * p.size));
            }
            if (at > size) cut(e, item);
        }
    }
}

// What check_off learned of an OFF file: its header's vertex kinds, whether the body is binary,
// and, for a text file OpenMesh would misread as it stands (comments, blank lines, '\r', an
// indented header), the text it should read instead: every line without its comment and the
// blanks around it, blank lines left out.
struct OffHeader {
    bool texcoords = false, colours = false, normals = false, binary = false;
    bool needs_clean_copy = false;
    std::string clean_text;  // when needs_clean_copy
};

// An OFF file checked before OpenMesh sees it. OpenMesh reads the first line as the header and
// the rest as a stream of values, trusting every count it reads: a face whose corner count it
// misread (a value past 2^31) made it push back indices until it had reserved 2 GiB
// (fuzz_mesh_off; tests/data/fuzz/mesh_off/openmesh_oom_face_corners.off). So the body is walked
// the way OpenMesh reads it, first: the header `[ST][C][N]OFF [BINARY]` alone on its line, the
// counts, each vertex's coordinates (finite numbers; the rest of its line, colours or texture
// coordinates, as OpenMesh takes it), each face's corner count (3 to kMaxOffCorners, at most the
// vertex count) and its corners (vertex numbers that exist). A text body may hold '#' comments
// (read_plain_mesh strips them before OpenMesh reads it) and blank lines; a binary body
// (little-endian 32-bit values, as OpenMesh reads it) must hold every record it declares.
OffHeader check_off(const std::filesystem::path& file, const std::string& name) {
    constexpr std::uint32_t kMaxOffCorners = 1u << 16;  // a polygon of 65,536 corners
    std::ifstream in(file, std::ios::binary);
    OffHeader h;
    if (!in) return h;  // OpenMesh reports it
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

    // the text split into lines, each without its comment and '\r', blank ones left out, with its
    // line number in the file
    std::vector<std::pair<std::string_view, int>> lines;
    std::size_t at = 0;
    int line_no = 0;
    std::size_t body_offset = text.size();  // a binary body starts after the header line
    while (at < text.size()) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        ++line_no;
        std::string_view line(text.data() + at, end - at);
        const std::size_t next = end + 1;
        if (lines.empty()) body_offset = std::min(next, text.size());
        if (const auto hash = line.find('#'); hash != std::string_view::npos)
            line = line.substr(0, hash), h.needs_clean_copy = true;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1), h.needs_clean_copy = true;
        const bool blank = line.find_first_not_of(" \t\r\f\v") == std::string_view::npos;
        if (blank) h.needs_clean_copy = true;
        if (!blank) lines.emplace_back(line, line_no);
        at = next;
        if (lines.size() == 1 && !blank) {
            // the header: binary files have no text after it
            const std::size_t indent = line.find_first_not_of(" \t\r\f\v");
            if (indent > 0) h.needs_clean_copy = true;  // OpenMesh wants the header at the line's start
            std::string_view tag = line.substr(indent);
            const std::size_t stop = std::min(tag.find_first_of(" \t"), tag.size());
            std::string_view rest = tag.substr(stop);
            tag = tag.substr(0, stop);
            std::string_view prefix = tag;
            if (prefix.size() < 3 || prefix.substr(prefix.size() - 3) != "OFF")
                throw IoError(name + ":" + std::to_string(line_no) + ": expected the OFF header ('OFF', 'COFF', "
                              "'NOFF', 'STOFF' ...), got '" + std::string(line.substr(0, 60)) + "'");
            prefix.remove_suffix(3);
            if (prefix.substr(0, 2) == "ST") h.texcoords = true, prefix.remove_prefix(2);
            if (!prefix.empty() && prefix[0] == 'C') h.colours = true, prefix.remove_prefix(1);
            if (!prefix.empty() && prefix[0] == 'N') h.normals = true, prefix.remove_prefix(1);
            if (!prefix.empty())
                throw InvalidInput(name + ":" + std::to_string(line_no) + ": OFF header '" + std::string(tag) +
                                   "': 4-D, n-D or unknown vertex kinds are not read (expected [ST][C][N]OFF)");
            rest = rest.substr(std::min(rest.find_first_not_of(" \t"), rest.size()));
            while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
            if (rest == "BINARY") {
                // OpenMesh takes the file's first line for the header and reads the body raw
                if (line_no != 1 || h.needs_clean_copy)
                    throw InvalidInput(name + ":" + std::to_string(line_no) +
                                       ": a binary OFF header must be the first line, 'OFF BINARY' alone");
                h.binary = true;
                break;
            }
            if (!rest.empty())
                throw InvalidInput(name + ":" + std::to_string(line_no) + ": expected the header '" +
                                   std::string(tag) + "' alone on its line, the counts 'vertices faces edges' on "
                                   "the next, got '" + std::string(line.substr(0, 60)) + "'");
        }
    }
    if (lines.empty()) throw IoError(name + ": no OFF header (expected 'OFF' and the counts 'vertices faces edges')");

    std::uint32_t vertices = 0, faces = 0;
    const auto check_counts = [&](double v, double f) {
        check_limit(Limit::MeshVertices, v, name);
        check_limit(Limit::MeshFaces, f, name);
        if (v > std::numeric_limits<std::uint32_t>::max() || f > std::numeric_limits<std::uint32_t>::max())
            throw InvalidInput(name + ": OFF counts " + std::to_string(static_cast<long long>(v)) + " " +
                               std::to_string(static_cast<long long>(f)) + " are too large (OpenMesh reads 32 bits)");
        vertices = static_cast<std::uint32_t>(v);
        faces = static_cast<std::uint32_t>(f);
    };
    const auto corners_of = [&](int line, std::uint32_t face, double corners) {
        if (corners < 3 || corners > kMaxOffCorners || corners > vertices)
            throw InvalidInput(name + (line ? ":" + std::to_string(line) : std::string()) + ": OFF face " +
                               std::to_string(face) + ": a face of " + std::to_string(static_cast<long long>(corners)) +
                               " corners (expected 3 to " + std::to_string(std::min(kMaxOffCorners, vertices)) + ")");
    };

    if (h.binary) {
        const auto bytes = static_cast<double>(text.size());
        double pos = static_cast<double>(body_offset);
        const auto u32 = [&](const char* what) {
            if (pos + 4 > bytes)
                throw InvalidInput(name + ": binary OFF is cut short: the file ends in " + std::string(what) + " (" +
                                   std::to_string(text.size()) + " bytes)");
            std::uint32_t u = 0;
            for (int k = 0; k < 4; ++k)
                u |= static_cast<std::uint32_t>(static_cast<unsigned char>(text[static_cast<std::size_t>(pos) + k]))
                     << (8 * k);
            pos += 4;
            return u;
        };
        const double v = u32("the counts");
        const double f = u32("the counts");
        (void)u32("the counts");
        check_counts(v, f);
        const double record = 12.0 + (h.normals ? 12 : 0) + (h.colours ? 12 : 0) + (h.texcoords ? 8 : 0);
        const double first_vertex = pos;
        if (first_vertex + record * vertices > bytes)
            throw InvalidInput(name + ": binary OFF is cut short: " + std::to_string(vertices) +
                               " vertices declared, the file (" + std::to_string(text.size()) + " bytes) ends in them");
        for (std::uint32_t i = 0; i < vertices; ++i) {
            pos = first_vertex + record * i;  // x, y, z; normals, colours, texture coordinates skipped
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t u = u32("the vertices");
                float x = 0;
                std::memcpy(&x, &u, sizeof x);
                if (!std::isfinite(x))
                    throw InvalidInput(name + ": binary OFF: vertex " + std::to_string(i) +
                                       " has a coordinate that is not a finite number");
            }
        }
        pos = first_vertex + record * vertices;
        for (std::uint32_t i = 0; i < faces; ++i) {
            const std::uint32_t corners = u32("the faces");
            corners_of(0, i, corners);
            for (std::uint32_t k = 0; k < corners; ++k)
                if (u32("the faces") >= vertices)
                    throw InvalidInput(name + ": binary OFF: face " + std::to_string(i) + " names a vertex past the " +
                                       std::to_string(vertices) + " declared");
        }
        return h;
    }

    // the text body, value by value across lines as OpenMesh's stream extraction reads it; an
    // item is named only in an error: `kind` ("vertex", "face", or "the counts" with index -1)
    std::size_t li = 1, ci = 0;  // the line (in `lines`) and character the next value starts at
    const auto item = [](const char* kind, long long index) {
        return index < 0 ? std::string(kind) : std::string(kind) + " " + std::to_string(index);
    };
    const auto next = [&](const char* kind, long long index, int& line) -> std::string_view {
        while (li < lines.size()) {
            const auto s = lines[li].first;
            ci = std::min(s.find_first_not_of(" \t\r\f\v", ci), s.size());
            if (ci < s.size()) {
                const std::size_t stop = std::min(s.find_first_of(" \t\r\f\v", ci), s.size());
                line = lines[li].second;
                const auto token = s.substr(ci, stop - ci);
                ci = stop;
                return token;
            }
            ++li;
            ci = 0;
        }
        throw InvalidInput(name + ": OFF is cut short: the file ends in " + item(kind, index));
    };
    const auto rest_of_line = [&] { ++li, ci = 0; };
    const auto whole = [&](const char* kind, long long index, int& line) {
        const auto t = next(kind, index, line);
        double v = 0;
        for (const char c : t) {
            if (c < '0' || c > '9' || v > 1e12)
                throw InvalidInput(name + ":" + std::to_string(line) + ": OFF " + item(kind, index) + ": '" +
                                   std::string(t.substr(0, 40)) + "' is not a whole number");
            v = v * 10 + (c - '0');
        }
        return v;
    };
    int line = lines[0].second;
    {
        // a bad count names its line as the header check always has
        const auto counts_error = [&](const std::exception&) {
            throw IoError(name + ":" + std::to_string(line) + ": expected the OFF counts 'vertices faces edges', got '" +
                          std::string(li < lines.size() ? lines[li].first.substr(0, 60) : std::string_view()) + "'");
        };
        double v = 0, f = 0;
        try {
            v = whole("the counts", -1, line);
            f = whole("the counts", -1, line);
            (void)whole("the counts", -1, line);
        } catch (const InvalidInput& e) {
            counts_error(e);
        }
        check_counts(v, f);
    }
    constexpr std::size_t kMaxNumberChars = 64;
    for (std::uint32_t i = 0; i < vertices; ++i) {
        for (int k = 0; k < (h.normals ? 6 : 3); ++k) {
            const auto t = next("vertex", i, line);
            char digits[kMaxNumberChars + 1] = {};  // strtod wants it terminated
            t.copy(digits, kMaxNumberChars);
            char* stop = nullptr;
            const double x = std::strtod(digits, &stop);
            if (t.size() > kMaxNumberChars || *stop != '\0' || !std::isfinite(x))
                throw InvalidInput(name + ":" + std::to_string(line) + ": OFF " + item("vertex", i) + ": '" +
                                   std::string(t.substr(0, 40)) + "' is not a finite number");
        }
        rest_of_line();  // colours, texture coordinates
    }
    for (std::uint32_t i = 0; i < faces; ++i) {
        const double corners = whole("face", i, line);
        corners_of(line, i, corners);
        for (double k = 0; k < corners; ++k)
            if (whole("face", i, line) >= vertices)
                throw InvalidInput(name + ":" + std::to_string(line) + ": OFF " + item("face", i) +
                                   " names a vertex past the " + std::to_string(vertices) +
                                   " declared (vertices are numbered from 0)");
        if (h.colours) {
            rest_of_line();
        } else if (li < lines.size() &&
                   lines[li].first.find_first_not_of(" \t\r\f\v", ci) != std::string_view::npos) {
            // OpenMesh would take a face colour for the next face's corner count
            throw InvalidInput(name + ":" + std::to_string(line) + ": OFF " + item("face", i) +
                               ": values after its corners (face colours need the header COFF)");
        }
    }
    if (h.needs_clean_copy)
        for (const auto& [l, n] : lines) {
            const std::size_t from = l.find_first_not_of(" \t\r\f\v"), to = l.find_last_not_of(" \t\r\f\v");
            h.clean_text.append(l.substr(from, to + 1 - from)).push_back('\n');
        }
    return h;
}

// The triangle count a binary STL header declares, checked against the limits before OpenMesh
// reserves room for them (a header may declare billions) and against the file's size. An ASCII
// STL is bounded by its size.
void check_binary_stl(const std::filesystem::path& file, const std::string& name) {
    std::ifstream in(file, std::ios::binary);
    char header[84] = {};
    if (!in || !in.read(header, sizeof header)) return;  // OpenMesh reports it
    if (std::string_view(header, 5) == "solid") return;
    std::uint32_t triangles = 0;
    std::memcpy(&triangles, header + 80, sizeof triangles);
    check_limit(Limit::MeshVertices, 3.0 * triangles, name);
    check_limit(Limit::MeshFaces, triangles, name);
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (!ec && size < 84 + 50ull * triangles)
        throw IoError(name + ": binary STL declares " + std::to_string(triangles) + " triangles but holds " +
                      std::to_string((size - 84) / 50));
}

}  // namespace

LengthUnit parse_unit(const std::string& name) {
    static const std::map<std::string, double> units = {
        {"mm", 1.0}, {"cm", 10.0}, {"dm", 100.0}, {"m", 1000.0}, {"in", 25.4}};
    auto it = units.find(name);
    if (it == units.end())
        throw InvalidInput("unit: '" + name + "' is not a length unit (expected mm, cm, dm, m or in)");
    return LengthUnit{it->first, it->second};
}

namespace {

// Reads `file` (a plain mesh file) and names it `name` in errors and in Mesh::source.
Mesh read_plain_mesh(const std::filesystem::path& file, const std::string& name, const std::string& ext,
                     const LengthUnit& unit) {
    if (!is_mesh_ext(ext))
        throw IoError(name + ": unsupported mesh format '" + ext +
                      "' (expected .obj, .ply, .off or .stl, optionally gzip-compressed as .obj.gz ...)");
    if (ext == ".obj") check_obj_syntax(file, name);
    if (ext == ".ply") check_ply(file, name);
    if (ext == ".stl") check_binary_stl(file, name);
    if (ext == ".off") {
        // a text OFF file with '#' comments or blank lines is read from check_off's clean copy
        // (OpenMesh takes a comment for data and the first line, blank or not, for the header)
        if (auto off = check_off(file, name); off.needs_clean_copy) {
            static std::atomic<unsigned> stripped{0};
            TemporaryFile tmp(std::filesystem::temp_directory_path() / ("oris-off-" + std::to_string(::getpid()) +
                                                                        "-" + std::to_string(stripped++) + ".tmp"),
                              ".off");
            {
                std::ofstream out(tmp.path(), std::ios::binary);
                out << off.clean_text;
                if (!out.flush()) throw IoError(tmp.path().string() + ": cannot write a temporary file");
            }
            return read_plain_mesh(tmp.path(), name, ext, unit);
        }
    }

    OMesh om;
    OpenMesh::IO::Options opt;
    // OpenMesh prints warnings about skipped lines to its own log stream; we check results instead.
    omerr().disable();
    omlog().disable();
    const bool ok = OpenMesh::IO::read_mesh(om, file.string(), opt);
    if (!ok) throw IoError(name + ": cannot parse mesh file");
    if (om.n_vertices() == 0) throw IoError(name + ": mesh has no vertices");
    if (om.n_faces() == 0) throw InvalidInput(name + ": mesh has no faces");
    if (ext == ".obj") {
        const long declared = declared_obj_vertices(file);
        // OpenMesh appends copies of vertices that make a face non-manifold; the original ones
        // keep their order, so only fewer vertices than declared is an error.
        if (static_cast<long>(om.n_vertices()) < declared)
            throw IoError(name + ": read " + std::to_string(om.n_vertices()) +
                          " vertices but the file declares " + std::to_string(declared));
    }

    Mesh mesh;
    mesh.unit = unit;
    mesh.source = name;
    mesh.positions.reserve(om.n_vertices());
    for (auto vh : om.vertices()) {
        const auto& p = om.point(vh);
        const glm::dvec3 q(p[0] * unit.mm, p[1] * unit.mm, p[2] * unit.mm);
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
            throw InvalidInput(name + ": vertex " + std::to_string(vh.idx()) +
                               " has a non-finite coordinate");
        mesh.positions.push_back(q);
    }
    mesh.faces.reserve(om.n_faces());
    for (auto fh : om.faces()) {
        std::vector<int> f;
        for (auto vh : om.fv_range(fh)) f.push_back(vh.idx());
        mesh.faces.push_back(std::move(f));
    }
    return mesh;
}

// A .gz mesh is inflated into a temporary file of the inner extension, read, and removed.
void gunzip_to(const std::filesystem::path& gz, const std::filesystem::path& out) {
    gzFile in = gzopen(gz.string().c_str(), "rb");
    if (!in) throw IoError(gz.string() + ": cannot open");
    std::ofstream os(out, std::ios::binary);
    if (!os) {
        gzclose(in);
        throw IoError(out.string() + ": cannot write a temporary file");
    }
    std::vector<char> buf(1 << 16);
    double inflated = 0;
    for (;;) {
        const int n = gzread(in, buf.data(), static_cast<unsigned>(buf.size()));
        if (n < 0) {
            int code = 0;
            const std::string why = gzerror(in, &code);
            gzclose(in);
            throw IoError(gz.string() + ": not a valid gzip file (" + why + ")");
        }
        if (n == 0) break;
        inflated += n;
        if (!(inflated <= static_cast<double>(limit(Limit::FileBytes)))) gzclose(in);
        check_limit(Limit::FileBytes, inflated, gz.string() + ": inflated");
        os.write(buf.data(), n);
    }
    int code = Z_OK;
    const std::string why = gzerror(in, &code);
    gzclose(in);
    if (code != Z_OK && code != Z_STREAM_END)
        throw IoError(gz.string() + ": truncated or damaged gzip file (" + why + ")");
    if (!os.flush()) throw IoError(out.string() + ": cannot write a temporary file");
}

}  // namespace

Mesh read_mesh(const std::filesystem::path& path, const LengthUnit& unit) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw IoError(path.string() + ": no such mesh file");
    if (lower_extension(path) != ".gz") return read_plain_mesh(path, path.string(), lower_extension(path), unit);
    const std::string inner = lower_extension(path.stem());
    if (!is_mesh_ext(inner))
        throw IoError(path.string() + ": a compressed mesh must be named <name>.obj.gz, .ply.gz, .off.gz or .stl.gz");
    static std::atomic<unsigned> counter{0};  // one temporary name per call, also across threads
    TemporaryFile tmp(fs::temp_directory_path() / ("oris-mesh-" + std::to_string(::getpid()) + "-" +
                                                    std::to_string(counter++) + ".tmp"),
                      inner);
    gunzip_to(path, tmp.path());
    return read_plain_mesh(tmp.path(), path.string(), inner, unit);
}

void write_mesh(const std::filesystem::path& path,
                const Mesh& mesh,
                const std::vector<glm::dvec3>& positions) {
    const std::string ext = lower_extension(path);
    if (!is_mesh_ext(ext))
        throw InvalidInput(path.string() + ": not a mesh format (expected .obj, .ply, .off or .stl)");
    if (positions.size() != mesh.positions.size())
        throw InvalidInput(path.string() + ": " + std::to_string(positions.size()) +
                           " positions for a mesh of " + std::to_string(mesh.positions.size()) +
                           " vertices");
    OMesh om;
    std::vector<OMesh::VertexHandle> vh;
    vh.reserve(positions.size());
    const double inv = 1.0 / mesh.unit.mm;
    for (const auto& p : positions) vh.push_back(om.add_vertex(OMesh::Point(p.x * inv, p.y * inv, p.z * inv)));
    omerr().disable();
    for (const auto& f : mesh.faces) {
        std::vector<OMesh::VertexHandle> fv;
        for (int v : f) fv.push_back(vh[static_cast<std::size_t>(v)]);
        om.add_face(fv);  // a face OpenMesh refuses (non-manifold) is reported below
    }
    if (om.n_faces() != mesh.faces.size())
        throw IoError(path.string() + ": " + std::to_string(mesh.faces.size() - om.n_faces()) +
                      " faces are non-manifold and cannot be written");
    replace_file_atomically(path, [&](const std::filesystem::path& tmp) {
        OpenMesh::IO::Options opt;
        opt += OpenMesh::IO::Options::Binary;  // PLY/STL binary; OBJ and OFF ignore it
        if (lower_extension(tmp) == ".obj" || lower_extension(tmp) == ".off") opt = OpenMesh::IO::Options();
        if (!OpenMesh::IO::write_mesh(om, tmp.string(), opt, 10))
            throw IoError(path.string() + ": cannot write mesh");
    });
}

std::vector<std::array<int, 3>> triangulate(const Mesh& mesh) {
    std::vector<std::array<int, 3>> tris;
    tris.reserve(mesh.faces.size() * 2);
    for (const auto& f : mesh.faces)
        for (std::size_t k = 1; k + 1 < f.size(); ++k) tris.push_back({f[0], f[k], f[k + 1]});
    return tris;
}

std::vector<std::array<int, 2>> unique_edges(const Mesh& mesh) {
    std::vector<std::array<int, 2>> e;
    for (const auto& f : mesh.faces)
        for (std::size_t k = 0; k < f.size(); ++k) {
            int a = f[k], b = f[(k + 1) % f.size()];
            if (a > b) std::swap(a, b);
            e.push_back({a, b});
        }
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    return e;
}

Mesh subdivide_midpoint(const Mesh& mesh) {
    Mesh out;
    out.unit = mesh.unit;
    out.source = mesh.source + " (subdivided)";
    out.positions = mesh.positions;
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
        auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        const int id = static_cast<int>(out.positions.size());
        out.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
        mid.emplace(key, id);
        return id;
    };
    for (const auto& t : triangulate(mesh)) {
        const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
        out.faces.push_back({t[0], ab, ca});
        out.faces.push_back({ab, t[1], bc});
        out.faces.push_back({ca, bc, t[2]});
        out.faces.push_back({ab, bc, ca});
    }
    return out;
}

}  // namespace oris::rig
