// OBJ (with its MTL materials and textures: obj_reader.h) and PLY (ply_scan.h), read by flypath,
// and STL, FBX, COLLADA, 3DS and OFF through Assimp, onto the same Model the glTF loader builds,
// under the same limits: the file is read by us (size limit), its counts are checked before
// anything allocates for them where the format states them (the face lines for OBJ, the headers
// of PLY, STL and OFF), Assimp runs in a child process (assimp_import.h, isolated_process.h)
// under its CPU-time and memory limits, every further file opened (an MTL) goes through a
// sandbox, and textures are read and decoded by us like glTF images. Files without faces go to
// the point-cloud reader (point_cloud.h).
#include "assimp_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include "assimp_import.h"
#include "collada_check.h"
#include "file_sandbox.h"
#include "flypath/core/texel.h"
#include "gltf_materials.h"
#include "isolated_process.h"
#include "mesh_placement.h"
#include "model_format.h"
#include "obj_reader.h"
#include "ply_scan.h"
#include "point_cloud.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

// The triangles an OBJ's face lines triangulate to, counted before Assimp reads them.
std::uint64_t objTriangles(const std::vector<unsigned char>& bytes) {
    std::uint64_t triangles = 0;
    std::size_t i = 0;
    const std::size_t n = bytes.size();
    while (i < n) {
        while (i < n && (bytes[i] == ' ' || bytes[i] == '\t')) ++i;
        const bool face =
            i + 1 < n && bytes[i] == 'f' && (bytes[i + 1] == ' ' || bytes[i + 1] == '\t');
        std::uint64_t corners = 0;
        if (face) {
            i += 1;
            bool inToken = false;
            for (; i < n && bytes[i] != '\n'; ++i) {
                const bool space = bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r';
                if (!space && !inToken) ++corners;
                inToken = !space;
            }
            if (corners >= 3) triangles += corners - 2;
        }
        while (i < n && bytes[i] != '\n') ++i;
        ++i;
    }
    return triangles;
}

// The lines of an ASCII STL that start a facet (a triangle each).
std::uint64_t asciiStlFacets(const std::vector<unsigned char>& bytes) {
    std::uint64_t facets = 0;
    const std::size_t n = bytes.size();
    for (std::size_t i = 0; i < n;) {
        while (i < n && (bytes[i] == ' ' || bytes[i] == '\t')) ++i;
        if (n - i >= 6 &&
            std::equal(bytes.begin() + std::ptrdiff_t(i), bytes.begin() + std::ptrdiff_t(i + 5),
                       "facet") &&
            (bytes[i + 5] == ' ' || bytes[i + 5] == '\t')) {
            ++facets;
        }
        while (i < n && bytes[i] != '\n') ++i;
        ++i;
    }
    return facets;
}

// A binary STL's triangle count (after its 80-byte header); the file has at least 84 bytes.
std::uint32_t binaryStlCount(const std::vector<unsigned char>& bytes) {
    std::uint32_t count = 0;
    for (int k = 3; k >= 0; --k) count = (count << 8) | bytes[80 + std::size_t(k)];
    return count;
}

// An ASCII STL starts with "solid"; binary ones may too, but then have exactly the size their
// count gives, or bytes that are not text among their first (a count, a float), as Assimp
// judges it.
bool isAsciiStl(const std::vector<unsigned char>& bytes) {
    const bool solid = bytes.size() >= 5 && std::equal(bytes.begin(), bytes.begin() + 5, "solid");
    if (!solid) return false;
    if (bytes.size() >= 84 && 84 + 50 * std::uint64_t(binaryStlCount(bytes)) == bytes.size()) {
        return false;
    }
    const std::size_t head = std::min<std::size_t>(bytes.size(), 500);
    return std::none_of(bytes.begin(), bytes.begin() + std::ptrdiff_t(head), [](unsigned char c) {
        return c > 127 || (c < 32 && c != '\t' && c != '\n' && c != '\r');
    });
}

Status tooManyTriangles(const std::string& fileLabel, const GltfLoadOptions& options) {
    return fail(fileLabel, "has more triangles than the limit maxTriangles (" +
                               std::to_string(options.maxTriangles) + ")");
}

