#include "gltf_validate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <type_traits>

#include "gltf_instancing.h"

namespace flypath::gltf {
namespace {

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
// Elements a parallel scan of an accessor gives each task at least.
constexpr std::size_t kParallelGrain = 1 << 14;

// glTF's component types: name and size in bytes (0: not allowed in glTF 2.0 accessors).
struct ComponentType {
    int type;
    const char* name;
    std::uint64_t bytes;
};
constexpr ComponentType kComponentTypes[] = {
    {kByte, "byte", 1},
    {kUnsignedByte, "unsigned byte", 1},
    {kShort, "short", 2},
    {kUnsignedShort, "unsigned short", 2},
    {TINYGLTF_COMPONENT_TYPE_INT, "int", 0},
    {kUnsignedInt, "unsigned int", 4},
    {kFloat, "float", 4},
    {TINYGLTF_COMPONENT_TYPE_DOUBLE, "double", 0},
};

// glTF's accessor types: name and components per element.
struct AccessorType {
    int type;
    const char* name;
    int components;
};
constexpr AccessorType kAccessorTypes[] = {
    {TINYGLTF_TYPE_SCALAR, "SCALAR", 1}, {TINYGLTF_TYPE_VEC2, "VEC2", 2},
    {TINYGLTF_TYPE_VEC3, "VEC3", 3},     {TINYGLTF_TYPE_VEC4, "VEC4", 4},
    {TINYGLTF_TYPE_MAT2, "MAT2", 4},     {TINYGLTF_TYPE_MAT3, "MAT3", 9},
    {TINYGLTF_TYPE_MAT4, "MAT4", 16},
};

// The entry of `table` for `type`; nullptr when there is none.
template <class Entry, std::size_t N>
const Entry* entryFor(const Entry (&table)[N], int type) {
    for (const Entry& entry : table) {
        if (entry.type == type) return &entry;
    }
    return nullptr;
}

std::string componentTypeName(int componentType) {
    const ComponentType* entry = entryFor(kComponentTypes, componentType);
    return entry ? entry->name : "unknown";
}

std::string accessorTypeName(int accessorType) {
    const AccessorType* entry = entryFor(kAccessorTypes, accessorType);
    return entry ? entry->name : "unknown";
}

// Overflow-safe a + b and a * b: a file can put any 64-bit value in an offset or a count.
std::optional<std::uint64_t> checkedAdd(std::uint64_t a, std::uint64_t b) {
    std::uint64_t sum = 0;
    if (__builtin_add_overflow(a, b, &sum)) return std::nullopt;
    return sum;
}
std::optional<std::uint64_t> checkedMul(std::uint64_t a, std::uint64_t b) {
    std::uint64_t product = 0;
    if (__builtin_mul_overflow(a, b, &product)) return std::nullopt;
    return product;
}

std::string rangeText(std::uint64_t begin, std::optional<std::uint64_t> end) {
    return std::to_string(begin) + ".." + (end ? std::to_string(*end) : std::string("2^64+"));
}

bool allFinite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// Which attribute semantic an accessor is used as, so its messages can say so.
struct AccessorUse {
    std::string description;  // "POSITION of mesh 0 primitive 1"
};

class Validator {
public:
    Validator(const tinygltf::Model& model, const std::string& fileLabel,
              const GltfLoadOptions& options)
        : model_(model), fileLabel_(fileLabel), options_(options) {
        const auto& used = model.extensionsUsed;
        quantized_ = std::find(used.begin(), used.end(), "KHR_mesh_quantization") != used.end();
    }

    Status run() {
        if (auto s = checkAsset(); !s) return s;
        if (auto s = checkExtensions(); !s) return s;
        if (auto s = checkBufferViews(); !s) return s;
        if (auto s = collectAccessorUses(); !s) return s;
        if (auto s = checkAccessors(); !s) return s;
        if (auto s = checkPrimitives(); !s) return s;
        if (auto s = checkNodes(); !s) return s;
        return checkScenes();
    }

private:
    Error fail(const std::string& what) const { return Error::badInput(fileLabel_ + ": " + what); }

    std::string accessorLabel(std::size_t index) const {
        std::string label = "accessor " + std::to_string(index);
        auto it = uses_.find(index);
        if (it != uses_.end()) label += " (" + it->second.description + ")";
        return label;
    }

