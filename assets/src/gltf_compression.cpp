#include "gltf_compression.h"

#include <draco/compression/decode.h>
#include <draco/compression/mesh/mesh_edgebreaker_decoder.h>
#include <draco/compression/mesh/mesh_sequential_decoder.h>
#include <draco/compression/point_cloud/point_cloud_decoder.h>
#include <draco/core/varint_decoding.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>

#include "gltf_validate.h"

namespace flypath::gltf {
namespace {

using nlohmann::json;

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

std::uint64_t integerAt(const json& object, const char* key, std::uint64_t fallback = 0) {
    auto it = object.find(key);
    if (it == object.end() || !it->is_number()) return fallback;
    const double value = it->get<double>();
    return value <= 0 ? 0 : static_cast<std::uint64_t>(value);
}

const json* extensionOf(const json& object, const char* name) {
    auto extensions = object.find("extensions");
    if (extensions == object.end() || !extensions->is_object()) return nullptr;
    auto it = extensions->find(name);
    return it == extensions->end() || !it->is_object() ? nullptr : &*it;
}

// --- Draco --------------------------------------------------------------------------------

// The face and point counts at the start of a Draco mesh's connectivity data, read before the
// decoder allocates for them (bitstream versions 1.x to 2.2).
struct DracoCounts {
    std::uint64_t faces = 0;
    std::optional<std::uint64_t> points;  // the sequential method states it; edgebreaker derives it
};

std::optional<DracoCounts> peekDracoCounts(draco::DecoderBuffer* source, std::uint16_t version,
                                           bool edgebreaker) {
    draco::DecoderBuffer buffer;
    buffer.Init(source->data_head(), static_cast<std::size_t>(source->remaining_size()), version);
    auto read = [&](bool varint, std::uint32_t& value) {
        return varint ? draco::DecodeVarint(&value, &buffer) : buffer.Decode(&value);
    };
    DracoCounts counts;
    std::uint32_t faces = 0;
    std::uint32_t points = 0;
    if (!edgebreaker) {
        const bool varint = version >= DRACO_BITSTREAM_VERSION(2, 2);
        if (!read(varint, faces) || !read(varint, points)) return std::nullopt;
        counts.faces = faces;
        counts.points = points;
        return counts;
    }
    if (version < DRACO_BITSTREAM_VERSION(2, 2)) {
        std::uint32_t newVertices = 0;
        if (!read(version >= DRACO_BITSTREAM_VERSION(2, 0), newVertices)) return std::nullopt;
    }
    const bool varint = version >= DRACO_BITSTREAM_VERSION(2, 0);
    if (!read(varint, points) || !read(varint, faces)) return std::nullopt;
    counts.faces = faces;  // the encoded vertex count is at most 3 x faces (Draco checks)
    return counts;
}

struct DracoLimits {
    std::uint64_t faces = 0;   // exactly this many
    std::uint64_t points = 0;  // at most this many
};

// A Draco mesh decoder that checks the counts in the bitstream before decoding connectivity.
template <class Base>
class CountedDecoder : public Base {
public:
    explicit CountedDecoder(DracoLimits limits, bool edgebreaker)
        : limits_(limits), edgebreaker_(edgebreaker) {}
    std::string refusal;

protected:
    bool DecodeConnectivity() override {
        const std::optional<DracoCounts> counts =
            peekDracoCounts(this->buffer(), this->bitstream_version(), edgebreaker_);
        if (!counts) {
            refusal = "its connectivity header is truncated";
            return false;
        }
        if (counts->faces != limits_.faces) {
            refusal = "it holds " + std::to_string(counts->faces) + " triangles, but its indices " +
                      "accessor has " + std::to_string(limits_.faces) + " (count / 3)";
            return false;
        }
        if (counts->points && *counts->points > limits_.points) {
            refusal = "it holds " + std::to_string(*counts->points) +
                      " points, but its POSITION accessor has " + std::to_string(limits_.points);
            return false;
        }
        return Base::DecodeConnectivity();
    }

private:
    DracoLimits limits_;
    bool edgebreaker_;
};

Expected<std::unique_ptr<draco::Mesh>> decodeDracoMesh(const unsigned char* data, std::size_t size,
                                                       DracoLimits limits,
                                                       const std::string& fileLabel,
                                                       const std::string& where) {
    auto refuse = [&](const std::string& why) {
        return fail(fileLabel, where + " KHR_draco_mesh_compression: " + why);
    };
    draco::DracoHeader header{};
    {
        draco::DecoderBuffer peek;
        peek.Init(reinterpret_cast<const char*>(data), size);
        const draco::Status status = draco::PointCloudDecoder::DecodeHeader(&peek, &header);
        if (!status.ok()) return refuse("not Draco data (" + status.error_msg_string() + ")");
    }
    if (header.encoder_type != draco::TRIANGULAR_MESH) {
        return refuse("the Draco data is a point cloud, not a triangle mesh");
    }
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data), size);
    auto mesh = std::make_unique<draco::Mesh>();
    const draco::DecoderOptions options;
    draco::Status status;
    std::string refusal;
    if (header.encoder_method == draco::MESH_SEQUENTIAL_ENCODING) {
        CountedDecoder<draco::MeshSequentialDecoder> decoder(limits, false);
        status = decoder.Decode(options, &buffer, mesh.get());
        refusal = decoder.refusal;
    } else if (header.encoder_method == draco::MESH_EDGEBREAKER_ENCODING) {
        CountedDecoder<draco::MeshEdgebreakerDecoder> decoder(limits, true);
        status = decoder.Decode(options, &buffer, mesh.get());
        refusal = decoder.refusal;
    } else {
        return refuse("unknown Draco encoding method " + std::to_string(header.encoder_method));
    }
    if (!status.ok()) {
        return refuse(!refusal.empty()
                          ? refusal
                          : "the Draco data is malformed (" + status.error_msg_string() + ")");
    }
    return mesh;
}

