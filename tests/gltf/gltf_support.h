#pragma once
// Reading a .glb back with tinygltf (Debian's libtinygltf-dev): accessors as floats, sparse
// accessors applied, the target names of mesh.extras.

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace oris::test {

inline tinygltf::Model load_glb(const std::string& path) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    if (!loader.LoadBinaryFromFile(&model, &err, &warn, path)) throw std::runtime_error(path + ": " + err);
    return model;
}

inline int components(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: throw std::runtime_error("unexpected accessor type");
    }
}

// The bytes of buffer view `v` from `offset`.
inline const unsigned char* view_data(const tinygltf::Model& m, int v, std::size_t offset) {
    const auto& bv = m.bufferViews.at(static_cast<std::size_t>(v));
    return m.buffers.at(static_cast<std::size_t>(bv.buffer)).data.data() + bv.byteOffset + offset;
}

//! A float accessor as count * components floats: zeros where it has no buffer view, then the
//! sparse values put in at their indices.
inline std::vector<float> read_floats(const tinygltf::Model& m, int index) {
    const auto& a = m.accessors.at(static_cast<std::size_t>(index));
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) throw std::runtime_error("not a float accessor");
    const std::size_t k = static_cast<std::size_t>(components(a.type));
    std::vector<float> out(a.count * k, 0.0f);
    if (a.bufferView >= 0) std::memcpy(out.data(), view_data(m, a.bufferView, a.byteOffset), out.size() * 4);
    if (a.sparse.isSparse) {
        const auto n = static_cast<std::size_t>(a.sparse.count);
        const unsigned char* idx = view_data(m, a.sparse.indices.bufferView, static_cast<std::size_t>(a.sparse.indices.byteOffset));
        const unsigned char* val = view_data(m, a.sparse.values.bufferView, static_cast<std::size_t>(a.sparse.values.byteOffset));
        for (std::size_t i = 0; i < n; ++i) {
            std::size_t at = 0;
            if (a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
                std::uint16_t s;
                std::memcpy(&s, idx + 2 * i, 2);
                at = s;
            } else {
                std::uint32_t s;
                std::memcpy(&s, idx + 4 * i, 4);
                at = s;
            }
            std::memcpy(out.data() + at * k, val + i * k * 4, k * 4);
        }
    }
    return out;
}

inline std::vector<std::string> target_names(const tinygltf::Model& m) {
    std::vector<std::string> out;
    const auto& names = m.meshes.at(0).extras.Get("targetNames");
    for (std::size_t i = 0; i < names.ArrayLen(); ++i) out.push_back(names.Get(static_cast<int>(i)).Get<std::string>());
    return out;
}

}  // namespace oris::test