// The binary STL's triangle count against the limit and the file's size.
Status checkBinaryStl(const std::vector<unsigned char>& bytes, const std::string& fileLabel,
                      const GltfLoadOptions& options) {
    if (bytes.size() < 84) {
        return fail(fileLabel, "is not a valid STL file (" + std::to_string(bytes.size()) +
                                   " bytes: a binary STL has at least 84, an ASCII one starts "
                                   "with \"solid\")");
    }
    const std::uint32_t count = binaryStlCount(bytes);
    if (count > options.maxTriangles) return tooManyTriangles(fileLabel, options);
    const std::uint64_t needed = 84 + 50 * std::uint64_t(count);
    if (needed > bytes.size()) {
        return fail(fileLabel, "is not a valid STL file (its header says " + std::to_string(count) +
                                   " triangles, which take " + std::to_string(needed) +
                                   " bytes, and it has " + std::to_string(bytes.size()) + ")");
    }
    if (count == 0) return fail(fileLabel, "has no triangles");
    return {};
}

// The OFF header's counts ("OFF", then vertices faces edges) against the limit and the bytes
// that follow: a vertex takes at least 6 bytes ("0 0 0\n"), a face at least 8 ("3 0 1 2\n").
Status checkOff(const std::vector<unsigned char>& bytes, const std::string& fileLabel,
                const GltfLoadOptions& options) {
    std::size_t i = 0;
    const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
    auto skipBlankAndComments = [&] {
        while (i < n) {
            if (bytes[i] == '#') {
                while (i < n && bytes[i] != '\n') ++i;
            } else if (std::isspace(bytes[i])) {
                ++i;
            } else {
                break;
            }
        }
    };
    skipBlankAndComments();
    while (i < n && !std::isspace(bytes[i])) ++i;  // the OFF word
    std::uint64_t counts[2] = {0, 0};
    for (std::uint64_t& count : counts) {
        skipBlankAndComments();
        const std::size_t start = i;
        while (i < n && std::isdigit(bytes[i]) && count < (1ull << 40)) {
            count = count * 10 + std::uint64_t(bytes[i++] - '0');
        }
        if (i == start) return {};  // not the plain header: Assimp's reader judges it
    }
    if (counts[1] > options.maxTriangles) return tooManyTriangles(fileLabel, options);
    if (counts[0] * 6 + counts[1] * 8 > bytes.size()) {
        return fail(fileLabel, "is not a valid OFF file (its header says " +
                                   std::to_string(counts[0]) + " vertices and " +
                                   std::to_string(counts[1]) + " faces, more than its " +
                                   std::to_string(bytes.size()) + " bytes can hold)");
    }
    return {};
}

// An ASCII FBX's object connections (`C: "OO",child,parent`) must form a forest: Assimp's
// converter follows them recursively, and a cycle (an object its own parent, say) overflowed
// its stack (fuzz_formats). A binary FBX's cycles are left to the import's child process.
Status checkFbxConnections(const std::vector<unsigned char>& bytes, const std::string& fileLabel) {
    static constexpr char kBinary[] = "Kaydara FBX Binary";
    if (bytes.size() >= sizeof kBinary - 1 &&
        std::memcmp(bytes.data(), kBinary, sizeof kBinary - 1) == 0) {
        return {};
    }
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    // A decimal integer at `i`, moving `i` past it.
    auto integer = [&](std::size_t& i) -> std::optional<long long> {
        const bool negative = i < text.size() && text[i] == '-';
        if (negative) ++i;
        const std::size_t first = i;
        long long value = 0;
        while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) &&
               i - first < 18) {
            value = 10 * value + (text[i++] - '0');
        }
        if (i == first) return std::nullopt;
        return negative ? -value : value;
    };
    std::map<long long, std::vector<long long>> parents;
    for (std::size_t at = text.find("C:"); at != std::string_view::npos;
         at = text.find("C:", at + 2)) {
        std::size_t i = at + 2;
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        if (text.compare(i, 5, "\"OO\",") != 0 && text.compare(i, 5, "\"OP\",") != 0) continue;
        i += 5;
        const std::optional<long long> child = integer(i);
        if (!child || i >= text.size() || text[i++] != ',') continue;
        if (const std::optional<long long> parent = integer(i)) {
            parents[*child].push_back(*parent);
        }
    }
    // Depth-first from every object; an object met again on the current path closes a cycle.
    std::map<long long, int> state;  // 1: on the path, 2: done
    for (const auto& [start, unused] : parents) {
        if (state[start] != 0) continue;
        std::vector<std::pair<long long, std::size_t>> path{{start, 0}};
        state[start] = 1;
        while (!path.empty()) {
            auto& [object, next] = path.back();
            const auto it = parents.find(object);
            if (it == parents.end() || next == it->second.size()) {
                state[object] = 2;
                path.pop_back();
                continue;
            }
            const long long parent = it->second[next++];
            if (state[parent] == 1) {
                return fail(fileLabel, "its connections form a cycle (object " +
                                           std::to_string(object) + " is connected under " +
                                           std::to_string(parent) +
                                           ", which is connected under it): not a valid FBX file");
            }
            if (state[parent] == 0) {
                state[parent] = 1;
                path.emplace_back(parent, 0);
            }
        }
    }
    return {};
}