// --- meshopt ---------------------------------------------------------------------------------

std::optional<MeshoptView::Mode> meshoptMode(const std::string& name) {
    if (name == "ATTRIBUTES") return MeshoptView::Mode::Attributes;
    if (name == "TRIANGLES") return MeshoptView::Mode::Triangles;
    if (name == "INDICES") return MeshoptView::Mode::Indices;
    return std::nullopt;
}

std::optional<MeshoptView::Filter> meshoptFilter(const std::string& name) {
    if (name == "NONE") return MeshoptView::Filter::None;
    if (name == "OCTAHEDRAL") return MeshoptView::Filter::Octahedral;
    if (name == "QUATERNION") return MeshoptView::Filter::Quaternion;
    if (name == "EXPONENTIAL") return MeshoptView::Filter::Exponential;
    return std::nullopt;
}

// The rules the extension sets for its properties; the reason a view breaks them, or nothing.
std::optional<std::string> meshoptRuleBroken(const MeshoptView& v) {
    using Mode = MeshoptView::Mode;
    using Filter = MeshoptView::Filter;
    if (v.mode == Mode::Attributes && (v.byteStride % 4 != 0 || v.byteStride > 256)) {
        return "mode ATTRIBUTES needs a byteStride divisible by 4 and at most 256, not " +
               std::to_string(v.byteStride);
    }
    if (v.mode != Mode::Attributes && v.byteStride != 2 && v.byteStride != 4) {
        return "modes TRIANGLES and INDICES need byteStride 2 or 4, not " +
               std::to_string(v.byteStride);
    }
    if (v.mode == Mode::Triangles && v.count % 3 != 0) {
        return "mode TRIANGLES needs a count divisible by 3, not " + std::to_string(v.count);
    }
    if (v.mode != Mode::Attributes && v.filter != Filter::None) {
        return "a filter is allowed only with mode ATTRIBUTES";
    }
    if (v.filter == Filter::Octahedral && v.byteStride != 4 && v.byteStride != 8) {
        return "filter OCTAHEDRAL needs byteStride 4 or 8";
    }
    if (v.filter == Filter::Quaternion && v.byteStride != 8) {
        return "filter QUATERNION needs byteStride 8";
    }
    return std::nullopt;
}

