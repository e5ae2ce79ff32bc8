// OBJ (with its MTL materials and textures) and PLY (with vertex colours) through Assimp, onto
// the same Model the glTF loader builds, under the same limits: the file is read by us (size
// limit), its counts are checked before Assimp allocates for them (ply_scan.h for PLY, the face
// lines for OBJ), every further file Assimp opens (the MTL) goes through a sandboxing IOSystem,
// and textures are read and decoded by us like glTF images.
#include "assimp_loader.h"

#include <assimp/MemoryIOWrapper.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "file_sandbox.h"
#include "gltf_materials.h"
#include "mesh_placement.h"
#include "ply_scan.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

std::string oneLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && (text.back() == ' ' || text.back() == '\r')) text.pop_back();
    return text;
}

// The name Assimp gives the buffer of ReadFileFromMemory; it also looks for "<name>.mtl".
constexpr const char* kMemoryFileName = "$$$___magic___$$$";

// Every file Assimp opens besides the model itself: read whole (at most maxFileBytes) from the
// model's folder, or refused with the reason kept for the error message.
class SandboxIOSystem : public Assimp::IOSystem {
public:
    SandboxIOSystem(const files::Sandbox& sandbox, std::uint64_t maxFileBytes)
        : sandbox_(sandbox), maxFileBytes_(maxFileBytes) {}

    std::map<std::string, std::string> refusals;  // as Assimp named the file -> why

    bool Exists(const char* file) const override {
        return file != nullptr && !sandbox_.refusal(file).has_value();
    }
    char getOsSeparator() const override { return '/'; }

    Assimp::IOStream* Open(const char* file, const char* mode) override {
        if (file == nullptr) return nullptr;
        if (mode == nullptr || std::strpbrk(mode, "wa+") != nullptr) {
            refusals[file] = "would be written (flypath never writes files while loading)";
            return nullptr;
        }
        if (auto reason = sandbox_.refusal(file)) {
            refusals[file] = *reason;
            return nullptr;
        }
        std::vector<unsigned char> bytes;
        if (auto reason = files::readWholeFile(sandbox_.resolve(file), maxFileBytes_, bytes)) {
            refusals[file] = *reason;
            return nullptr;
        }
        auto* buffer = new std::uint8_t[std::max<std::size_t>(bytes.size(), 1)];
        if (!bytes.empty()) std::memcpy(buffer, bytes.data(), bytes.size());
        return new Assimp::MemoryIOStream(buffer, bytes.size(), true);
    }

    void Close(Assimp::IOStream* stream) override { delete stream; }

private:
    const files::Sandbox& sandbox_;
    std::uint64_t maxFileBytes_;
};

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

glm::dmat4 toGlm(const aiMatrix4x4& m) {
    // Assimp's matrices are row-major (a1..a4 is the first row); glm's are column-major.
    return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4,
                      m.b4, m.c4, m.d4);
}

class Builder {
public:
    Builder(const aiScene& scene, const files::Sandbox& sandbox, const std::string& fileLabel,
            const GltfLoadOptions& options, Model& model)
        : scene_(scene),
          sandbox_(sandbox),
          fileLabel_(fileLabel),
          options_(options),
          model_(model) {}