// What the format's own header or lines say, before Assimp allocates for it. FBX, COLLADA and
// 3DS state no totals; their import is bounded by the child process's limits, and the
// triangles it returns are counted against the limit.
// A PLY's summary goes to `ply`.
Status checkBeforeImport(const std::vector<unsigned char>& bytes, ModelFormat format,
                         const std::string& fileLabel, const GltfLoadOptions& options,
                         ply::Summary& ply) {
    switch (format) {
        case ModelFormat::Ply: {
            Expected<ply::Summary> summary =
                ply::scan(bytes.data(), bytes.size(), fileLabel, options);
            if (!summary) return summary.error();
            ply = std::move(summary).value();
            return {};
        }
        case ModelFormat::Obj:
            if (objTriangles(bytes) > options.maxTriangles)
                return tooManyTriangles(fileLabel, options);
            return {};
        case ModelFormat::Stl: {
            if (!isAsciiStl(bytes)) return checkBinaryStl(bytes, fileLabel, options);
            if (asciiStlFacets(bytes) > options.maxTriangles)
                return tooManyTriangles(fileLabel, options);
            return {};
        }
        case ModelFormat::Off:
            return checkOff(bytes, fileLabel, options);
        case ModelFormat::Fbx:
            return checkFbxConnections(bytes, fileLabel);
        case ModelFormat::Collada:
            return collada::checkArrays(bytes, fileLabel);
        default:
            return {};
    }
}

// Vertices no face uses are dropped (as Assimp drops them), so that they count in no bounds.
void dropUnusedVertices(ply::Mesh& mesh) {
    constexpr std::uint32_t kUnused = ~std::uint32_t{0};
    std::vector<std::uint32_t> newIndex(mesh.positions.size(), kUnused);
    for (const glm::uvec3& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) newIndex[t[k]] = 0;
    }
    if (std::find(newIndex.begin(), newIndex.end(), kUnused) == newIndex.end()) return;
    std::uint32_t kept = 0;
    auto compact = [&](auto& values) {
        if (values.empty()) return;
        for (std::size_t v = 0; v < newIndex.size(); ++v) {
            if (newIndex[v] != kUnused) values[newIndex[v]] = values[v];
        }
        values.resize(kept);
    };
    for (std::uint32_t& index : newIndex) {
        if (index != kUnused) index = kept++;
    }
    compact(mesh.positions);
    compact(mesh.normals);
    compact(mesh.colors);
    compact(mesh.uvs);
    for (glm::uvec3& t : mesh.triangles) t = {newIndex[t.x], newIndex[t.y], newIndex[t.z]};
}

// A PLY read by flypath itself (ply_scan.h), as the scene Assimp would have returned: one mesh
// in one node, no material (flypath's default).
Expected<assimp::ImportedScene> readPly(const std::vector<unsigned char>& bytes,
                                        const std::string& fileLabel,
                                        const GltfLoadOptions& options, const ply::Summary& ply,
                                        const glm::dvec3& shift) {
    Expected<ply::Mesh> read =
        ply::read(bytes.data(), bytes.size(), fileLabel, options, ply, shift);
    if (!read) return read.error();
    dropUnusedVertices(*read);
    assimp::ImportedScene scene;
    scene.loaded = true;
    assimp::ImportedMesh& mesh = scene.meshes.emplace_back();
    mesh.hasTriangles = true;
    mesh.material = 0;
    mesh.positions = std::move(read->positions);
    mesh.normals = std::move(read->normals);
    mesh.uvs = std::move(read->uvs);
    mesh.colors = std::move(read->colors);
    mesh.triangles = std::move(read->triangles);
    assimp::ImportedNode& root = scene.nodes.emplace_back();
    root.transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    root.meshes = {0};
    return scene;
}