    Status checkAsset() const {
        const std::string& version = model_.asset.version;
        if (version.rfind("2.", 0) != 0) {
            return fail("asset.version is \"" + version + "\"; only glTF 2.0 is supported");
        }
        return {};
    }

    Status checkExtensions() const {
        for (const std::string& name : model_.extensionsRequired) {
            if (!isSupportedRequiredExtension(name)) {
                // Basis Universal (KTX2) textures have a decompressor that writes PNG.
                const std::string hint =
                    name == "KHR_texture_basisu"
                        ? "; `gltf-transform ktxdecompress IN OUT.glb` turns its KTX2 textures "
                          "into PNG"
                        : "";
                return fail("requires extension " + name +
                            ", which flypath does not support (extensionsRequired)" + hint);
            }
        }
        return {};
    }

    Status checkBufferViews() const {
        for (std::size_t i = 0; i < model_.bufferViews.size(); ++i) {
            const tinygltf::BufferView& view = model_.bufferViews[i];
            const std::string label = "bufferView " + std::to_string(i);
            if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size()) {
                return fail(label + " refers to buffer " + std::to_string(view.buffer) +
                            ", but there are " + std::to_string(model_.buffers.size()) +
                            " buffers");
            }
            if (view.byteLength < 1) return fail(label + " has byteLength 0");
            if (view.byteStride != 0 &&
                (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0)) {
                return fail(label + " has byteStride " + std::to_string(view.byteStride) +
                            " (must be a multiple of 4 in 4..252)");
            }
            const std::uint64_t bufferLength = model_.buffers[view.buffer].data.size();
            const auto end = checkedAdd(view.byteOffset, view.byteLength);
            if (!end || *end > bufferLength) {
                return fail(label + " covers bytes " + rangeText(view.byteOffset, end) +
                            " past the end of buffer " + std::to_string(view.buffer) + " (length " +
                            std::to_string(bufferLength) + ")");
            }
        }
        return {};
    }

    Status checkAccessorIndex(int index, const std::string& user) const {
        if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
            return fail(user + " refers to accessor " + std::to_string(index) + ", but there are " +
                        std::to_string(model_.accessors.size()) + " accessors");
        }
        return {};
    }