bool decodeMeshopt(const MeshoptView& v, const unsigned char* source, std::size_t sourceSize,
                   unsigned char* out) {
    int result = -1;
    switch (v.mode) {
        case MeshoptView::Mode::Attributes:
            result = meshopt_decodeVertexBuffer(out, v.count, v.byteStride, source, sourceSize);
            break;
        case MeshoptView::Mode::Triangles:
            result = meshopt_decodeIndexBuffer(out, v.count, v.byteStride, source, sourceSize);
            break;
        case MeshoptView::Mode::Indices:
            result = meshopt_decodeIndexSequence(out, v.count, v.byteStride, source, sourceSize);
            break;
    }
    if (result != 0) return false;
    switch (v.filter) {
        case MeshoptView::Filter::None:
            break;
        case MeshoptView::Filter::Octahedral:
            meshopt_decodeFilterOct(out, v.count, v.byteStride);
            break;
        case MeshoptView::Filter::Quaternion:
            meshopt_decodeFilterQuat(out, v.count, v.byteStride);
            break;
        case MeshoptView::Filter::Exponential:
            meshopt_decodeFilterExp(out, v.count, v.byteStride);
            break;
    }
    return true;
}

class Decoder {
public:
    Decoder(tinygltf::Model& model, const CompressionPlan& plan, const std::string& fileLabel,
            const GltfLoadOptions& options)
        : model_(model), plan_(plan), fileLabel_(fileLabel), options_(options) {}

    Status run() {
        if (auto s = checkPlaceholderUse(); !s) return s;
        for (const MeshoptView& view : plan_.meshoptViews) {
            if (auto s = decodeView(view); !s) return s;
        }
        std::uint64_t triangles = 0;
        for (const DracoPrimitive& primitive : plan_.dracoPrimitives) {
            if (auto s = decodePrimitive(primitive, triangles); !s) return s;
        }
        return {};
    }

private:
    Status checkPlaceholderUse() const {
        std::set<int> compressedViews;
        for (const MeshoptView& v : plan_.meshoptViews) compressedViews.insert(v.view);
        for (std::size_t i = 0; i < model_.bufferViews.size(); ++i) {
            const int buffer = model_.bufferViews[i].buffer;
            if (plan_.placeholderBuffers.count(buffer) && !compressedViews.count(int(i))) {
                return fail(fileLabel_, "bufferView " + std::to_string(i) + " reads buffer " +
                                            std::to_string(buffer) +
                                            ", an EXT_meshopt_compression fallback buffer "
                                            "without data, but is not compressed itself");
            }
        }
        for (const MeshoptView& v : plan_.meshoptViews) {
            if (plan_.placeholderBuffers.count(v.buffer)) {
                return fail(fileLabel_, "bufferView " + std::to_string(v.view) +
                                            " EXT_meshopt_compression reads its compressed data "
                                            "from fallback buffer " +
                                            std::to_string(v.buffer));
            }
        }
        return {};
    }

    // A new buffer of `bytes`, within the limit on decoded data; its index.
    Expected<int> addBuffer(std::uint64_t bytes, const std::string& what) {
        if (bytes > options_.maxFileBytes - std::min(decodedBytes_, options_.maxFileBytes)) {
            return fail(fileLabel_, what +
                                        " would bring the decoded data past the limit "
                                        "maxFileBytes (" +
                                        std::to_string(options_.maxFileBytes) + " bytes)");
        }
        decodedBytes_ += bytes;
        tinygltf::Buffer buffer;
        buffer.data.assign(static_cast<std::size_t>(bytes), 0);
        model_.buffers.push_back(std::move(buffer));
        return static_cast<int>(model_.buffers.size() - 1);
    }

