#pragma once
// The pieces of KHR_draco_mesh_compression and EXT_meshopt_compression documents, made with the
// libraries' own encoders, for the glTF tests and the fuzzers' compressed seeds
// (fuzz/compressed_seeds.cpp). Header-only, like gltf_builder.h.
#include <draco/core/draco_types.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "support/gltf_builder.h"

namespace flypath::testing {

// Adds a Draco attribute of `components` values of `dataType` per point, point v's values at
// `values` + v * `pointBytes` (the mesh's num_points() of them); the attribute.
inline draco::PointAttribute* addDracoAttribute(draco::Mesh& mesh,
                                                draco::GeometryAttribute::Type type, int components,
                                                draco::DataType dataType, bool normalized,
                                                const void* values, std::size_t pointBytes) {
    draco::GeometryAttribute attribute;
    attribute.Init(type, nullptr, components, dataType, normalized,
                   draco::DataTypeLength(dataType) * components, 0);
    const int points = int(mesh.num_points());
    draco::PointAttribute* added = mesh.attribute(mesh.AddAttribute(attribute, true, points));
    for (int v = 0; v < points; ++v) {
        added->SetAttributeValue(draco::AttributeValueIndex(v),
                                 static_cast<const char*>(values) + std::size_t(v) * pointBytes);
    }
    return added;
}

// Adds the triangles of a triangle list to a Draco mesh.
inline void addDracoFaces(draco::Mesh& mesh, const std::vector<std::uint32_t>& indices) {
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        draco::Mesh::Face face;
        for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(indices[i + k]);
        mesh.AddFace(face);
    }
}

// Adds a bufferView whose data is meshopt-compressed into buffer 0, with its uncompressed
// layout in the fallback buffer 1 (which has no data) at `fallbackOffset`, which it advances.
inline int addMeshoptView(GltfBuilder& builder, const std::vector<unsigned char>& compressed,
                          std::size_t count, std::size_t stride, const char* mode,
                          const char* filter, bool attributes, std::size_t& fallbackOffset) {
    const std::size_t offset = builder.append(compressed.data(), compressed.size());
    nlohmann::json extension = {
        {"buffer", 0},          {"byteOffset", offset}, {"byteLength", compressed.size()},
        {"byteStride", stride}, {"count", count},       {"mode", mode}};
    if (filter != nullptr) extension["filter"] = filter;
    nlohmann::json view = {{"buffer", 1},
                           {"byteOffset", fallbackOffset},
                           {"byteLength", count * stride},
                           {"extensions", {{"EXT_meshopt_compression", extension}}}};
    if (attributes) view["byteStride"] = stride;
    fallbackOffset += (count * stride + 3) / 4 * 4;
    builder.document["bufferViews"].push_back(view);
    return int(builder.document["bufferViews"].size()) - 1;
}

// `count` vertices of `stride` bytes, meshopt's vertex codec.
inline std::vector<unsigned char> meshoptVertices(const void* data, std::size_t count,
                                                  std::size_t stride) {
    std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(count, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), data, count, stride));
    return out;
}

// A triangle list, as meshopt's TRIANGLES codec or (triangles false) its INDICES codec.
inline std::vector<unsigned char> meshoptIndices(const std::vector<std::uint32_t>& indices,
                                                 std::size_t vertices, bool triangles) {
    std::vector<unsigned char> out;
    if (triangles) {
        out.resize(meshopt_encodeIndexBufferBound(indices.size(), vertices));
        out.resize(
            meshopt_encodeIndexBuffer(out.data(), out.size(), indices.data(), indices.size()));
    } else {
        out.resize(meshopt_encodeIndexSequenceBound(indices.size(), vertices));
        out.resize(
            meshopt_encodeIndexSequence(out.data(), out.size(), indices.data(), indices.size()));
    }
    return out;
}

}  // namespace flypath::testing
