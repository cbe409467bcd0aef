#pragma once
//! \file Landmark files: which mesh vertex stands for each point of the 68-point iBUG scheme.
//!
//! Format (JSON): {"scheme": "ibug68", "vertices": [68 zero-based vertex indices, -1 if absent]}

#include <array>
#include <filesystem>
#include <string>

#include "rig/vocab/landmarks68.h"

namespace oris::rig {

struct Landmarks {
    std::array<int, lm68::kCount> vertex{};  //!< -1 where a point is absent
    bool has(int point) const { return vertex[static_cast<std::size_t>(point)] >= 0; }
    int operator[](int point) const { return vertex[static_cast<std::size_t>(point)]; }
};

//! Reads and checks a landmark file against a mesh of `vertex_count` vertices.
//! \throw oris::IoError for an unreadable file or bad JSON; oris::InvalidInput naming the field
//!        for a wrong scheme, a wrong count, an index out of range, or a missing required point
//!        (mouth 48-67, eye corners 36/39/42/45, nose 27-35, chin 8).
Landmarks read_landmarks(const std::filesystem::path& path, int vertex_count);

//! Checks indices and required points; `where` prefixes messages. \throw oris::InvalidInput
void validate_landmarks(const Landmarks& lm, int vertex_count, const std::string& where);

}  // namespace oris::rig
