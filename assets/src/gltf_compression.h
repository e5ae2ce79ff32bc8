#pragma once
// Compressed glTF geometry: KHR_draco_mesh_compression (decoded with Draco) and
// EXT_meshopt_compression (decoded with meshoptimizer), in two steps around tinygltf's parse.
// prepareCompressed reads the extensions from the document's JSON and rewrites what tinygltf
// cannot parse (placeholder buffers without data, Draco primitives whose index accessor has no
// bufferView); decodeCompressed then decodes into new buffers and points the bufferViews and
// accessors at them, so that validation and reading treat the result as an uncompressed file.
// Every decoded size is checked against the file's own declarations and the loader's limits
// before anything is allocated. Private to the assets module.
#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"

namespace flypath::gltf {

struct MeshoptView {
    enum class Mode { Attributes, Triangles, Indices };
    enum class Filter { None, Octahedral, Quaternion, Exponential };
    int view = -1;
    int buffer = -1;  // the buffer holding the compressed bytes
    std::uint64_t byteOffset = 0;
    std::uint64_t byteLength = 0;
    std::uint64_t byteStride = 0;
    std::uint64_t count = 0;
    Mode mode = Mode::Attributes;
    Filter filter = Filter::None;
};

struct DracoPrimitive {
    int mesh = -1;
    int primitive = -1;
    int bufferView = -1;
    int indices = -1;                         // the primitive's index accessor, or -1
    std::map<std::string, int> attributeIds;  // glTF semantic -> Draco attribute unique id
};

struct CompressionPlan {
    std::vector<MeshoptView> meshoptViews;
    std::set<int> placeholderBuffers;  // meshopt fallback buffers: never read
    std::vector<DracoPrimitive> dracoPrimitives;

    bool empty() const { return meshoptViews.empty() && dracoPrimitives.empty(); }
};

// Reads the compression extensions of a schema-checked document and rewrites it for tinygltf;
// `modified` is set when the JSON changed.
Expected<CompressionPlan> prepareCompressed(nlohmann::json& document, bool binary,
                                            const std::string& fileLabel, bool& modified);

// Decodes what the plan lists into `model` (tinygltf's parse of the prepared JSON).
Status decodeCompressed(tinygltf::Model& model, const CompressionPlan& plan,
                        const std::string& fileLabel, const GltfLoadOptions& options);

}  // namespace flypath::gltf
