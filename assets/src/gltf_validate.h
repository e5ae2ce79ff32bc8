#pragma once
// Validation of a parsed glTF document before any of its data is used, in the spirit of the
// Khronos glTF validator, plus typed reads of accessors that validation has already cleared.
// Private to the renderer: tinygltf types never appear in a public header.
#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"

namespace flypath::gltf {

// Bytes in one component (0 for a component type glTF 2.0 does not allow).
std::uint64_t componentByteSize(int componentType);
// Components in one element of an accessor type (0 for an unknown type).
int componentCount(int accessorType);
// Bytes in one element, including the column padding glTF requires for small matrices.
std::uint64_t elementByteSize(int componentType, int accessorType);

// The extensions flypath implements, so that a file may list them in extensionsRequired.
bool isSupportedRequiredExtension(const std::string& name);

// Checks everything geometry depends on: buffers, bufferViews, accessors (ranges, types,
// values), meshes and primitives, the node graph and scenes, and the limits in `options`.
// `fileLabel` starts every message. Problems that only affect materials are not errors here.
Status validateModel(const tinygltf::Model& model, const std::string& fileLabel,
                     const GltfLoadOptions& options);

// The root nodes whose subtrees are loaded: the default scene's nodes, or every parentless
// node when the file names no default scene. Valid only after validateModel succeeded.
std::vector<int> rootNodes(const tinygltf::Model& model);

// Reads a validated accessor as floats, `count * componentCount` of them, applying the glTF
// normalization rules for normalized integer components. An accessor without a bufferView
// reads as zeros.
std::vector<float> readFloats(const tinygltf::Model& model, int accessorIndex);
// The same for the elements `which` only (each < count), in that order.
std::vector<float> readFloats(const tinygltf::Model& model, int accessorIndex,
                              const std::vector<std::uint32_t>& which);
// Reads a validated scalar integer accessor (indices).
std::vector<std::uint32_t> readIndices(const tinygltf::Model& model, int accessorIndex);

}  // namespace flypath::gltf