    // Range-checks every accessor index a mesh holds and remembers the first use of each.
    Status collectAccessorUses() {
        for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
            const auto& primitives = model_.meshes[m].primitives;
            for (std::size_t p = 0; p < primitives.size(); ++p) {
                const tinygltf::Primitive& primitive = primitives[p];
                const std::string where =
                    "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
                for (const auto& [semantic, accessor] : primitive.attributes) {
                    if (auto s = checkAccessorIndex(accessor, semantic + " of " + where); !s) {
                        return s;
                    }
                    uses_.emplace(accessor, AccessorUse{semantic + " of " + where});
                }
                if (primitive.indices >= 0) {
                    if (auto s = checkAccessorIndex(primitive.indices, "indices of " + where); !s) {
                        return s;
                    }
                    uses_.emplace(primitive.indices, AccessorUse{"indices of " + where});
                } else if (primitive.indices < -1) {
                    return fail(where + " has indices " + std::to_string(primitive.indices));
                }
                for (std::size_t t = 0; t < primitive.targets.size(); ++t) {
                    for (const auto& [semantic, accessor] : primitive.targets[t]) {
                        const std::string user =
                            semantic + " of morph target " + std::to_string(t) + " of " + where;
                        if (auto s = checkAccessorIndex(accessor, user); !s) return s;
                        uses_.emplace(accessor, AccessorUse{user});
                    }
                }
            }
        }
        return {};
    }

    Status checkAccessors() const {
        for (std::size_t i = 0; i < model_.accessors.size(); ++i) {
            if (auto s = checkAccessor(i); !s) return s;
        }
        return {};
    }

    Status checkAccessor(std::size_t index) const {
        const tinygltf::Accessor& accessor = model_.accessors[index];
        const std::string label = accessorLabel(index);
        const std::uint64_t componentSize = componentByteSize(accessor.componentType);
        if (componentSize == 0) {
            return fail(label + " has componentType " + std::to_string(accessor.componentType) +
                        " (" + componentTypeName(accessor.componentType) +
                        "), which glTF 2.0 does not allow");
        }
        if (componentCount(accessor.type) == 0) {
            return fail(label + " has an unknown type " + std::to_string(accessor.type));
        }
        if (accessor.count < 1) return fail(label + " has count 0");
        if (accessor.normalized &&
            (accessor.componentType == kFloat || accessor.componentType == kUnsignedInt)) {
            return fail(label + " is normalized but its components are " +
                        componentTypeName(accessor.componentType));
        }
        if (accessor.sparse.isSparse) {
            return fail(label + " is a sparse accessor, which flypath does not support");
        }
        const std::uint64_t elementSize = elementByteSize(accessor.componentType, accessor.type);
        if (accessor.bufferView < 0) {
            // No bufferView means all zeros; bound it, since nothing in the file backs the count.
            const std::uint64_t maxCorners =
                options_.maxTriangles > std::numeric_limits<std::uint64_t>::max() / 3
                    ? std::numeric_limits<std::uint64_t>::max()
                    : 3 * options_.maxTriangles;
            const std::uint64_t limit = std::max<std::uint64_t>(maxCorners, 3);
            if (accessor.count > limit) {
                return fail(label + " has no bufferView and count " +
                            std::to_string(accessor.count) + ", more than 3 x maxTriangles (" +
                            std::to_string(limit) + ")");
            }
            return {};
        }
        if (static_cast<std::size_t>(accessor.bufferView) >= model_.bufferViews.size()) {
            return fail(label + " refers to bufferView " + std::to_string(accessor.bufferView) +
                        ", but there are " + std::to_string(model_.bufferViews.size()) +
                        " bufferViews");
        }
        const tinygltf::BufferView& view = model_.bufferViews[accessor.bufferView];
        const std::string viewLabel = "bufferView " + std::to_string(accessor.bufferView);
        if (accessor.byteOffset % componentSize != 0 ||
            (view.byteOffset + accessor.byteOffset) % componentSize != 0) {
            return fail(label + " starts at byte " + std::to_string(accessor.byteOffset) + " of " +
                        viewLabel + " (offset " + std::to_string(view.byteOffset) +
                        "), not aligned to its " + std::to_string(componentSize) +
                        "-byte components");
        }
        const std::uint64_t stride = view.byteStride != 0 ? view.byteStride : elementSize;
        if (stride < elementSize) {
            return fail(label + " has " + std::to_string(elementSize) + "-byte elements but " +
                        viewLabel + " has byteStride " + std::to_string(view.byteStride));
        }
        std::optional<std::uint64_t> end = checkedMul(stride, accessor.count - 1);
        if (end) end = checkedAdd(*end, elementSize);
        if (end) end = checkedAdd(*end, accessor.byteOffset);
        if (!end || *end > view.byteLength) {
            return fail(label + " reads bytes " + rangeText(accessor.byteOffset, end) +
                        " past the end of " + viewLabel + " (length " +
                        std::to_string(view.byteLength) + ")");
        }
        return {};
    }

    using ComponentRule = bool (*)(const tinygltf::Accessor&, bool quantized);

    Status checkAttributeFormat(int accessorIndex, const std::string& semantic,
                                std::initializer_list<int> types, ComponentRule allowed,
                                const char* expected) const {
        const tinygltf::Accessor& accessor = model_.accessors[accessorIndex];
        const std::string label = accessorLabel(accessorIndex);
        if (std::find(types.begin(), types.end(), accessor.type) == types.end()) {
            return fail(label + " has type " + accessorTypeName(accessor.type) + "; " + semantic +
                        " needs " + expected);
        }
        if (!allowed(accessor, quantized_)) {
            return fail(label + " has componentType " + std::to_string(accessor.componentType) +
                        " (" + componentTypeName(accessor.componentType) +
                        (accessor.normalized ? ", normalized" : "") + "); " + semantic + " needs " +
                        expected);
        }
        return {};
    }

    Status checkFiniteFloats(int accessorIndex) {
        const tinygltf::Accessor& accessor = model_.accessors[accessorIndex];
        // Without a bufferView the values are zeros, finite by definition.
        if (accessor.componentType != kFloat || accessor.bufferView < 0 ||
            !finiteChecked_.insert(accessorIndex).second) {
            return {};
        }
        // The first value that is not finite, in parallel: the smallest index, however the
        // elements were split.
        const AccessorReader reader(model_, accessorIndex);
        const std::size_t components = std::size_t(reader.components());
        constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
        const std::size_t first = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, reader.count(), kParallelGrain), kNone,
            [&](const tbb::blocked_range<std::size_t>& range, std::size_t found) {
                if (found < range.begin() * components) return found;
                float values[16];
                for (std::size_t i = range.begin(); i != range.end(); ++i) {
                    reader.floats(i, values);
                    for (std::size_t c = 0; c < components; ++c) {
                        if (!std::isfinite(values[c])) return std::min(found, i * components + c);
                    }
                }
                return found;
            },
            [](std::size_t a, std::size_t b) { return std::min(a, b); });
        if (first == kNone) return {};
        float values[16];
        reader.floats(first / components, values);
        return fail(accessorLabel(accessorIndex) + " element " +
                    std::to_string(first / components) + " is " +
                    (std::isnan(values[first % components]) ? "NaN" : "infinite"));
    }

    Status checkPrimitives() {
        for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
            const auto& primitives = model_.meshes[m].primitives;
            for (std::size_t p = 0; p < primitives.size(); ++p) {
                if (auto s = checkPrimitive(m, p); !s) return s;
            }
        }
        return {};
    }

    Status checkPrimitive(std::size_t meshIndex, std::size_t primitiveIndex) {
        const tinygltf::Primitive& primitive = model_.meshes[meshIndex].primitives[primitiveIndex];
        const std::string where =
            "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(primitiveIndex);
        if (primitive.mode < TINYGLTF_MODE_POINTS || primitive.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
            return fail(where + " has an invalid mode " + std::to_string(primitive.mode));
        }
        std::optional<std::size_t> vertexCount;
        for (const auto& [semantic, accessorIndex] : primitive.attributes) {
            const tinygltf::Accessor& accessor = model_.accessors[accessorIndex];
            if (vertexCount && *vertexCount != accessor.count) {
                return fail(accessorLabel(accessorIndex) + " has count " +
                            std::to_string(accessor.count) + " but the other attributes of " +
                            where + " have " + std::to_string(*vertexCount));
            }
            vertexCount = accessor.count;
            Status status;
            if (semantic == "POSITION") {
                status = checkAttributeFormat(
                    accessorIndex, semantic, {TINYGLTF_TYPE_VEC3},
                    [](const tinygltf::Accessor& a, bool quantized) {
                        return a.componentType == kFloat ||
                               (quantized && a.componentType != kUnsignedInt);
                    },
                    "VEC3 float");
            } else if (semantic == "NORMAL") {
                status = checkAttributeFormat(
                    accessorIndex, semantic, {TINYGLTF_TYPE_VEC3},
                    [](const tinygltf::Accessor& a, bool quantized) {
                        return a.componentType == kFloat ||
                               (quantized && a.normalized &&
                                (a.componentType == kByte || a.componentType == kShort));
                    },
                    "VEC3 float");
            } else if (semantic.rfind("TEXCOORD_", 0) == 0) {
                status = checkAttributeFormat(
                    accessorIndex, semantic, {TINYGLTF_TYPE_VEC2},
                    [](const tinygltf::Accessor& a, bool quantized) {
                        const bool unsignedNormalized =
                            a.normalized &&
                            (a.componentType == kUnsignedByte || a.componentType == kUnsignedShort);
                        return a.componentType == kFloat || unsignedNormalized ||
                               (quantized && a.componentType != kUnsignedInt);
                    },
                    "VEC2 float or normalized unsigned byte/short");
            } else if (semantic.rfind("COLOR_", 0) == 0) {
                status = checkAttributeFormat(
                    accessorIndex, semantic, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                    [](const tinygltf::Accessor& a, bool) {
                        return a.componentType == kFloat ||
                               (a.normalized && (a.componentType == kUnsignedByte ||
                                                 a.componentType == kUnsignedShort));
                    },
                    "VEC3/VEC4 float or normalized unsigned byte/short");
            }
            if (!status) return status;
            if (semantic == "POSITION" || semantic == "NORMAL" ||
                semantic.rfind("TEXCOORD_", 0) == 0 || semantic == "COLOR_0") {
                if (auto s = checkFiniteFloats(accessorIndex); !s) return s;
            }
        }
        if (primitive.indices >= 0 && vertexCount) {
            if (auto s = checkIndices(primitive.indices, *vertexCount, where); !s) {
                return s;
            }
        }
        return {};
    }

    Status checkIndices(int accessorIndex, std::size_t vertexCount, const std::string& where) {
        const tinygltf::Accessor& accessor = model_.accessors[accessorIndex];
        const std::string label = accessorLabel(accessorIndex);
        if (accessor.type != TINYGLTF_TYPE_SCALAR) {
            return fail(label + " has type " + accessorTypeName(accessor.type) +
                        "; indices need SCALAR");
        }
        const int type = accessor.componentType;
        if ((type != kUnsignedByte && type != kUnsignedShort && type != kUnsignedInt) ||
            accessor.normalized) {
            return fail(label + " has componentType " + std::to_string(type) + " (" +
                        componentTypeName(type) + (accessor.normalized ? ", normalized" : "") +
                        "); indices need unsigned byte, short or int");
        }
        if (accessor.bufferView >= 0 && model_.bufferViews[accessor.bufferView].byteStride != 0) {
            return fail(label + " is read from bufferView " + std::to_string(accessor.bufferView) +
                        ", which has a byteStride; index data must be tightly packed");
        }
        auto cached = maxIndex_.find(accessorIndex);
        if (cached == maxIndex_.end() && accessor.bufferView < 0) {
            cached = maxIndex_.emplace(accessorIndex, 0).first;  // all zeros
        }
        if (cached == maxIndex_.end()) {
            const AccessorReader reader(model_, accessorIndex);
            const std::uint64_t restart = (std::uint64_t{1} << (8 * componentByteSize(type))) - 1;
            // The largest index and the first restart value, in parallel (the same whatever
            // the split: a maximum and a minimum).
            struct Scan {
                std::uint32_t largest = 0;
                std::size_t firstRestart = std::numeric_limits<std::size_t>::max();
            };
            const Scan scan = tbb::parallel_reduce(
                tbb::blocked_range<std::size_t>(0, reader.count(), kParallelGrain), Scan{},
                [&](const tbb::blocked_range<std::size_t>& range, Scan found) {
                    for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const std::uint32_t index = reader.index(i);
                        if (index == restart) {
                            found.firstRestart = std::min(found.firstRestart, i);
                            break;
                        }
                        found.largest = std::max(found.largest, index);
                    }
                    return found;
                },
                [](Scan a, const Scan& b) {
                    a.largest = std::max(a.largest, b.largest);
                    a.firstRestart = std::min(a.firstRestart, b.firstRestart);
                    return a;
                });
            if (scan.firstRestart != std::numeric_limits<std::size_t>::max()) {
                return fail(label + " element " + std::to_string(scan.firstRestart) +
                            " is the primitive restart value " + std::to_string(restart));
            }
            cached = maxIndex_.emplace(accessorIndex, scan.largest).first;
        }
        if (cached->second >= vertexCount) {
            return fail(label + " holds index " + std::to_string(cached->second) + ", but " +
                        where + " has " + std::to_string(vertexCount) + " vertices");
        }
        return {};
    }

    Status checkNodes() {
        if (model_.nodes.size() > options_.maxNodes) {
            return fail("has " + std::to_string(model_.nodes.size()) +
                        " nodes, more than the limit maxNodes (" +
                        std::to_string(options_.maxNodes) + ")");
        }
        const std::size_t nodeCount = model_.nodes.size();
        parent_.assign(nodeCount, -1);
        for (std::size_t i = 0; i < nodeCount; ++i) {
            const tinygltf::Node& node = model_.nodes[i];
            const std::string label = "node " + std::to_string(i);
            if (node.mesh < -1 ||
                (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) >= model_.meshes.size())) {
                return fail(label + " refers to mesh " + std::to_string(node.mesh) +
                            ", but there are " + std::to_string(model_.meshes.size()) + " meshes");
            }
            if (!node.matrix.empty() && node.matrix.size() != 16) {
                return fail(label + " has a matrix of " + std::to_string(node.matrix.size()) +
                            " numbers (needs 16)");
            }
            if (!node.translation.empty() && node.translation.size() != 3) {
                return fail(label + " has a translation of " +
                            std::to_string(node.translation.size()) + " numbers (needs 3)");
            }
            if (!node.rotation.empty() && node.rotation.size() != 4) {
                return fail(label + " has a rotation of " + std::to_string(node.rotation.size()) +
                            " numbers (needs 4)");
            }
            if (!node.scale.empty() && node.scale.size() != 3) {
                return fail(label + " has a scale of " + std::to_string(node.scale.size()) +
                            " numbers (needs 3)");
            }
            if (!node.matrix.empty() &&
                !(node.translation.empty() && node.rotation.empty() && node.scale.empty())) {
                return fail(label + " has both a matrix and translation/rotation/scale");
            }
            if (!allFinite(node.matrix) || !allFinite(node.translation) ||
                !allFinite(node.rotation) || !allFinite(node.scale)) {
                return fail(label + " has a NaN or infinite number in its transform");
            }
            if (node.rotation.size() == 4) {
                double lengthSquared = 0;
                for (double q : node.rotation) lengthSquared += q * q;
                if (!(lengthSquared > 1e-12) || !std::isfinite(lengthSquared)) {
                    return fail(label + " has a rotation quaternion of length 0");
                }
            }
            if (auto s = checkInstancing(model_, node, label, fileLabel_, options_); !s) return s;
            for (int child : node.children) {
                if (child < 0 || static_cast<std::size_t>(child) >= nodeCount) {
                    return fail(label + " has child " + std::to_string(child) + ", but there are " +
                                std::to_string(nodeCount) + " nodes");
                }
                if (parent_[child] != -1) {
                    return fail("node " + std::to_string(child) + " is a child of both node " +
                                std::to_string(parent_[child]) + " and node " + std::to_string(i));
                }
                parent_[child] = static_cast<int>(i);
            }
        }
        return checkNodeTrees();
    }

    // With one parent per node, every node not below a parentless node sits on or under a cycle.
    Status checkNodeTrees() const {
        const std::size_t nodeCount = model_.nodes.size();
        std::vector<bool> reached(nodeCount, false);
        std::vector<std::pair<int, int>> stack;  // node, depth (a root has depth 1)
        for (std::size_t i = 0; i < nodeCount; ++i) {
            if (parent_[i] == -1) stack.emplace_back(static_cast<int>(i), 1);
        }
        while (!stack.empty()) {
            const auto [node, depth] = stack.back();
            stack.pop_back();
            reached[node] = true;
            if (depth > options_.maxNodeDepth) {
                return fail("node " + std::to_string(node) + " is nested " + std::to_string(depth) +
                            " levels deep, more than the limit " + "maxNodeDepth (" +
                            std::to_string(options_.maxNodeDepth) + ")");
            }
            for (int child : model_.nodes[node].children) stack.emplace_back(child, depth + 1);
        }
        for (std::size_t i = 0; i < nodeCount; ++i) {
            if (reached[i]) continue;
            // Walk up: after nodeCount steps the walk is certainly inside the cycle.
            int onCycle = static_cast<int>(i);
            for (std::size_t step = 0; step < nodeCount; ++step) onCycle = parent_[onCycle];
            std::string cycle = std::to_string(onCycle);
            int shown = 0;
            for (int n = parent_[onCycle]; n != onCycle; n = parent_[n]) {
                if (++shown > 8) {
                    cycle = "... -> " + cycle;
                    break;
                }
                cycle = std::to_string(n) + " -> " + cycle;
            }
            return fail("the node hierarchy has a cycle (nodes " + std::to_string(onCycle) +
                        " -> " + cycle + ")");
        }
        return {};
    }

    Status checkScenes() const {
        if (model_.defaultScene < -1 ||
            (model_.defaultScene >= 0 &&
             static_cast<std::size_t>(model_.defaultScene) >= model_.scenes.size())) {
            return fail("the default scene is " + std::to_string(model_.defaultScene) +
                        ", but there are " + std::to_string(model_.scenes.size()) + " scenes");
        }
        for (std::size_t s = 0; s < model_.scenes.size(); ++s) {
            const std::vector<int>& roots = model_.scenes[s].nodes;
            std::vector<int> sorted = roots;
            std::sort(sorted.begin(), sorted.end());
            if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
                return fail("scene " + std::to_string(s) + " lists a node twice");
            }
            for (int node : roots) {
                if (node < 0 || static_cast<std::size_t>(node) >= model_.nodes.size()) {
                    return fail("scene " + std::to_string(s) + " refers to node " +
                                std::to_string(node) + ", but there are " +
                                std::to_string(model_.nodes.size()) + " nodes");
                }
                if (parent_[node] != -1) {
                    return fail("scene " + std::to_string(s) + " lists node " +
                                std::to_string(node) + " as a root, but it is a child of node " +
                                std::to_string(parent_[node]));
                }
            }
        }
        return {};
    }

    const tinygltf::Model& model_;
    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    bool quantized_ = false;
    std::map<std::size_t, AccessorUse> uses_;
    std::map<int, std::uint32_t> maxIndex_;
    std::set<int> finiteChecked_;
    std::vector<int> parent_;
};

