#pragma once
//! \file Face meshes: read and write OBJ, PLY, OFF and STL through OpenMesh, in a stated unit.
//!
//! Inside oris every length is in millimetres. A mesh remembers the unit it was read in, so a
//! posed mesh is written back in that unit with the input's vertex order (vertices added by the
//! lip cut come after the original ones).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace oris::rig {

//! Length units a mesh file may be in. Parsed from "mm", "cm", "dm", "m", "in".
struct LengthUnit {
    std::string name = "cm";
    double mm = 10.0;  //!< millimetres per unit
};
//! \throw oris::InvalidInput naming the value and the allowed ones.
LengthUnit parse_unit(const std::string& name);

//! A polygon mesh in millimetres. Faces are vertex index lists (triangles and quads kept).
struct Mesh {
    std::vector<glm::dvec3> positions;    //!< #V, mm
    std::vector<std::vector<int>> faces;  //!< #F polygons, counter-clockwise seen from outside
    LengthUnit unit;                      //!< the unit of the file it came from
    std::string source;                   //!< the path it was read from (for messages)

    int vertex_count() const { return static_cast<int>(positions.size()); }
    int face_count() const { return static_cast<int>(faces.size()); }
};

//! Reads a mesh file (OBJ, PLY, OFF, STL by extension) and converts it to millimetres.
//! Vertex order is the file's order.
//! \throw oris::IoError when the file is missing, unreadable or malformed (naming the path);
//!        oris::InvalidInput when it has no faces or a face references a missing vertex.
Mesh read_mesh(const std::filesystem::path& path, const LengthUnit& unit);

//! Writes `positions` (mm) with `mesh`'s faces in `mesh.unit`, atomically. The format comes from
//! the extension (obj, ply, off, stl).
//! \throw oris::IoError when the file cannot be written; oris::InvalidInput when positions has
//!        the wrong size or the extension is not a mesh format.
void write_mesh(const std::filesystem::path& path,
                const Mesh& mesh,
                const std::vector<glm::dvec3>& positions);

//! The mesh's faces split into triangles (fans), for rendering and closest-point queries.
std::vector<std::array<int, 3>> triangulate(const Mesh& mesh);

//! Undirected edges of the mesh, each once (a < b).
std::vector<std::array<int, 2>> unique_edges(const Mesh& mesh);

//! Loop-free 1-to-4 subdivision (each triangle split at its edge midpoints), for building large
//! benchmark meshes from a real face. Returns a triangle mesh with the same unit.
Mesh subdivide_midpoint(const Mesh& mesh);

}  // namespace oris::rig