    Status run(const glm::dmat4& placement) {
        if (auto s = buildMaterials(); !s) return s;
        std::vector<std::pair<const aiNode*, glm::dmat4>> stack;
        if (scene_.mRootNode != nullptr) stack.emplace_back(scene_.mRootNode, placement);
        std::set<unsigned> warned;
        std::size_t visited = 0;
        while (!stack.empty()) {
            const auto [node, parent] = stack.back();
            stack.pop_back();
            const glm::dmat4 world = parent * toGlm(node->mTransformation);
            for (unsigned k = 0; k < node->mNumMeshes; ++k) {
                if (auto s = addMesh(node->mMeshes[k], world, warned); !s) return s;
            }
            if (++visited > 1'000'000) break;  // Assimp builds small trees for OBJ and PLY
            for (unsigned c = node->mNumChildren; c-- > 0;)
                stack.emplace_back(node->mChildren[c], world);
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

    Status buildMaterials() {
        materialOf_.assign(scene_.mNumMaterials, -1);
        for (unsigned i = 0; i < scene_.mNumMaterials; ++i) {
            const aiMaterial* source = scene_.mMaterials[i];
            aiString name;
            source->Get(AI_MATKEY_NAME, name);
            // Assimp's stand-in for faces without a material: flypath's default material.
            if (std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) continue;
            Material material;
            aiColor4D diffuse(1.0f, 1.0f, 1.0f, 1.0f);
            if (source->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
                material.baseColorFactor = glm::vec4(diffuse.r, diffuse.g, diffuse.b, 1.0f);
            }
            float opacity = 1.0f;
            if (source->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) {
                material.baseColorFactor.a = opacity;
            }
            for (int c = 0; c < 4; ++c) {
                const float v = material.baseColorFactor[c];
                if (!(v >= 0.0f && v <= 1.0f)) {
                    warn("material \"" + std::string(name.C_Str()) +
                         "\" has a colour outside 0..1; clamped");
                    material.baseColorFactor[c] =
                        std::clamp(std::isfinite(v) ? v : 1.0f, 0.0f, 1.0f);
                }
            }
            aiString texturePath;
            if (source->GetTexture(aiTextureType_DIFFUSE, 0, &texturePath) == AI_SUCCESS) {
                Expected<int> texture = textureFor(texturePath.C_Str(), name.C_Str());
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
            warn(label + " is embedded, which OBJ and PLY files cannot hold; using no texture");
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

    Status addMesh(unsigned index, const glm::dmat4& worldFromMesh, std::set<unsigned>& warned) {
        if (index >= scene_.mNumMeshes) return fail(fileLabel_, "Assimp returned a broken scene");
        const aiMesh& source = *scene_.mMeshes[index];
        const std::string where =
            "mesh " + std::to_string(index) +
            (source.mName.length > 0 ? " (\"" + std::string(source.mName.C_Str()) + "\")" : "");
        if (!(source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
            ++skippedPrimitives_;
            if (warned.insert(index).second) {
                warn(where + " holds points or lines, which flypath does not support; skipped");
            }
            return {};
        }
        mesh::Geometry geometry;
        const unsigned vertices = source.mNumVertices;
        geometry.positions.reserve(std::size_t(vertices) + 1);  // mesh::place keeps a spare
        for (unsigned v = 0; v < vertices; ++v) {
            const aiVector3D& p = source.mVertices[v];
            geometry.positions.emplace_back(p.x, p.y, p.z);
        }
        if (source.HasNormals()) {
            geometry.normals.reserve(vertices);
            for (unsigned v = 0; v < vertices; ++v) {
                const aiVector3D& n = source.mNormals[v];
                geometry.normals.emplace_back(n.x, n.y, n.z);
            }
        }
        if (source.HasTextureCoords(0)) {
            geometry.uvs.reserve(vertices);
            for (unsigned v = 0; v < vertices; ++v) {
                const aiVector3D& t = source.mTextureCoords[0][v];
                geometry.uvs.emplace_back(t.x, t.y);
            }
        }
        if (source.HasVertexColors(0)) {
            geometry.colors.reserve(vertices);
            for (unsigned v = 0; v < vertices; ++v) {
                const aiColor4D& c = source.mColors[0][v];
                // 8-bit vertex colours are sRGB-encoded, as images are; flypath's are linear.
                geometry.colors.emplace_back(gltf::srgbToLinear(std::clamp(c.r, 0.0f, 1.0f)),
                                             gltf::srgbToLinear(std::clamp(c.g, 0.0f, 1.0f)),
                                             gltf::srgbToLinear(std::clamp(c.b, 0.0f, 1.0f)),
                                             std::clamp(c.a, 0.0f, 1.0f));
            }
        }
        geometry.triangles.reserve(source.mNumFaces);
        for (unsigned f = 0; f < source.mNumFaces; ++f) {
            const aiFace& face = source.mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines sorted into this mesh
            const glm::uvec3 t(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
            if (t.x >= vertices || t.y >= vertices || t.z >= vertices) {
                return fail(fileLabel_, where + " face " + std::to_string(f) +
                                            " refers to a vertex past its " +
                                            std::to_string(vertices));
            }
            geometry.triangles.push_back(t);
        }
        if (geometry.triangles.empty()) return {};
        triangles_ += geometry.triangles.size();
        if (triangles_ > options_.maxTriangles) {
            return fail(fileLabel_, "has more triangles than the limit maxTriangles (" +
                                        std::to_string(options_.maxTriangles) + ")");
        }
        geometry.material =
            source.mMaterialIndex < materialOf_.size() ? materialOf_[source.mMaterialIndex] : -1;
        Expected<TriangleMesh> placed = mesh::place(std::move(geometry), worldFromMesh, fileLabel_,
                                                    "the placement moves " + where);
        if (!placed) return placed.error();
        model_.meshes.push_back(std::move(placed).value());
        return {};
    }

    const aiScene& scene_;
    const files::Sandbox& sandbox_;
    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    Model& model_;
    std::vector<int> materialOf_;
    std::map<std::string, int> textureOfPath_;
    std::uint64_t triangles_ = 0;
    int skippedPrimitives_ = 0;
};

}  // namespace

Expected<Model> loadAssimpModel(const fs::path& file, ModelFormat format,
                                const GltfLoadOptions& options, const glm::mat4& placement) {
    const std::string fileLabel = file.string();
    const char* formatName = format == ModelFormat::Obj ? "OBJ" : "PLY";
    try {
        std::vector<unsigned char> bytes;
        if (auto reason = files::readWholeFile(file, options.maxFileBytes, bytes)) {
            return fail(fileLabel, *reason);
        }
        if (format == ModelFormat::Ply) {
            Expected<ply::Summary> summary =
                ply::scan(bytes.data(), bytes.size(), fileLabel, options);
            if (!summary) return summary.error();
            if (summary->faces == 0) {
                return fail(fileLabel,
                            "has no faces (a point cloud: flypath renders triangles "
                            "only)");
            }
        } else if (objTriangles(bytes) > options.maxTriangles) {
            return fail(fileLabel, "has more triangles than the limit maxTriangles (" +
                                       std::to_string(options.maxTriangles) + ")");
        }

        files::Sandbox sandbox(fs::weakly_canonical(fs::absolute(file)).parent_path(),
                               options.allowExternalFiles);
        Assimp::Importer importer;
        auto* io = new SandboxIOSystem(sandbox, options.maxFileBytes);
        importer.SetIOHandler(io);  // the importer owns and deletes it
        const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType |
                               aiProcess_JoinIdenticalVertices | aiProcess_FlipUVs |
                               aiProcess_ValidateDataStructure;
        const aiScene* scene = importer.ReadFileFromMemory(
            bytes.data(), bytes.size(), flags, format == ModelFormat::Obj ? "obj" : "ply");
        for (const auto& [name, reason] : io->refusals) {
            if (reason.find("not allowed") != std::string::npos) {
                return fail(fileLabel, "material library \"" + name + "\" " + reason);
            }
        }
        if (scene == nullptr) {
            return fail(fileLabel, std::string("is not a valid ") + formatName + " file (" +
                                       oneLine(importer.GetErrorString()) + ")");
        }
        Model model;
        for (const auto& [name, reason] : io->refusals) {
            if (name.find(kMemoryFileName) != std::string::npos) continue;  // Assimp's guess
            model.warnings.push_back(fileLabel + ": material library \"" + name + "\" " + reason +
                                     "; using the default material");
        }
        Builder builder(*scene, sandbox, fileLabel, options, model);
        if (auto s = builder.run(glm::dmat4(placement)); !s) return s.error();
        return model;
    } catch (const std::bad_alloc&) {
        return fail(fileLabel, "needs more memory than is available");
    } catch (const std::exception& exception) {
        return fail(fileLabel, std::string("could not be loaded: ") + exception.what());
    }
}

}  // namespace flypath