    Status decodeView(const MeshoptView& v) {
        const std::string label = "bufferView " + std::to_string(v.view);
        const std::string ext = label + " EXT_meshopt_compression";
        if (auto broken = meshoptRuleBroken(v)) return fail(fileLabel_, ext + ": " + *broken);
        tinygltf::BufferView& view = model_.bufferViews[v.view];
        if (view.byteStride != 0 && view.byteStride != v.byteStride) {
            return fail(fileLabel_, ext + " has byteStride " + std::to_string(v.byteStride) +
                                        ", but the bufferView has " +
                                        std::to_string(view.byteStride));
        }
        std::uint64_t decoded = 0;
        if (__builtin_mul_overflow(v.count, v.byteStride, &decoded) || decoded != view.byteLength) {
            return fail(fileLabel_, ext +
                                        " decodes count x byteStride = " + std::to_string(v.count) +
                                        " x " + std::to_string(v.byteStride) +
                                        " bytes, but the bufferView's byteLength is " +
                                        std::to_string(view.byteLength));
        }
        const std::vector<unsigned char>& source = model_.buffers[v.buffer].data;
        if (v.byteOffset > source.size() || v.byteLength > source.size() - v.byteOffset) {
            return fail(fileLabel_, ext + " reads bytes " + std::to_string(v.byteOffset) + ".." +
                                        std::to_string(v.byteOffset + v.byteLength) +
                                        " past the end of buffer " + std::to_string(v.buffer) +
                                        " (length " + std::to_string(source.size()) + ")");
        }
        Expected<int> target = addBuffer(view.byteLength, ext);
        if (!target) return target.error();
        std::vector<unsigned char>& out = model_.buffers[*target].data;
        // The source buffer may be the one just appended to: index again after push_back.
        const unsigned char* compressed = model_.buffers[v.buffer].data.data() + v.byteOffset;
        if (!decodeMeshopt(v, compressed, static_cast<std::size_t>(v.byteLength), out.data())) {
            return fail(fileLabel_, ext + ": the compressed data is malformed");
        }
        view.buffer = *target;
        view.byteOffset = 0;
        return {};
    }

    int attributeAccessor(const tinygltf::Primitive& primitive, const std::string& semantic) {
        auto it = primitive.attributes.find(semantic);
        return it == primitive.attributes.end() ? -1 : it->second;
    }

    // The accessor to overwrite with decoded data: the file's own, or a copy when an earlier
    // Draco primitive already took that one.
    int claimAccessor(int accessor) {
        if (claimed_.insert(accessor).second) return accessor;
        model_.accessors.push_back(model_.accessors[accessor]);
        return static_cast<int>(model_.accessors.size() - 1);
    }

