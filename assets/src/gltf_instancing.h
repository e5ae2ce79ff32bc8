#pragma once
// EXT_mesh_gpu_instancing (what `gltfpack -mi` writes): a node's mesh drawn once per element of
// its TRANSLATION, ROTATION and SCALE accessors, each instance at node * T * R * S.
#include <tiny_gltf.h>

#include <cstddef>
#include <glm/glm.hpp>
#include <optional>
#include <string>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"

namespace flypath::gltf {

struct Instancing {
    int translation = -1;  // accessor indices, -1 when absent
    int rotation = -1;
    int scale = -1;
    std::size_t count = 0;  // instances
};

// The node's instancing, when it has the extension with at least one attribute. Valid after
// checkInstancing passed.
std::optional<Instancing> instancingOf(const tinygltf::Model& model, const tinygltf::Node& node);

// The extension's attributes on node `label`: accessors in range, of the types the extension
// allows, one count, finite values and unit rotations, and instances times the mesh's
// triangles within options.maxTriangles. Run after the accessors are validated.
Status checkInstancing(const tinygltf::Model& model, const tinygltf::Node& node,
                       const std::string& label, const std::string& fileLabel,
                       const GltfLoadOptions& options);

// Instance `i`'s transform within its node.
glm::dmat4 nodeFromInstance(const tinygltf::Model& model, const Instancing& instancing,
                            std::size_t i);

}  // namespace flypath::gltf