glm::dmat4 toGlm(const std::array<float, 16>& m) {
    // Assimp's matrices are row-major (the first four values are the first row); glm's are
    // column-major.
    glm::dmat4 out;
    for (int row = 0; row < 4; ++row) {
        for (int column = 0; column < 4; ++column) out[column][row] = m[4 * row + column];
    }
    return out;
}

class Builder {
public:
    Builder(assimp::ImportedScene& scene, const files::Sandbox& sandbox,
            const std::string& fileLabel, const GltfLoadOptions& options, Model& model)
        : scene_(scene),
          sandbox_(sandbox),
          fileLabel_(fileLabel),
          options_(options),
          model_(model) {}

    Status run(const glm::dmat4& placement, bool recentre) {
        if (auto s = buildMaterials(); !s) return s;
        usesLeft_.assign(scene_.meshes.size(), 0);
        for (const assimp::ImportedNode& node : scene_.nodes) {
            for (const std::uint32_t mesh : node.meshes) {
                if (mesh < usesLeft_.size()) ++usesLeft_[mesh];
            }
        }
        std::vector<glm::dmat4> worlds;
        worlds.reserve(scene_.nodes.size());
        for (const assimp::ImportedNode& node : scene_.nodes) {
            const glm::dmat4& parent = node.parent < 0 ? placement : worlds[node.parent];
            worlds.push_back(parent * toGlm(node.transform));
        }
        const glm::dmat4 recentred =
            glm::translate(glm::dmat4(1.0), -recentringOrigin(worlds, recentre));
        std::set<unsigned> warned;
        for (std::size_t n = 0; n < scene_.nodes.size(); ++n) {
            for (const std::uint32_t mesh : scene_.nodes[n].meshes) {
                if (auto s = addMesh(mesh, recentred * worlds[n], warned); !s) return s;
            }
        }
        if (model_.meshes.empty()) {
            return fail(fileLabel_, std::string("has no triangles") +
                                        (skippedPrimitives_ ? " (its points and lines are not "
                                                              "supported: flypath renders "
                                                              "triangles only)"
                                                            : ""));
        }
        return {};
    }

private:
    void warn(const std::string& what) { model_.warnings.push_back(fileLabel_ + ": " + what); }

    // The model's origin (ModelLoadOptions::recentre) over the meshes the nodes place; zero
    // when it is not re-centred.
    glm::dvec3 recentringOrigin(const std::vector<glm::dmat4>& worlds, bool recentre) {
        if (!recentre) return glm::dvec3(0.0);
        mesh::PlacedBounds bounds;
        for (std::size_t n = 0; n < scene_.nodes.size(); ++n) {
            for (const std::uint32_t mesh : scene_.nodes[n].meshes) {
                if (mesh < scene_.meshes.size() && scene_.meshes[mesh].hasTriangles)
                    bounds.add(scene_.meshes[mesh].positions, worlds[n]);
            }
        }
        model_.origin = bounds.centre();
        return model_.origin;
    }