    Status decodePrimitive(const DracoPrimitive& d, std::uint64_t& triangles) {
        tinygltf::Primitive& primitive = model_.meshes[d.mesh].primitives[d.primitive];
        const std::string where =
            "mesh " + std::to_string(d.mesh) + " primitive " + std::to_string(d.primitive);
        const int position = attributeAccessor(primitive, "POSITION");
        if (position < 0 || !d.attributeIds.count("POSITION")) {
            return fail(fileLabel_,
                        where + " KHR_draco_mesh_compression has no POSITION attribute");
        }
        const std::uint64_t points = model_.accessors[position].count;
        // Bounded as an accessor without a bufferView is: nothing in the file backs the count.
        const std::uint64_t maxPoints = options_.maxTriangles > (~std::uint64_t{0}) / 3
                                            ? ~std::uint64_t{0}
                                            : 3 * options_.maxTriangles + 3;
        if (points > maxPoints) {
            return fail(fileLabel_, "accessor " + std::to_string(position) + " (POSITION of " +
                                        where + ") has count " + std::to_string(points) +
                                        ", more than 3 x maxTriangles allows");
        }
        if (primitive.mode != TINYGLTF_MODE_TRIANGLES) {
            return fail(fileLabel_, where + " KHR_draco_mesh_compression needs mode TRIANGLES");
        }
        const std::uint64_t corners = d.indices >= 0 ? model_.accessors[d.indices].count : points;
        if (corners % 3 != 0) {
            return fail(fileLabel_, where +
                                        " KHR_draco_mesh_compression: " + std::to_string(corners) +
                                        " triangle corners, not a multiple of 3");
        }
        const std::uint64_t faces = corners / 3;
        if (faces > options_.maxTriangles - std::min(triangles, options_.maxTriangles)) {
            return fail(fileLabel_,
                        "its Draco-compressed primitives hold more triangles than "
                        "the limit maxTriangles (" +
                            std::to_string(options_.maxTriangles) + ")");
        }
        triangles += faces;
        const tinygltf::BufferView& view = model_.bufferViews[d.bufferView];
        const std::vector<unsigned char>& source = model_.buffers[view.buffer].data;
        if (view.byteOffset > source.size() || view.byteLength > source.size() - view.byteOffset) {
            return fail(fileLabel_, where + " KHR_draco_mesh_compression bufferView " +
                                        std::to_string(d.bufferView) +
                                        " lies past the end of buffer " +
                                        std::to_string(view.buffer));
        }
        Expected<std::unique_ptr<draco::Mesh>> decoded = decodeDracoMesh(
            source.data() + view.byteOffset, view.byteLength, {faces, points}, fileLabel_, where);
        if (!decoded) return decoded.error();
        const draco::Mesh& mesh = **decoded;
        if (mesh.num_points() != points) {
            return fail(fileLabel_, where + " KHR_draco_mesh_compression decodes " +
                                        std::to_string(mesh.num_points()) +
                                        " points, but its POSITION accessor has count " +
                                        std::to_string(points));
        }

        // The attributes flypath reads, each as floats.
        struct Output {
            std::string semantic;
            int accessor;
            const draco::PointAttribute* attribute;
            int components;
        };
        std::vector<Output> outputs;
        for (const auto& [semantic, id] : d.attributeIds) {
            const bool read = semantic == "POSITION" || semantic == "NORMAL" ||
                              semantic.rfind("TEXCOORD_", 0) == 0 ||
                              semantic.rfind("COLOR_", 0) == 0;
            const int accessor = attributeAccessor(primitive, semantic);
            if (!read || accessor < 0) continue;
            const draco::PointAttribute* attribute =
                mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
            if (attribute == nullptr) {
                return fail(fileLabel_, where + " KHR_draco_mesh_compression attributes " +
                                            semantic + " is Draco attribute " + std::to_string(id) +
                                            ", which the data does not hold");
            }
            if (model_.accessors[accessor].count != points) {
                return fail(fileLabel_, "accessor " + std::to_string(accessor) + " (" + semantic +
                                            " of " + where + ") has count " +
                                            std::to_string(model_.accessors[accessor].count) +
                                            ", but the Draco data decodes " +
                                            std::to_string(points) + " points");
            }
            const int components = componentCount(model_.accessors[accessor].type);
            if (components < 1 || components > 4) {
                return fail(fileLabel_, "accessor " + std::to_string(accessor) + " (" + semantic +
                                            " of " + where + ") has a type Draco cannot fill");
            }
            outputs.push_back({semantic, accessor, attribute, components});
        }

        std::uint64_t bytes = faces * 3 * 4;
        for (const Output& o : outputs) bytes += points * std::uint64_t(o.components) * 4;
        Expected<int> target = addBuffer(bytes, where + " KHR_draco_mesh_compression");
        if (!target) return target.error();
        unsigned char* out = model_.buffers[*target].data.data();

        auto addView = [&](std::uint64_t offset, std::uint64_t length) {
            tinygltf::BufferView v;
            v.buffer = *target;
            v.byteOffset = static_cast<std::size_t>(offset);
            v.byteLength = static_cast<std::size_t>(length);
            model_.bufferViews.push_back(v);
            return static_cast<int>(model_.bufferViews.size() - 1);
        };
        std::uint64_t offset = 0;
        {
            const std::uint64_t length = faces * 3 * 4;
            for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f) {
                const draco::Mesh::Face& face = mesh.face(f);
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t index = face[k].value();
                    std::memcpy(out + (std::uint64_t{f.value()} * 3 + k) * 4, &index, 4);
                }
            }
            int accessor = -1;
            if (d.indices >= 0) {
                accessor = claimAccessor(d.indices);
            } else {
                model_.accessors.emplace_back();
                accessor = static_cast<int>(model_.accessors.size() - 1);
            }
            tinygltf::Accessor& a = model_.accessors[accessor];
            a.bufferView = addView(offset, length);
            a.byteOffset = 0;
            a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
            a.type = TINYGLTF_TYPE_SCALAR;
            a.normalized = false;
            a.count = static_cast<std::size_t>(faces * 3);
            primitive.indices = accessor;
            offset += length;
        }
        for (const Output& o : outputs) {
            const std::uint64_t length = points * std::uint64_t(o.components) * 4;
            float value[4] = {0, 0, 0, 0};
            for (draco::PointIndex p(0); p < mesh.num_points(); ++p) {
                if (!o.attribute->ConvertValue<float>(o.attribute->mapped_index(p),
                                                      static_cast<std::int8_t>(o.components),
                                                      value)) {
                    return fail(fileLabel_, where + " KHR_draco_mesh_compression: attribute " +
                                                o.semantic + " cannot be read as numbers");
                }
                std::memcpy(out + offset + std::uint64_t{p.value()} * o.components * 4, value,
                            std::size_t(o.components) * 4);
            }
            const int accessor = claimAccessor(o.accessor);
            tinygltf::Accessor& a = model_.accessors[accessor];
            a.bufferView = addView(offset, length);
            a.byteOffset = 0;
            a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
            a.normalized = false;
            a.sparse.isSparse = false;
            primitive.attributes[o.semantic] = accessor;
            offset += length;
        }
        primitive.extensions.erase("KHR_draco_mesh_compression");
        return {};
    }

    tinygltf::Model& model_;
    const CompressionPlan& plan_;
    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    std::uint64_t decodedBytes_ = 0;
    std::set<int> claimed_;
};

}  // namespace

