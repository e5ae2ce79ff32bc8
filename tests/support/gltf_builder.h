#pragma once
// Small glTF documents built by hand in the tests (so they can build exactly the broken ones),
// and the file helpers they need. Header-only; every test file that includes it gets its own
// copy of these inline helpers.
#include <stb/stb_image_write.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace flypath::testing {

constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;
constexpr int kByte = 5120;
constexpr int kShort = 5122;

inline std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::uint32_t chunk = std::uint32_t(bytes[i]) << 16 |
                                    (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0) |
                                    (i + 2 < bytes.size() ? std::uint32_t(bytes[i + 2]) : 0);
        out += alphabet[(chunk >> 18) & 63];
        out += alphabet[(chunk >> 12) & 63];
        out += i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
    }
    return out;
}

inline void writeBytes(const std::filesystem::path& file, const std::vector<unsigned char>& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
    writeBytes(file, std::vector<unsigned char>(text.begin(), text.end()));
}

// Appends the `size` bytes at `data`.
inline void appendBytes(std::vector<unsigned char>& bytes, const void* data, std::size_t size) {
    const auto* begin = static_cast<const unsigned char*>(data);
    bytes.insert(bytes.end(), begin, begin + size);
}

// The header of a binary little-endian PLY: `vertices` vertices of `vertexProperties` (one
// "property TYPE NAME\n" line each), `faces` faces listed as `faceList` ("COUNT_TYPE
// INDEX_TYPE"); the vertex and face bytes follow it.
inline std::vector<unsigned char> plyHeader(std::size_t vertices,
                                            const std::string& vertexProperties, std::size_t faces,
                                            const std::string& faceList) {
    const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                               std::to_string(vertices) + "\n" + vertexProperties +
                               "element face " + std::to_string(faces) + "\nproperty list " +
                               faceList + " vertex_indices\nend_header\n";
    return std::vector<unsigned char>(header.begin(), header.end());
}

// A PNG of width x height RGBA8 texels.
inline std::vector<unsigned char> pngBytes(int width, int height,
                                           const std::vector<unsigned char>& rgba) {
    std::vector<unsigned char> png;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            auto* out = static_cast<std::vector<unsigned char>*>(context);
            out->insert(out->end(), static_cast<unsigned char*>(data),
                        static_cast<unsigned char*>(data) + size);
        },
        &png, width, height, 4, rgba.data(), width * 4);
    return png;
}

// Buffer 0 is `bin` (the .glb BIN chunk, a data URI or a .bin file); `extraBuffers` follow it
// as they are.
class GltfBuilder {
public:
    using json = nlohmann::json;

    GltfBuilder() {
        document["asset"] = {{"version", "2.0"}};
        for (const char* array : {"buffers", "bufferViews", "accessors", "meshes", "nodes"}) {
            document[array] = json::array();
        }
    }

    // Appends raw bytes to buffer 0 (4-byte aligned); their offset.
    std::size_t append(const void* data, std::size_t size) {
        while (bin.size() % 4 != 0) bin.push_back(0);
        const std::size_t offset = bin.size();
        bin.resize(offset + size);
        if (size > 0) std::memcpy(bin.data() + offset, data, size);
        return offset;
    }

