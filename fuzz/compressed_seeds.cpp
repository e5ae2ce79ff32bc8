// Writes the glTF fuzzers' compressed seeds: a small grid as KHR_draco_mesh_compression (both
// Draco methods) and as EXT_meshopt_compression (every mode, the octahedral and exponential
// filters, a fallback buffer), each as .gltf and .glb. Python cannot write these (they need the
// libraries' encoders), so scripts/fuzz.sh builds and runs this next to fuzz_seeds.py.
//   fuzz_compressed_seeds OUT_DIR   (writes OUT_DIR/gltf_text/*.gltf, OUT_DIR/gltf_binary/*.glb)
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Grid {
    std::vector<float> positions;  // xyz
    std::vector<float> normals;    // xyz0
    std::vector<float> uvs;        // uv
    std::vector<std::uint32_t> indices;
    std::size_t vertices = 0;
};

Grid grid(int n) {
    Grid g;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const float x = float(i) / float(n - 1), y = float(j) / float(n - 1);
            g.positions.insert(g.positions.end(), {x, y, 0.1f * std::sin(3.0f * x)});
            g.normals.insert(g.normals.end(), {0.0f, 0.0f, 1.0f, 0.0f});
            g.uvs.insert(g.uvs.end(), {x, 1.0f - y});
        }
    }
    for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i) {
            const std::uint32_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
            g.indices.insert(g.indices.end(), {a, b, d, a, d, c});
        }
    }
    g.vertices = std::size_t(n) * n;
    return g;
}