Expected<CompressionPlan> prepareCompressed(json& document, bool binary,
                                            const std::string& fileLabel, bool& modified) {
    CompressionPlan plan;
    json empty = json::array();
    json& views = document.contains("bufferViews") ? document["bufferViews"] : empty;
    json& buffers = document.contains("buffers") ? document["buffers"] : empty;
    json& meshes = document.contains("meshes") ? document["meshes"] : empty;

    std::map<int, bool> onlyCompressedViewsRead;  // buffer -> every view of it is compressed
    for (std::size_t i = 0; i < views.size(); ++i) {
        const json& view = views[i];
        const int buffer = static_cast<int>(integerAt(view, "buffer"));
        const json* ext = extensionOf(view, "EXT_meshopt_compression");
        auto [it, added] = onlyCompressedViewsRead.emplace(buffer, ext != nullptr);
        if (!added) it->second = it->second && ext != nullptr;
        if (ext == nullptr) continue;
        MeshoptView v;
        v.view = static_cast<int>(i);
        v.buffer = static_cast<int>(integerAt(*ext, "buffer"));
        v.byteOffset = integerAt(*ext, "byteOffset");
        v.byteLength = integerAt(*ext, "byteLength");
        v.byteStride = integerAt(*ext, "byteStride");
        v.count = integerAt(*ext, "count");
        v.mode = meshoptMode(ext->value("mode", "")).value_or(MeshoptView::Mode::Attributes);
        v.filter = meshoptFilter(ext->value("filter", "NONE")).value_or(MeshoptView::Filter::None);
        plan.meshoptViews.push_back(v);
    }
    for (std::size_t b = 0; b < buffers.size(); ++b) {
        json& buffer = buffers[b];
        const json* ext = extensionOf(buffer, "EXT_meshopt_compression");
        const bool fallback = ext != nullptr && ext->value("fallback", false);
        const bool glbChunk = binary && b == 0 && !buffer.contains("uri");
        auto reads = onlyCompressedViewsRead.find(static_cast<int>(b));
        const bool placeholder =
            (fallback && !glbChunk) || (!buffer.contains("uri") && !glbChunk &&
                                        reads != onlyCompressedViewsRead.end() && reads->second);
        if (!placeholder) continue;
        // One byte stands in for the placeholder: tinygltf must not look for its data.
        buffer["uri"] = "data:application/octet-stream;base64,AA==";
        buffer["byteLength"] = 1;
        plan.placeholderBuffers.insert(static_cast<int>(b));
        modified = true;
    }
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        json& primitives = meshes[m]["primitives"];
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            json& primitive = primitives[p];
            const json* ext = extensionOf(primitive, "KHR_draco_mesh_compression");
            if (ext == nullptr) continue;
            DracoPrimitive d;
            d.mesh = static_cast<int>(m);
            d.primitive = static_cast<int>(p);
            d.bufferView = static_cast<int>(integerAt(*ext, "bufferView"));
            for (auto a = (*ext)["attributes"].begin(); a != (*ext)["attributes"].end(); ++a) {
                d.attributeIds[a.key()] = static_cast<int>(a->get<double>());
            }
            if (primitive.contains("indices")) {
                d.indices = static_cast<int>(integerAt(primitive, "indices"));
                // tinygltf refuses an index accessor without a bufferView; the decoder restores it.
                primitive.erase("indices");
                modified = true;
            }
            plan.dracoPrimitives.push_back(std::move(d));
        }
    }
    (void)fileLabel;
    return plan;
}

Status decodeCompressed(tinygltf::Model& model, const CompressionPlan& plan,
                        const std::string& fileLabel, const GltfLoadOptions& options) {
    if (plan.empty()) return {};
    return Decoder(model, plan, fileLabel, options).run();
}

}  // namespace flypath::gltf
