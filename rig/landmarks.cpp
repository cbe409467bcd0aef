#include "rig/landmarks.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "rig/vocab/errors.h"
#include "rig/vocab/json_io.h"

namespace oris::rig {

void validate_landmarks(const Landmarks& lm, int vertex_count, const std::string& where) {
    for (int i = 0; i < lm68::kCount; ++i) {
        const int v = lm[i];
        if (v < -1 || v >= vertex_count)
            throw InvalidInput(where + ": vertices[" + std::to_string(i) + "]: index " +
                               std::to_string(v) + " is out of range (mesh has " +
                               std::to_string(vertex_count) + " vertices; -1 marks an absent point)");
    }
    std::string missing;
    for (int p : lm68::kRequired)
        if (!lm.has(p)) missing += (missing.empty() ? "" : ", ") + std::to_string(p);
    if (!missing.empty())
        throw InvalidInput(where + ": vertices: required landmark(s) " + missing +
                           " are absent (mouth 48-67, eye corners 36/39/42/45, nose 27-35 and chin 8 "
                           "are required)");
}

Landmarks read_landmarks(const std::filesystem::path& path, int vertex_count) {
    const std::string where = path.string();
    nlohmann::json j = jsonio::read_file(path, "landmark file");
    if (!j.is_object()) throw InvalidInput(where + ": expected a JSON object");
    if (!j.contains("scheme") || !j["scheme"].is_string() || j["scheme"] != "ibug68")
        throw InvalidInput(where + ": scheme: expected \"ibug68\"");
    if (!j.contains("vertices") || !j["vertices"].is_array())
        throw InvalidInput(where + ": vertices: expected an array of 68 vertex indices");
    const auto& arr = j["vertices"];
    if (arr.size() != lm68::kCount)
        throw InvalidInput(where + ": vertices: expected 68 indices, got " + std::to_string(arr.size()));
    Landmarks lm;
    for (int i = 0; i < lm68::kCount; ++i) {
        const auto& v = arr[static_cast<std::size_t>(i)];
        if (!v.is_number_integer() || v.get<std::int64_t>() < -1 ||
            v.get<std::int64_t>() > std::numeric_limits<int>::max())  // not cut down to an int
            throw InvalidInput(where + ": vertices[" + std::to_string(i) + "]: expected an integer vertex index, got " +
                               v.dump().substr(0, 40));
        lm.vertex[static_cast<std::size_t>(i)] = v.get<int>();
    }
    validate_landmarks(lm, vertex_count, where);
    return lm;
}

}  // namespace oris::rig