template <class T>
T loadUnaligned(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

// An integer component of type T as a float; normalized, divided by T's maximum (signed values
// clamp at -1).
template <class T>
float integerComponent(const unsigned char* bytes, bool normalized) {
    const float v = loadUnaligned<T>(bytes);
    if (!normalized) return v;
    const float scaled = v / float(std::numeric_limits<T>::max());
    return std::is_signed_v<T> ? std::max(scaled, -1.0f) : scaled;
}

// One component as a float, with glTF's normalization rules.
float componentAsFloat(const unsigned char* bytes, int componentType, bool normalized) {
    switch (componentType) {
        case kFloat:
            return loadUnaligned<float>(bytes);
        case kByte:
            return integerComponent<std::int8_t>(bytes, normalized);
        case kUnsignedByte:
            return integerComponent<std::uint8_t>(bytes, normalized);
        case kShort:
            return integerComponent<std::int16_t>(bytes, normalized);
        case kUnsignedShort:
            return integerComponent<std::uint16_t>(bytes, normalized);
        case kUnsignedInt:
            return static_cast<float>(loadUnaligned<std::uint32_t>(bytes));
        default:
            return 0.0f;
    }
}

// The first byte of a validated accessor and its stride; nullptr when it has no bufferView.
const unsigned char* accessorStart(const tinygltf::Model& model, const tinygltf::Accessor& accessor,
                                   std::uint64_t& stride) {
    stride = elementByteSize(accessor.componentType, accessor.type);
    if (accessor.bufferView < 0) return nullptr;
    const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
    if (view.byteStride != 0) stride = view.byteStride;
    return model.buffers[view.buffer].data.data() + view.byteOffset + accessor.byteOffset;
}

}  // namespace