    Status buildMaterials() {
        materialOf_.assign(scene_.materials.size(), -1);
        for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
            const assimp::ImportedMaterial& source = scene_.materials[i];
            if (assimp::isStandInMaterial(source.name)) continue;  // flypath's default material
            Material material;
            if (source.diffuse) material.baseColorFactor = glm::vec4(glm::vec3(*source.diffuse), 1);
            if (source.opacity) material.baseColorFactor.a = *source.opacity;
            for (int c = 0; c < 4; ++c) {
                const float v = material.baseColorFactor[c];
                if (!(v >= 0.0f && v <= 1.0f)) {
                    warn("material \"" + source.name + "\" has a colour outside 0..1; clamped");
                    material.baseColorFactor[c] =
                        std::clamp(std::isfinite(v) ? v : 1.0f, 0.0f, 1.0f);
                }
            }
            // MTL `d` (and `Tr`, which Assimp reads as 1 - d): a share of the light let through.
            if (material.baseColorFactor.a < 1.0f) material.alphaMode = AlphaMode::Blend;
            if (source.diffuseTexture) {
                Expected<int> texture = textureFor(*source.diffuseTexture, source.name);
                if (!texture) return texture.error();
                material.baseColorTexture = *texture;
            }
            model_.materials.push_back(material);
            materialOf_[i] = static_cast<int>(model_.materials.size() - 1);
        }
        return {};
    }

    Expected<int> textureFor(std::string path, const std::string& material) {
        // Material libraries written on Windows separate folders with backslashes.
        std::replace(path.begin(), path.end(), '\\', '/');
        auto cached = textureOfPath_.find(path);
        if (cached != textureOfPath_.end()) return cached->second;
        const std::string label = "material \"" + material + "\" texture \"" + path + "\"";
        int texture = -1;
        if (!path.empty() && path[0] == '*') {
            const std::vector<unsigned char>* image = embeddedImage(path);
            if (image == nullptr) {
                warn(label + " is an embedded image flypath cannot read; using no texture");
            } else {
                Expected<int> decoded = gltf::addTexture(image->data(), image->size(), label,
                                                         fileLabel_, options_, model_);
                if (!decoded) return decoded.error();
                texture = *decoded;
            }
        } else if (auto reason = sandbox_.refusal(path)) {
            if (reason->find("not allowed") != std::string::npos)
                return fail(fileLabel_, label + " " + *reason);
            warn(label + " " + *reason + "; using no texture");
        } else {
            std::vector<unsigned char> bytes;
            if (auto why =
                    files::readWholeFile(sandbox_.resolve(path), options_.maxFileBytes, bytes)) {
                warn(label + " " + *why + "; using no texture");
            } else {
                Expected<int> decoded = gltf::addTexture(bytes.data(), bytes.size(), label,
                                                         fileLabel_, options_, model_);
                if (!decoded) return decoded.error();
                texture = *decoded;
            }
        }
        textureOfPath_.emplace(path, texture);
        return texture;
    }

    // The encoded image "*N" names, or nothing (out of range, or raw texels).
    const std::vector<unsigned char>* embeddedImage(const std::string& path) const {
        std::size_t index = 0;
        for (std::size_t i = 1; i < path.size(); ++i) {
            if (!std::isdigit(static_cast<unsigned char>(path[i])) ||
                index > scene_.embedded.size())
                return nullptr;
            index = index * 10 + std::size_t(path[i] - '0');
        }
        if (path.size() < 2 || index >= scene_.embedded.size() || scene_.embedded[index].empty())
            return nullptr;
        return &scene_.embedded[index];
    }

    Status addMesh(std::uint32_t index, const glm::dmat4& worldFromMesh,
                   std::set<unsigned>& warned) {
        if (index >= scene_.meshes.size()) {
            return fail(fileLabel_, "Assimp returned a broken scene");
        }
        assimp::ImportedMesh& source = scene_.meshes[index];
        const std::string where = "mesh " + std::to_string(index) +
                                  (source.name.empty() ? "" : " (\"" + source.name + "\")");
        if (!source.hasTriangles) {
            ++skippedPrimitives_;
            if (warned.insert(index).second) {
                warn(where + " holds points or lines, which flypath does not support; skipped");
            }
            return {};
        }
        const std::size_t vertices = source.positions.size();
        const bool broken = (!source.normals.empty() && source.normals.size() != vertices) ||
                            (!source.uvs.empty() && source.uvs.size() != vertices) ||
                            (!source.colors.empty() && source.colors.size() != vertices);
        if (broken) return fail(fileLabel_, "Assimp returned a broken scene (" + where + ")");
        for (std::size_t t = 0; t < source.triangles.size(); ++t) {
            const glm::uvec3& triangle = source.triangles[t];
            if (triangle.x >= vertices || triangle.y >= vertices || triangle.z >= vertices) {
                return fail(fileLabel_, where + " triangle " + std::to_string(t) +
                                            " refers to a vertex past its " +
                                            std::to_string(vertices));
            }
        }
        if (source.triangles.empty()) return {};
        if (!precisionWarned_) {
            if (auto lost = mesh::lostPrecision(source.positions, source.triangles)) {
                warn(where + ": " + *lost);
                precisionWarned_ = true;
            }
        }
        // A node may show a mesh more than once: only the last use takes its arrays.
        mesh::Geometry geometry = geometryOf(source, --usesLeft_[index] == 0);
        triangles_ += geometry.triangles.size();
        if (triangles_ > options_.maxTriangles) {
            return fail(fileLabel_, "has more triangles than the limit maxTriangles (" +
                                        std::to_string(options_.maxTriangles) + ")");
        }
        geometry.material =
            source.material < materialOf_.size() ? materialOf_[source.material] : -1;
        Expected<TriangleMesh> placed = mesh::place(std::move(geometry), worldFromMesh, fileLabel_,
                                                    "the placement moves " + where);
        if (!placed) return placed.error();
        model_.meshes.push_back(std::move(placed).value());
        return {};
    }

    template <class T>
    static std::vector<T> take(std::vector<T>& from, bool move) {
        return move ? std::move(from) : std::vector<T>(from);
    }

    // The mesh's arrays as mesh::place takes them: moved on its last use, else copied.
    static mesh::Geometry geometryOf(assimp::ImportedMesh& source, bool move) {
        mesh::Geometry geometry;
        geometry.positions = take(source.positions, move);
        geometry.positions.reserve(geometry.positions.size() + 1);  // mesh::place keeps a spare
        geometry.normals = take(source.normals, move);
        geometry.uvs = take(source.uvs, move);
        geometry.triangles = take(source.triangles, move);
        geometry.colors.reserve(source.colors.size());
        for (const glm::vec4& c : source.colors) {
            // 8-bit vertex colours are sRGB-encoded, as images are; flypath's are linear.
            geometry.colors.emplace_back(srgbToLinear(std::clamp(c.r, 0.0f, 1.0f)),
                                         srgbToLinear(std::clamp(c.g, 0.0f, 1.0f)),
                                         srgbToLinear(std::clamp(c.b, 0.0f, 1.0f)),
                                         std::clamp(c.a, 0.0f, 1.0f));
        }
        return geometry;
    }

    assimp::ImportedScene& scene_;
    const files::Sandbox& sandbox_;
    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    Model& model_;
    std::vector<int> materialOf_;
    std::map<std::string, int> textureOfPath_;
    std::vector<std::size_t> usesLeft_;  // per mesh, the nodes still to show it
    std::uint64_t triangles_ = 0;
    int skippedPrimitives_ = 0;
    bool precisionWarned_ = false;
};

