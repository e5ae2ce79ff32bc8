// Writes the glTF fuzzers' compressed seeds: a small grid as KHR_draco_mesh_compression (both
// Draco methods) and as EXT_meshopt_compression (every mode, the octahedral and exponential
// filters, a fallback buffer), and a textured quad whose texture is WebP or AVIF, each as .gltf
// and .glb. Python cannot write these (they need the libraries' encoders), so scripts/fuzz.sh
// builds and runs this next to fuzz_seeds.py.
//   fuzz_compressed_seeds OUT_DIR   (writes OUT_DIR/gltf_text/*.gltf, OUT_DIR/gltf_binary/*.glb)
#include <avif/avif.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>
#include <webp/encode.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/compressed_gltf.h"  // the tests' glTF builders (tests/support)
#include "support/gltf_builder.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using namespace flypath::testing;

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

// A document with node 0 showing mesh 0, which the caller adds.
GltfBuilder baseDocument() {
    GltfBuilder builder;
    builder.document["asset"]["generator"] = "fuzz/compressed_seeds.cpp";
    builder.setScene({builder.addNode({{"mesh", 0}})});
    return builder;
}

// The document as .gltf (buffer 0 a data URI) and as .glb.
void write(const fs::path& out, const std::string& name, const GltfBuilder& builder) {
    fs::create_directories(out / "gltf_text");
    builder.writeGltf(out / "gltf_text" / (name + ".gltf"));
    fs::create_directories(out / "gltf_binary");
    builder.writeGlb(out / "gltf_binary" / (name + ".glb"));
}