std::uint64_t componentByteSize(int componentType) {
    const ComponentType* entry = entryFor(kComponentTypes, componentType);
    return entry ? entry->bytes : 0;
}

int componentCount(int accessorType) {
    const AccessorType* entry = entryFor(kAccessorTypes, accessorType);
    return entry ? entry->components : 0;
}

std::uint64_t elementByteSize(int componentType, int accessorType) {
    const std::uint64_t size = componentByteSize(componentType);
    // Matrix columns start on 4-byte boundaries (glTF 2.0, "Data Alignment").
    if (accessorType == TINYGLTF_TYPE_MAT2 && size == 1) return 8;
    if (accessorType == TINYGLTF_TYPE_MAT3 && size == 1) return 12;
    if (accessorType == TINYGLTF_TYPE_MAT3 && size == 2) return 24;
    return size * static_cast<std::uint64_t>(componentCount(accessorType));
}

bool isSupportedRequiredExtension(const std::string& name) {
    return name == "KHR_mesh_quantization" || name == "KHR_draco_mesh_compression" ||
           name == "EXT_meshopt_compression" || name == "KHR_texture_transform" ||
           name == "EXT_texture_webp" || name == "EXT_texture_avif" ||
           name == "EXT_mesh_gpu_instancing" || name == "KHR_materials_unlit" ||
           name == "KHR_materials_emissive_strength";
}

Status validateModel(const tinygltf::Model& model, const std::string& fileLabel,
                     const GltfLoadOptions& options) {
    return Validator(model, fileLabel, options).run();
}

std::vector<int> rootNodes(const tinygltf::Model& model) {
    if (model.defaultScene >= 0) return model.scenes[model.defaultScene].nodes;
    std::vector<bool> isChild(model.nodes.size(), false);
    for (const tinygltf::Node& node : model.nodes) {
        for (int child : node.children) isChild[child] = true;
    }
    std::vector<int> roots;
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        if (!isChild[i]) roots.push_back(static_cast<int>(i));
    }
    return roots;
}

AccessorReader::AccessorReader(const tinygltf::Model& model, int accessorIndex) {
    const tinygltf::Accessor& accessor = model.accessors[accessorIndex];
    count_ = accessor.count;
    components_ = componentCount(accessor.type);
    componentType_ = accessor.componentType;
    componentSize_ = componentByteSize(accessor.componentType);
    normalized_ = accessor.normalized;
    start_ = accessorStart(model, accessor, stride_);
}

float AccessorReader::convert(const unsigned char* component) const {
    return componentAsFloat(component, componentType_, normalized_);
}

}  // namespace flypath::gltf
