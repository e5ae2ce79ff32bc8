#pragma once
// Validation of a parsed glTF document before any of its data is used, in the spirit of the
// Khronos glTF validator, plus typed reads of accessors that validation has already cleared.
// Private to the renderer: tinygltf types never appear in a public header.
#include <tiny_gltf.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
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

// Reads the elements of a validated accessor: as floats, with the glTF normalization rules for
// normalized integer components, or as unsigned integer indices. An accessor without a
// bufferView reads as zeros. Reads do not allocate and may run on many threads at once.
class AccessorReader {
public:
    AccessorReader(const tinygltf::Model& model, int accessorIndex);

    std::size_t count() const { return count_; }
    int components() const { return components_; }
    // Element `element`'s components (< count) into out[0 .. components()).
    void floats(std::size_t element, float* out) const {
        if (start_ == nullptr) {
            std::fill(out, out + components_, 0.0f);
            return;
        }
        // Past the null check: an offset from null (no bufferView) is undefined behaviour.
        const unsigned char* at = start_ + element * stride_;
        if (componentType_ == TINYGLTF_COMPONENT_TYPE_FLOAT) {
            std::memcpy(out, at, sizeof(float) * std::size_t(components_));
        } else {
            for (int c = 0; c < components_; ++c) out[c] = convert(at + c * componentSize_);
        }
    }
    // Element `element` (< count) of a scalar unsigned integer accessor.
    std::uint32_t index(std::size_t element) const {
        if (start_ == nullptr) return 0;
        const unsigned char* at = start_ + element * stride_;
        switch (componentSize_) {
            case 1:
                return *at;
            case 2: {
                std::uint16_t value;
                std::memcpy(&value, at, sizeof value);
                return value;
            }
            default: {
                std::uint32_t value;
                std::memcpy(&value, at, sizeof value);
                return value;
            }
        }
    }

private:
    float convert(const unsigned char* component) const;

    const unsigned char* start_ = nullptr;
    std::uint64_t stride_ = 0;
    std::uint64_t componentSize_ = 0;
    std::size_t count_ = 0;
    int components_ = 0;
    int componentType_ = 0;
    bool normalized_ = false;
};

}  // namespace flypath::gltf