std::string base64(const std::vector<unsigned char>& bytes) {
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

// One document with buffer 0 = `bin`, written as .gltf (data URI) and as .glb.
void write(const fs::path& out, const std::string& name, json document,
           const std::vector<unsigned char>& bin, const std::vector<json>& extraBuffers) {
    json text = document;
    text["buffers"] =
        json::array({{{"byteLength", bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    for (const json& b : extraBuffers) text["buffers"].push_back(b);
    fs::create_directories(out / "gltf_text");
    std::ofstream(out / "gltf_text" / (name + ".gltf")) << text.dump(1);

    document["buffers"] = json::array({{{"byteLength", bin.size()}}});
    for (const json& b : extraBuffers) document["buffers"].push_back(b);
    std::string chunk = document.dump();
    while (chunk.size() % 4 != 0) chunk += ' ';
    std::vector<unsigned char> binChunk = bin;
    while (binChunk.size() % 4 != 0) binChunk.push_back(0);
    std::vector<unsigned char> glb = {'g', 'l', 'T', 'F'};
    auto put32 = [&](std::uint32_t v) {
        for (int k = 0; k < 4; ++k) glb.push_back((v >> (8 * k)) & 0xff);
    };
    put32(2);
    put32(std::uint32_t(28 + chunk.size() + binChunk.size()));
    put32(std::uint32_t(chunk.size()));
    put32(0x4E4F534Au);
    glb.insert(glb.end(), chunk.begin(), chunk.end());
    put32(std::uint32_t(binChunk.size()));
    put32(0x004E4942u);
    glb.insert(glb.end(), binChunk.begin(), binChunk.end());
    fs::create_directories(out / "gltf_binary");
    std::ofstream file(out / "gltf_binary" / (name + ".glb"), std::ios::binary);
    file.write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
}

json baseDocument() {
    return {{"asset", {{"version", "2.0"}, {"generator", "fuzz/compressed_seeds.cpp"}}},
            {"bufferViews", json::array()},
            {"accessors", json::array()},
            {"nodes", json::array({{{"mesh", 0}}})},
            {"scenes", json::array({{{"nodes", {0}}}})},
            {"scene", 0}};
}

int addAccessor(json& d, int view, int componentType, std::size_t count, const char* type,
                bool normalized = false) {
    json a = {{"componentType", componentType}, {"count", count}, {"type", type}};
    if (view >= 0) a["bufferView"] = view;
    if (normalized) a["normalized"] = true;
    d["accessors"].push_back(a);
    return int(d["accessors"].size()) - 1;
}

void writeDraco(const fs::path& out, const Grid& g, int method, const std::string& name) {
    draco::Mesh mesh;
    const int n = int(g.vertices);
    mesh.set_num_points(n);
    auto add = [&](draco::GeometryAttribute::Type type, int components, const float* values,
                   int stride) {
        draco::GeometryAttribute attribute;
        attribute.Init(type, nullptr, components, draco::DT_FLOAT32, false, 4 * components, 0);
        const int id = mesh.AddAttribute(attribute, true, n);
        for (int v = 0; v < n; ++v) {
            mesh.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v),
                                                  values + v * stride);
        }
        return int(mesh.attribute(id)->unique_id());
    };
    const json ids = {
        {"POSITION", add(draco::GeometryAttribute::POSITION, 3, g.positions.data(), 3)},
        {"NORMAL", add(draco::GeometryAttribute::NORMAL, 3, g.normals.data(), 4)},
        {"TEXCOORD_0", add(draco::GeometryAttribute::TEX_COORD, 2, g.uvs.data(), 2)}};
    for (std::size_t i = 0; i < g.indices.size(); i += 3) {
        draco::Mesh::Face face;
        for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(g.indices[i + k]);
        mesh.AddFace(face);
    }
    draco::Encoder encoder;
    encoder.SetEncodingMethod(method);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 12);
    draco::EncoderBuffer buffer;
    if (!encoder.EncodeMeshToBuffer(mesh, &buffer).ok()) return;
    const std::vector<unsigned char> bin(buffer.data(), buffer.data() + buffer.size());
    json d = baseDocument();
    d["bufferViews"].push_back({{"buffer", 0}, {"byteLength", bin.size()}});
    const json attributes = {{"POSITION", addAccessor(d, -1, 5126, g.vertices, "VEC3")},
                             {"NORMAL", addAccessor(d, -1, 5126, g.vertices, "VEC3")},
                             {"TEXCOORD_0", addAccessor(d, -1, 5126, g.vertices, "VEC2")}};
    const int indices = addAccessor(d, -1, 5125, g.indices.size(), "SCALAR");
    d["meshes"] = json::array(
        {{{"primitives",
           {{{"attributes", attributes},
             {"indices", indices},
             {"extensions",
              {{"KHR_draco_mesh_compression", {{"bufferView", 0}, {"attributes", ids}}}}}}}}}});
    d["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    d["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    write(out, name, d, bin, {});
}

void writeMeshopt(const fs::path& out, const Grid& g, const char* indexMode,
                  const std::string& name) {
    json d = baseDocument();
    std::vector<unsigned char> bin;
    std::size_t fallback = 0;
    auto view = [&](const std::vector<unsigned char>& data, std::size_t count, std::size_t stride,
                    const char* mode, const char* filter, bool attributes) {
        while (bin.size() % 4 != 0) bin.push_back(0);
        json ext = {{"buffer", 0},          {"byteOffset", bin.size()}, {"byteLength", data.size()},
                    {"byteStride", stride}, {"count", count},           {"mode", mode}};
        if (filter) ext["filter"] = filter;
        bin.insert(bin.end(), data.begin(), data.end());
        json v = {{"buffer", 1},
                  {"byteOffset", fallback},
                  {"byteLength", count * stride},
                  {"extensions", {{"EXT_meshopt_compression", ext}}}};
        if (attributes) v["byteStride"] = stride;
        fallback += (count * stride + 3) / 4 * 4;
        d["bufferViews"].push_back(v);
        return int(d["bufferViews"].size()) - 1;
    };
    auto vertices = [](const void* data, std::size_t count, std::size_t stride) {
        std::vector<unsigned char> b(meshopt_encodeVertexBufferBound(count, stride));
        b.resize(meshopt_encodeVertexBuffer(b.data(), b.size(), data, count, stride));
        return b;
    };
    const std::size_t n = g.vertices;
    std::vector<std::int8_t> oct(n * 4);
    meshopt_encodeFilterOct(oct.data(), n, 4, 8, g.normals.data());
    std::vector<std::uint32_t> exp(n * 2);
    meshopt_encodeFilterExp(exp.data(), n, 8, 14, g.uvs.data());
    std::vector<unsigned char> idx;
    if (std::string(indexMode) == "TRIANGLES") {
        idx.resize(meshopt_encodeIndexBufferBound(g.indices.size(), n));
        idx.resize(
            meshopt_encodeIndexBuffer(idx.data(), idx.size(), g.indices.data(), g.indices.size()));
    } else {
        idx.resize(meshopt_encodeIndexSequenceBound(g.indices.size(), n));
        idx.resize(meshopt_encodeIndexSequence(idx.data(), idx.size(), g.indices.data(),
                                               g.indices.size()));
    }
    const json attributes = {
        {"POSITION",
         addAccessor(d,
                     view(vertices(g.positions.data(), n, 12), n, 12, "ATTRIBUTES", nullptr, true),
                     5126, n, "VEC3")},
        {"NORMAL",
         addAccessor(d, view(vertices(oct.data(), n, 4), n, 4, "ATTRIBUTES", "OCTAHEDRAL", true),
                     5120, n, "VEC3", true)},
        {"TEXCOORD_0",
         addAccessor(d, view(vertices(exp.data(), n, 8), n, 8, "ATTRIBUTES", "EXPONENTIAL", true),
                     5126, n, "VEC2")}};
    const int indices = addAccessor(d, view(idx, g.indices.size(), 2, indexMode, nullptr, false),
                                    5123, g.indices.size(), "SCALAR");
    d["meshes"] =
        json::array({{{"primitives", {{{"attributes", attributes}, {"indices", indices}}}}}});
    d["extensionsUsed"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    d["extensionsRequired"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    write(out, name, d, bin,
          {{{"byteLength", fallback},
            {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_compressed_seeds OUT_DIR\n");
        return 2;
    }
    const fs::path out = argv[1];
    const Grid g = grid(5);
    writeDraco(out, g, draco::MESH_EDGEBREAKER_ENCODING, "draco_edgebreaker");
    writeDraco(out, g, draco::MESH_SEQUENTIAL_ENCODING, "draco_sequential");
    writeMeshopt(out, g, "TRIANGLES", "meshopt_triangles");
    writeMeshopt(out, g, "INDICES", "meshopt_indices");
    return 0;
}