// Assimp on the file's bytes: in a child process (isolated_process.h) unless the options keep it
// here (the fuzz targets, whose sanitizers must see what happens inside).
Expected<assimp::ImportedScene> runAssimp(const std::vector<unsigned char>& bytes,
                                          ModelFormat format, const fs::path& file,
                                          const files::Sandbox& sandbox,
                                          const GltfLoadOptions& options) {
    const std::string name = file.stem().string() + formatExtension(format);
    if (!options.isolateImporters) {
        return assimp::importScene(bytes, name, sandbox, options.maxFileBytes);
    }
    isolation::Limits limits;
    limits.cpuSeconds = options.importSeconds;
    limits.memoryBytes = options.importMemoryBytes;
    Expected<std::vector<unsigned char>> result = isolation::runInChildProcess(
        [&] {
            return assimp::encode(assimp::importScene(bytes, name, sandbox, options.maxFileBytes));
        },
        limits);
    const std::string importer =
        std::string("the ") + formatName(format) + " importer (Assimp) failed on this file: ";
    if (!result) {
        Error error = result.error();
        error.message = file.string() + ": " + importer + error.message;
        return error;
    }
    std::optional<assimp::ImportedScene> scene = assimp::decode(result.value());
    if (!scene) return fail(file.string(), importer + "it returned an incomplete result");
    return std::move(*scene);
}

