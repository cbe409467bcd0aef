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

bool has_off_comments(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    for (std::string line; std::getline(in, line);)
        if (line.find('#') != std::string::npos) return true;
    return false;
}

// The vertex and face counts a PLY, OFF or binary STL header declares, checked against the limits
// before OpenMesh reserves room for them (a header may declare billions).
void check_declared_counts(const std::filesystem::path& file, const std::string& name, const std::string& ext) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return;  // OpenMesh reports it
    auto check = [&](double vertices, double faces) {
        check_limit(Limit::MeshVertices, vertices, name);
        check_limit(Limit::MeshFaces, faces, name);
    };
    if (ext == ".ply") {
        // The header is checked line by line: OpenMesh's PLY reader loops for ever on some
        // malformed headers (an `element` line without a count; fuzz_mesh_ply).
        auto bad = [&](int line_no, const std::string& what) {
            throw InvalidInput(name + ":" + std::to_string(line_no) + ": PLY header: " + what);
        };
        const auto is_type = [](const std::string& t) {
            for (const char* k : {"char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8",
                                  "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"})
                if (t == k) return true;
            return false;
        };
        std::string line;
        int line_no = 0;
        bool ended = false;
        while (!ended && line_no < 1000 && std::getline(in, line)) {
            ++line_no;
            if (!line.empty() && line.back() == '\r') line.pop_back();
            std::istringstream ss(line);
            std::string tag;
            ss >> tag;
            if (line_no == 1) {
                if (tag != "ply") return;  // not a PLY file at all: OpenMesh refuses it (IoError)
                continue;
            }
            if (tag == "end_header") {
                ended = true;
            } else if (tag == "format") {
                std::string f, version;
                if (!(ss >> f >> version) || (f != "ascii" && f != "binary_little_endian" && f != "binary_big_endian"))
                    bad(line_no, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            } else if (tag == "element") {
                std::string element, rest;
                double count = 0;
                if (!(ss >> element >> count) || count < 0 || (ss >> rest))
                    bad(line_no, "expected 'element NAME COUNT'");
                if (element == "vertex") check(count, 0);
                if (element == "face") check(0, count);
            } else if (tag == "property") {
                std::string type, a, b, prop_name;
                if (!(ss >> type)) bad(line_no, "expected 'property TYPE NAME'");
                const bool ok = type == "list" ? (ss >> a >> b >> prop_name) && is_type(a) && is_type(b)
                                               : (ss >> prop_name) && is_type(type);
                if (!ok) bad(line_no, "expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
            } else if (tag != "comment" && tag != "obj_info" && !tag.empty()) {
                bad(line_no, "unknown keyword '" + tag.substr(0, 40) + "'");
            }
        }
        if (line_no == 0) return;  // empty: OpenMesh reports it
        if (!ended) bad(line_no, "no end_header");
    } else if (ext == ".off") {
        // OpenMesh's OFF reader misreads anything irregular (a comment line is taken for data, a
        // bad header takes seconds to refuse): the header is checked here, and comments are
        // stripped before OpenMesh sees the file (read_plain_mesh).
        std::string line;
        int line_no = 0, seen = 0;
        while (std::getline(in, line)) {
            ++line_no;
            if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
            std::istringstream ss(line);
            std::vector<std::string> toks;
            for (std::string t; ss >> t;) toks.push_back(t);
            if (toks.empty()) continue;
            if (seen++ == 0 && toks[0].size() >= 3 && toks[0].compare(toks[0].size() - 3, 3, "OFF") == 0) {
                toks.erase(toks.begin());
                if (toks.empty()) continue;
                if (toks[0] == "BINARY") return;  // binary OFF: counts follow as integers
            }
            double vertices = -1, faces = -1;
            auto number = [](const std::string& t, double& v) {
                char* end = nullptr;
                v = std::strtod(t.c_str(), &end);
                return end && *end == '\0' && v >= 0 && v == std::floor(v);
            };
            if (toks.size() < 2 || !number(toks[0], vertices) || !number(toks[1], faces))
                throw IoError(name + ":" + std::to_string(line_no) +
                              ": expected the OFF counts 'vertices faces edges', got '" + line + "'");
            check(vertices, faces);
            return;
        }
        throw IoError(name + ": no OFF header (expected 'OFF' and the counts 'vertices faces edges')");
    } else if (ext == ".stl") {
        char header[84] = {};
        if (!in.read(header, sizeof header)) return;
        if (std::string_view(header, 5) == "solid") return;  // ASCII: bounded by the file's size
        std::uint32_t triangles = 0;
        std::memcpy(&triangles, header + 80, sizeof triangles);
        check(3.0 * triangles, triangles);
        std::error_code ec;
        const auto size = std::filesystem::file_size(file, ec);
        if (!ec && size < 84 + 50ull * triangles)
            throw IoError(name + ": binary STL declares " + std::to_string(triangles) + " triangles but holds " +
                          std::to_string((size - 84) / 50));
    }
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
    else check_declared_counts(file, name, ext);
    if (ext == ".off" && has_off_comments(file)) {
        // an OFF file with '#' comments is read from a copy without them (OpenMesh takes them for data)
        static std::atomic<unsigned> stripped{0};
        TemporaryFile tmp(std::filesystem::temp_directory_path() / ("oris-off-" + std::to_string(::getpid()) + "-" +
                                                                    std::to_string(stripped++) + ".tmp"),
                          ".off");
        {
            std::ifstream in(file, std::ios::binary);
            std::ofstream out(tmp.path(), std::ios::binary);
            for (std::string line; std::getline(in, line);) out << line.substr(0, line.find('#')) << '\n';
            if (!out.flush()) throw IoError(tmp.path().string() + ": cannot write a temporary file");
        }
        return read_plain_mesh(tmp.path(), name, ext, unit);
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