void writeDraco(const fs::path& out, const Grid& g, int method, const std::string& name) {
    draco::Mesh mesh;
    mesh.set_num_points(int(g.vertices));
    auto add = [&](draco::GeometryAttribute::Type type, int components, const float* values,
                   int stride) {
        return int(addDracoAttribute(mesh, type, components, draco::DT_FLOAT32, false, values,
                                     sizeof(float) * stride)
                       ->unique_id());
    };
    const json ids = {
        {"POSITION", add(draco::GeometryAttribute::POSITION, 3, g.positions.data(), 3)},
        {"NORMAL", add(draco::GeometryAttribute::NORMAL, 3, g.normals.data(), 4)},
        {"TEXCOORD_0", add(draco::GeometryAttribute::TEX_COORD, 2, g.uvs.data(), 2)}};
    addDracoFaces(mesh, g.indices);
    draco::Encoder encoder;
    encoder.SetEncodingMethod(method);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 12);
    draco::EncoderBuffer buffer;
    if (!encoder.EncodeMeshToBuffer(mesh, &buffer).ok()) return;
    GltfBuilder d = baseDocument();
    const int view = d.addView(std::vector<char>(buffer.data(), buffer.data() + buffer.size()));
    const json attributes = {{"POSITION", d.addAccessor(-1, kFloat, g.vertices, "VEC3")},
                             {"NORMAL", d.addAccessor(-1, kFloat, g.vertices, "VEC3")},
                             {"TEXCOORD_0", d.addAccessor(-1, kFloat, g.vertices, "VEC2")}};
    const int indices = d.addAccessor(-1, kUnsignedInt, g.indices.size(), "SCALAR");
    d.addMesh({{"attributes", attributes},
               {"indices", indices},
               {"extensions",
                {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", ids}}}}}});
    d.useExtension("KHR_draco_mesh_compression", true);
    write(out, name, d);
}

void writeMeshopt(const fs::path& out, const Grid& g, const char* indexMode,
                  const std::string& name) {
    GltfBuilder d = baseDocument();
    std::size_t fallback = 0;
    auto view = [&](const std::vector<unsigned char>& data, std::size_t count, std::size_t stride,
                    const char* mode, const char* filter, bool attributes) {
        return addMeshoptView(d, data, count, stride, mode, filter, attributes, fallback);
    };
    const std::size_t n = g.vertices;
    std::vector<std::int8_t> oct(n * 4);
    meshopt_encodeFilterOct(oct.data(), n, 4, 8, g.normals.data());
    std::vector<std::uint32_t> exp(n * 2);
    meshopt_encodeFilterExp(exp.data(), n, 8, 14, g.uvs.data());
    const std::vector<unsigned char> idx =
        meshoptIndices(g.indices, n, std::string(indexMode) == "TRIANGLES");
    const json attributes = {
        {"POSITION", d.addAccessor(view(meshoptVertices(g.positions.data(), n, 12), n, 12,
                                        "ATTRIBUTES", nullptr, true),
                                   kFloat, n, "VEC3")},
        {"NORMAL", d.addAccessor(view(meshoptVertices(oct.data(), n, 4), n, 4, "ATTRIBUTES",
                                      "OCTAHEDRAL", true),
                                 kByte, n, "VEC3", {{"normalized", true}})},
        {"TEXCOORD_0", d.addAccessor(view(meshoptVertices(exp.data(), n, 8), n, 8, "ATTRIBUTES",
                                          "EXPONENTIAL", true),
                                     kFloat, n, "VEC2")}};
    const int indices = d.addAccessor(view(idx, g.indices.size(), 2, indexMode, nullptr, false),
                                      kUnsignedShort, g.indices.size(), "SCALAR");
    d.addMesh({{"attributes", attributes}, {"indices", indices}});
    d.useExtension("EXT_meshopt_compression", true);
    d.useExtension("KHR_mesh_quantization", true);
    d.extraBuffers.push_back({{"byteLength", fallback},
                              {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    write(out, name, d);
}

}  // namespace

// A 4x4 gradient, encoded.
std::vector<unsigned char> gradientRgba() {
    std::vector<unsigned char> rgba;
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 4; ++x) {
            rgba.insert(rgba.end(), {static_cast<unsigned char>(60 * x),
                                     static_cast<unsigned char>(60 * y), 200, 255});
        }
    }
    return rgba;
}

std::vector<unsigned char> webp(const std::vector<unsigned char>& rgba) {
    std::uint8_t* out = nullptr;
    const std::size_t size = WebPEncodeRGBA(rgba.data(), 4, 4, 16, 80.0f, &out);
    std::vector<unsigned char> bytes(out, out + size);
    WebPFree(out);
    return bytes;
}

std::vector<unsigned char> avif(const std::vector<unsigned char>& rgba) {
    avifImage* image = avifImageCreate(4, 4, 8, AVIF_PIXEL_FORMAT_YUV420);
    avifRGBImage rgb;
    avifRGBImageSetDefaults(&rgb, image);
    rgb.format = AVIF_RGB_FORMAT_RGBA;
    rgb.pixels = const_cast<std::uint8_t*>(rgba.data());
    rgb.rowBytes = 16;
    avifImageRGBToYUV(image, &rgb);
    avifEncoder* encoder = avifEncoderCreate();
    encoder->speed = AVIF_SPEED_FASTEST;
    avifRWData output = AVIF_DATA_EMPTY;
    std::vector<unsigned char> bytes;
    if (avifEncoderWrite(encoder, image, &output) == AVIF_RESULT_OK) {
        bytes.assign(output.data, output.data + output.size);
    }
    avifRWDataFree(&output);
    avifEncoderDestroy(encoder);
    avifImageDestroy(image);
    return bytes;
}

// The triangle textured through EXTENSION with image 1 (ENCODED, MIME); image 0 is a PNG fallback.
void writeCodedTexture(const fs::path& out, const char* extension,
                       const std::vector<unsigned char>& encoded, const char* mime,
                       const std::string& name) {
    const GltfBuilder builder =
        GltfBuilder::codedTexture(extension, encoded, mime, false, pngBytes(4, 4, gradientRgba()));
    write(out, name, builder);
}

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
    writeCodedTexture(out, "EXT_texture_webp", webp(gradientRgba()), "image/webp", "texture_webp");
    writeCodedTexture(out, "EXT_texture_avif", avif(gradientRgba()), "image/avif", "texture_avif");
    return 0;
}