// Warnings for the material libraries Assimp could not read, one a library. When the OBJ's own
// is missing, Assimp tries the one named after the model ("<stem>.mtl"): that attempt is no
// library the file names, so it is reported only as what was used instead.
void warnAboutLibraries(const std::vector<assimp::OpenedFile>& opened, const fs::path& file,
                        Model& model) {
    const std::string fallback = file.stem().string() + ".mtl";
    bool fallbackRead = false;
    bool otherRefused = false;
    for (const assimp::OpenedFile& library : opened) {
        fallbackRead = fallbackRead || (library.name == fallback && library.refusal.empty());
        otherRefused = otherRefused || (library.name != fallback && !library.refusal.empty());
    }
    std::set<std::string> reported;
    for (const assimp::OpenedFile& library : opened) {
        if (library.refusal.empty() || (library.name == fallback && otherRefused)) continue;
        if (!reported.insert(library.name).second) continue;
        model.warnings.push_back(
            file.string() + ": material library \"" + library.name + "\" " + library.refusal +
            (fallbackRead ? "; using \"" + fallback + "\", named after the model, instead"
                          : "; using the default material"));
    }
}

}  // namespace

Expected<Model> loadAssimpModel(const fs::path& file, ModelFormat format,
                                const GltfLoadOptions& options, const glm::mat4& placement) {
    const std::string fileLabel = file.string();
    try {
        std::vector<unsigned char> bytes;
        if (auto reason = files::readWholeFile(file, options.maxFileBytes, bytes)) {
            return fail(fileLabel, *reason);
        }
        if (bytes.empty()) return fail(fileLabel, "is empty");
        ply::Summary ply;
        if (auto s = checkBeforeImport(bytes, format, fileLabel, options, ply); !s)
            return s.error();
        // Without faces, a PLY's vertices and an OBJ's v lines are a point cloud.
        if ((format == ModelFormat::Ply && ply.faces == 0) ||
            (format == ModelFormat::Obj && objTriangles(bytes) == 0)) {
            Expected<points::Cloud> cloud =
                format == ModelFormat::Ply
                    ? ply::readVertices(bytes.data(), bytes.size(), fileLabel, options, ply)
                    : points::readObjVertices(bytes, fileLabel, options);
            if (!cloud) return cloud.error();
            for (std::string& warning : ply.warnings) cloud->warnings.push_back(warning);
            bytes = {};
            return points::toModel(std::move(cloud).value(), glm::dmat4(placement), fileLabel,
                                   options);
        }
        // PLY and OBJ are read by flypath itself, in this process and without copies of the
        // file; the other formats by Assimp, in a child process.
        glm::dvec3 shift = format == ModelFormat::Ply ? ply::shiftOf(ply) : glm::dvec3(0.0);

        files::Sandbox sandbox(fs::weakly_canonical(fs::absolute(file)).parent_path(),
                               options.allowExternalFiles);
        Expected<assimp::ImportedScene> scene =
            format == ModelFormat::Ply ? readPly(bytes, fileLabel, options, ply, shift)
            : format == ModelFormat::Obj
                ? obj::read(bytes, fileLabel, file.stem().string(), sandbox, options, shift)
                : runAssimp(bytes, format, file, sandbox, options);
        if (!scene) return scene.error();
        for (const assimp::OpenedFile& library : scene->opened) {
            if (library.refusal.find("not allowed") != std::string::npos) {
                return fail(fileLabel,
                            "material library \"" + library.name + "\" " + library.refusal);
            }
        }
        if (!scene->loaded) {
            return fail(fileLabel, std::string("is not a valid ") + formatName(format) +
                                       " file (Assimp's " + formatName(format) +
                                       " importer: " + scene->importerError + ")");
        }
        bytes = {};
        Model model;
        model.warnings = std::move(ply.warnings);
        warnAboutLibraries(scene->opened, file, model);
        Builder builder(*scene, sandbox, fileLabel, options, model);
        const glm::dmat4 worldFromShifted =
            glm::dmat4(placement) * glm::translate(glm::dmat4(1.0), shift);
        if (auto s = builder.run(worldFromShifted, options.recentre); !s) return s.error();
        return model;
    } catch (const std::bad_alloc&) {
        return fail(fileLabel, "needs more memory than is available");
    } catch (const std::exception& exception) {
        return fail(fileLabel, std::string("could not be loaded: ") + exception.what());
    }
}

}  // namespace flypath