    template <class T>
    int addView(const std::vector<T>& values, json extra = json::object()) {
        const std::size_t offset = append(values.data(), values.size() * sizeof(T));
        json view = {
            {"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}};
        view.update(extra);
        document["bufferViews"].push_back(view);
        return int(document["bufferViews"].size()) - 1;
    }

    int addAccessor(int view, int componentType, std::size_t count, const std::string& type,
                    json extra = json::object()) {
        json accessor = {{"componentType", componentType}, {"count", count}, {"type", type}};
        if (view >= 0) accessor["bufferView"] = view;
        accessor.update(extra);
        document["accessors"].push_back(accessor);
        return int(document["accessors"].size()) - 1;
    }

    int addVec3(const std::vector<glm::vec3>& points) {
        std::vector<float> flat;
        for (const glm::vec3& p : points) flat.insert(flat.end(), {p.x, p.y, p.z});
        return addAccessor(addView(flat), kFloat, points.size(), "VEC3");
    }

    int addVec2(const std::vector<glm::vec2>& points) {
        std::vector<float> flat;
        for (const glm::vec2& p : points) flat.insert(flat.end(), {p.x, p.y});
        return addAccessor(addView(flat), kFloat, points.size(), "VEC2");
    }

    template <class Index>
    int addIndices(const std::vector<Index>& indices, int componentType) {
        return addAccessor(addView(indices), componentType, indices.size(), "SCALAR");
    }

    int addMesh(json primitive) {
        document["meshes"].push_back({{"primitives", json::array({primitive})}});
        return int(document["meshes"].size()) - 1;
    }

    int addNode(json node) {
        document["nodes"].push_back(node);
        return int(document["nodes"].size()) - 1;
    }

    void setScene(const std::vector<int>& roots) {
        document["scenes"] = json::array({{{"nodes", roots}}});
        document["scene"] = 0;
    }

    // PRIMITIVE as the model's one mesh, in its one node.
    void setOnlyMesh(json primitive) {
        setScene({addNode({{"mesh", addMesh(std::move(primitive))}})});
    }

    void useExtension(const std::string& name, bool required) {
        document["extensionsUsed"].push_back(name);
        if (required) document["extensionsRequired"].push_back(name);
    }

    // The usual case: one triangle (0,0,0) (1,0,0) (0,1,0), indexed with u16, in node 0.
    static GltfBuilder triangle() {
        GltfBuilder builder;
        const int positions = builder.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
        const int indices = builder.addIndices<std::uint16_t>({0, 1, 2}, kUnsignedShort);
        builder.setOnlyMesh({{"attributes", {{"POSITION", positions}}}, {"indices", indices}});
        return builder;
    }

    // The triangle textured through `extension` (EXT_texture_webp, EXT_texture_avif) with image 1
    // (`encoded`, of `mimeType`); image 0 is the PNG `fallback`, the texture's plain source.
    static GltfBuilder codedTexture(const char* extension,
                                    const std::vector<unsigned char>& encoded, const char* mimeType,
                                    bool required, const std::vector<unsigned char>& fallback) {
        GltfBuilder builder = triangle();
        json& primitive = builder.document["meshes"][0]["primitives"][0];
        primitive["attributes"]["TEXCOORD_0"] = builder.addVec2({{0, 0}, {1, 0}, {0, 1}});
        primitive["material"] = 0;
        builder.document["images"] =
            json::array({{{"uri", "data:image/png;base64," + base64(fallback)}},
                         {{"bufferView", builder.addView(encoded)}, {"mimeType", mimeType}}});
        builder.document["textures"] =
            json::array({{{"source", 0}, {"extensions", {{extension, {{"source", 1}}}}}}});
        builder.document["materials"] =
            json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
        builder.useExtension(extension, required);
        return builder;
    }

    // A .gltf with buffer 0 as a data URI (or, with binName, as a .bin beside it).
    std::filesystem::path writeGltf(const std::filesystem::path& file,
                                    const std::string& binName = "") const {
        json out = document;
        out["buffers"] = json::array();
        if (!bin.empty()) {
            json buffer = {{"byteLength", bin.size()}};
            if (binName.empty()) {
                buffer["uri"] = "data:application/octet-stream;base64," + base64(bin);
            } else {
                buffer["uri"] = binName;
                writeBytes(file.parent_path() / binName, bin);
            }
            out["buffers"].push_back(buffer);
        }
        for (const json& extra : extraBuffers) out["buffers"].push_back(extra);
        writeText(file, out.dump());
        return file;
    }

    std::vector<unsigned char> glbBytes() const {
        json out = document;
        out["buffers"] = json::array({{{"byteLength", bin.size()}}});
        for (const json& extra : extraBuffers) out["buffers"].push_back(extra);
        std::string text = out.dump();
        while (text.size() % 4 != 0) text += ' ';
        std::vector<unsigned char> binChunk = bin;
        while (binChunk.size() % 4 != 0) binChunk.push_back(0);
        std::vector<unsigned char> bytes = {'g', 'l', 'T', 'F'};
        auto put32 = [&](std::uint32_t v) {
            for (int i = 0; i < 4; ++i) bytes.push_back((v >> (8 * i)) & 0xff);
        };
        put32(2);
        put32(std::uint32_t(12 + 8 + text.size() + 8 + binChunk.size()));
        put32(std::uint32_t(text.size()));
        put32(0x4E4F534A);
        bytes.insert(bytes.end(), text.begin(), text.end());
        put32(std::uint32_t(binChunk.size()));
        put32(0x004E4942);
        bytes.insert(bytes.end(), binChunk.begin(), binChunk.end());
        return bytes;
    }

    std::filesystem::path writeGlb(const std::filesystem::path& file) const {
        writeBytes(file, glbBytes());
        return file;
    }

    json document;
    std::vector<unsigned char> bin;
    std::vector<json> extraBuffers;
};

}  // namespace flypath::testing
