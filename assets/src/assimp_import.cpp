#include "assimp_import.h"

#include <assimp/MemoryIOWrapper.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <cstring>
#include <new>
#include <type_traits>

namespace flypath::assimp {
namespace {

std::string oneLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && (text.back() == ' ' || text.back() == '\r')) text.pop_back();
    return text;
}

// Every file Assimp opens: the model from the bytes the caller read, anything else read whole (at
// most maxFileBytes) through the sandbox, or refused with the reason kept for the caller.
class SandboxIOSystem : public Assimp::IOSystem {
public:
    SandboxIOSystem(const std::vector<unsigned char>& model, std::string modelName,
                    const files::Sandbox& sandbox, std::uint64_t maxFileBytes)
        : model_(model),
          modelName_(std::move(modelName)),
          sandbox_(sandbox),
          maxFileBytes_(maxFileBytes) {}

    std::vector<OpenedFile> opened;

    bool Exists(const char* file) const override {
        if (file == nullptr) return false;
        return file == modelName_ || !sandbox_.refusal(file).has_value();
    }
    char getOsSeparator() const override { return '/'; }

    Assimp::IOStream* Open(const char* file, const char* mode) override {
        if (file == nullptr) return nullptr;
        if (file == modelName_) return stream(model_);
        std::vector<unsigned char> bytes;
        if (auto reason = refusal(file, mode, bytes)) {
            opened.push_back({file, *reason});
            return nullptr;
        }
        opened.push_back({file, ""});
        return stream(bytes);
    }

    void Close(Assimp::IOStream* stream) override { delete stream; }

private:
    std::optional<std::string> refusal(const char* file, const char* mode,
                                       std::vector<unsigned char>& bytes) const {
        if (mode == nullptr || std::strpbrk(mode, "wa+") != nullptr) {
            return "would be written (flypath never writes files while loading)";
        }
        if (auto reason = sandbox_.refusal(file)) return reason;
        return files::readWholeFile(sandbox_.resolve(file), maxFileBytes_, bytes);
    }

    static Assimp::IOStream* stream(const std::vector<unsigned char>& bytes) {
        auto* buffer = new std::uint8_t[std::max<std::size_t>(bytes.size(), 1)];
        if (!bytes.empty()) std::memcpy(buffer, bytes.data(), bytes.size());
        return new Assimp::MemoryIOStream(buffer, bytes.size(), true);
    }

    const std::vector<unsigned char>& model_;
    const std::string modelName_;
    const files::Sandbox& sandbox_;
    const std::uint64_t maxFileBytes_;
};

template <class T>
std::vector<T> copyOf(const void* data, unsigned count) {
    std::vector<T> out(count);
    if (count > 0) std::memcpy(out.data(), data, sizeof(T) * count);
    return out;
}

ImportedMesh meshOf(const aiMesh& source) {
    static_assert(sizeof(aiVector3D) == sizeof(glm::vec3) &&
                  sizeof(aiColor4D) == sizeof(glm::vec4));
    static_assert(sizeof(aiMatrix4x4) == sizeof(ImportedNode::transform));
    ImportedMesh mesh;
    mesh.name = source.mName.C_Str();
    mesh.hasTriangles = (source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0;
    mesh.material = source.mMaterialIndex;
    if (!mesh.hasTriangles) return mesh;
    const unsigned n = source.mNumVertices;
    mesh.positions = copyOf<glm::vec3>(source.mVertices, n);
    if (source.HasNormals()) mesh.normals = copyOf<glm::vec3>(source.mNormals, n);
    if (source.HasTextureCoords(0)) {
        mesh.uvs.reserve(n);
        for (unsigned v = 0; v < n; ++v) {
            mesh.uvs.emplace_back(source.mTextureCoords[0][v].x, source.mTextureCoords[0][v].y);
        }
    }
    if (source.HasVertexColors(0)) mesh.colors = copyOf<glm::vec4>(source.mColors[0], n);
    mesh.triangles.reserve(source.mNumFaces);
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
        const aiFace& face = source.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines sorted into this mesh
        mesh.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
    }
    return mesh;
}

ImportedMaterial materialOf(const aiMaterial& source, const aiScene& scene) {
    ImportedMaterial material;
    aiString name;
    source.Get(AI_MATKEY_NAME, name);
    material.name = name.C_Str();
    aiColor4D diffuse(1.0f, 1.0f, 1.0f, 1.0f);
    if (source.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
        material.diffuse = glm::vec4(diffuse.r, diffuse.g, diffuse.b, diffuse.a);
    }
    float opacity = 1.0f;
    if (source.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) material.opacity = opacity;
    aiString texture;
    if (source.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
        material.diffuseTexture = texture.C_Str();
        // FBX names an embedded image by its original file name.
        const int embedded = scene.GetEmbeddedTextureAndIndex(texture.C_Str()).second;
        if (embedded >= 0) {
            material.diffuseTexture = std::to_string(embedded);
            material.diffuseTexture->insert(0, 1, '*');
        }
    }
    return material;
}

// The node tree, parents first; Assimp builds small trees for OBJ and PLY, so past a million
// nodes the rest is left out.
std::vector<ImportedNode> nodesOf(const aiScene& scene) {
    std::vector<ImportedNode> nodes;
    std::vector<std::pair<const aiNode*, int>> stack;
    if (scene.mRootNode != nullptr) stack.emplace_back(scene.mRootNode, -1);
    while (!stack.empty() && nodes.size() < 1'000'000) {
        const auto [node, parent] = stack.back();
        stack.pop_back();
        ImportedNode out;
        out.parent = parent;
        std::memcpy(out.transform.data(), &node->mTransformation, sizeof out.transform);
        out.meshes.assign(node->mMeshes, node->mMeshes + node->mNumMeshes);
        nodes.push_back(std::move(out));
        for (unsigned c = node->mNumChildren; c-- > 0;) {
            stack.emplace_back(node->mChildren[c], int(nodes.size() - 1));
        }
    }
    return nodes;
}

}  // namespace

ImportedScene importScene(const std::vector<unsigned char>& bytes, const std::string& name,
                          const files::Sandbox& sandbox, std::uint64_t maxFileBytes) {
    ImportedScene result;
    Assimp::Importer importer;
    auto* io = new SandboxIOSystem(bytes, name, sandbox, maxFileBytes);
    importer.SetIOHandler(io);  // the importer owns and deletes it
    const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType |
                           aiProcess_JoinIdenticalVertices | aiProcess_FlipUVs |
                           aiProcess_ValidateDataStructure;
    // ReadFile, not ReadFileFromMemory: that one serves the model's own bytes for any file
    // named like its placeholder, and Assimp's OBJ reader opens "<placeholder>.mtl" when the
    // OBJ's library is missing, so the OBJ was read as its own material library.
    const aiScene* scene = importer.ReadFile(name, flags);
    result.opened = io->opened;
    if (scene == nullptr) {
        result.importerError = oneLine(importer.GetErrorString());
        // Assimp catches what its importers throw, std::bad_alloc too.
        if (result.importerError.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
        return result;
    }
    result.loaded = true;
    for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
        result.materials.push_back(materialOf(*scene->mMaterials[i], *scene));
    }
    for (unsigned i = 0; i < scene->mNumTextures; ++i) {
        const aiTexture& texture = *scene->mTextures[i];
        const auto* data = reinterpret_cast<const unsigned char*>(texture.pcData);
        // mHeight 0: pcData holds mWidth bytes of an encoded image.
        result.embedded.push_back(texture.mHeight == 0 && data != nullptr
                                      ? std::vector<unsigned char>(data, data + texture.mWidth)
                                      : std::vector<unsigned char>());
    }
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
        result.meshes.push_back(meshOf(*scene->mMeshes[i]));
    }
    result.nodes = nodesOf(*scene);
    return result;
}

bool isStandInMaterial(const std::string& name) { return name == AI_DEFAULT_MATERIAL_NAME; }

// ---- encode and decode: sizes as 64-bit counts, arrays as their bytes.
namespace {

class Writer {
public:
    void count(std::uint64_t n) { raw(&n, sizeof n); }
    void text(const std::string& s) {
        count(s.size());
        raw(s.data(), s.size());
    }
    template <class T>
    void array(const std::vector<T>& values) {
        static_assert(std::is_trivially_copyable_v<T>);
        count(values.size());
        raw(values.data(), values.size() * sizeof(T));
    }
    template <class T>
    void optional(const std::optional<T>& value, void (Writer::*write)(const T&)) {
        count(value.has_value());
        if (value) (this->*write)(*value);
    }
    template <class T>
    void pod(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        raw(&value, sizeof value);
    }
    std::vector<unsigned char> bytes;

private:
    void raw(const void* data, std::size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        bytes.insert(bytes.end(), p, p + size);
    }
};

struct Truncated {};

class Reader {
public:
    explicit Reader(const std::vector<unsigned char>& bytes) : bytes_(bytes) {}

    std::uint64_t count() {
        std::uint64_t n = 0;
        raw(&n, sizeof n);
        return n;
    }
    std::string text() {
        const std::uint64_t n = count();
        check(n);
        std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), n);
        at_ += n;
        return s;
    }
    template <class T>
    std::vector<T> array() {
        const std::uint64_t n = count();
        if (n > (bytes_.size() - at_) / sizeof(T)) throw Truncated{};
        std::vector<T> values(n);
        raw(values.data(), n * sizeof(T));
        return values;
    }
    template <class T>
    std::optional<T> optional(T (Reader::*read)()) {
        if (count() == 0) return std::nullopt;
        return (this->*read)();
    }
    template <class T>
    T pod() {
        T value;
        raw(&value, sizeof value);
        return value;
    }
    bool atEnd() const { return at_ == bytes_.size(); }

private:
    void check(std::uint64_t n) const {
        if (n > bytes_.size() - at_) throw Truncated{};
    }
    void raw(void* out, std::size_t size) {
        check(size);
        if (size > 0) std::memcpy(out, bytes_.data() + at_, size);
        at_ += size;
    }
    const std::vector<unsigned char>& bytes_;
    std::size_t at_ = 0;
};

constexpr std::uint64_t kMagic = 0x32706D49'70796C66;  // "flypImp2"

}  // namespace

std::vector<unsigned char> encode(const ImportedScene& scene) {
    Writer w;
    w.count(kMagic);
    w.count(scene.loaded);
    w.text(scene.importerError);
    w.count(scene.meshes.size());
    for (const ImportedMesh& mesh : scene.meshes) {
        w.text(mesh.name);
        w.count(mesh.hasTriangles);
        w.count(mesh.material);
        w.array(mesh.positions);
        w.array(mesh.normals);
        w.array(mesh.uvs);
        w.array(mesh.colors);
        w.array(mesh.triangles);
    }
    w.count(scene.materials.size());
    for (const ImportedMaterial& material : scene.materials) {
        w.text(material.name);
        w.optional(material.diffuse, &Writer::pod<glm::vec4>);
        w.optional(material.opacity, &Writer::pod<float>);
        w.optional(material.diffuseTexture, &Writer::text);
    }
    w.count(scene.nodes.size());
    for (const ImportedNode& node : scene.nodes) {
        w.pod(std::int64_t{node.parent});
        w.pod(node.transform);
        w.array(node.meshes);
    }
    w.count(scene.opened.size());
    for (const OpenedFile& file : scene.opened) {
        w.text(file.name);
        w.text(file.refusal);
    }
    w.count(scene.embedded.size());
    for (const std::vector<unsigned char>& image : scene.embedded) w.array(image);
    w.count(kMagic);
    return std::move(w.bytes);
}

std::optional<ImportedScene> decode(const std::vector<unsigned char>& bytes) {
    Reader r(bytes);
    ImportedScene scene;
    try {
        if (r.count() != kMagic) return std::nullopt;
        scene.loaded = r.count() != 0;
        scene.importerError = r.text();
        // Each entry takes more than 8 bytes, so a count past the bytes left is truncation.
        auto entries = [&] {
            const std::uint64_t n = r.count();
            if (n > bytes.size() / 8) throw Truncated{};
            return n;
        };
        for (std::uint64_t i = entries(); i > 0; --i) {
            ImportedMesh mesh;
            mesh.name = r.text();
            mesh.hasTriangles = r.count() != 0;
            mesh.material = std::uint32_t(r.count());
            mesh.positions = r.array<glm::vec3>();
            mesh.normals = r.array<glm::vec3>();
            mesh.uvs = r.array<glm::vec2>();
            mesh.colors = r.array<glm::vec4>();
            mesh.triangles = r.array<glm::uvec3>();
            scene.meshes.push_back(std::move(mesh));
        }
        for (std::uint64_t i = entries(); i > 0; --i) {
            ImportedMaterial material;
            material.name = r.text();
            material.diffuse = r.optional(&Reader::pod<glm::vec4>);
            material.opacity = r.optional(&Reader::pod<float>);
            material.diffuseTexture = r.optional(&Reader::text);
            scene.materials.push_back(std::move(material));
        }
        for (std::uint64_t i = entries(); i > 0; --i) {
            ImportedNode node;
            const auto parent = r.pod<std::int64_t>();
            // Parents come first: anything else is not what encode wrote.
            if (parent < -1 || parent >= std::int64_t(scene.nodes.size())) return std::nullopt;
            node.parent = int(parent);
            node.transform = r.pod<std::array<float, 16>>();
            node.meshes = r.array<std::uint32_t>();
            scene.nodes.push_back(std::move(node));
        }
        for (std::uint64_t i = entries(); i > 0; --i) {
            OpenedFile file;
            file.name = r.text();
            file.refusal = r.text();
            scene.opened.push_back(std::move(file));
        }
        for (std::uint64_t i = entries(); i > 0; --i) {
            scene.embedded.push_back(r.array<unsigned char>());
        }
        if (r.count() != kMagic || !r.atEnd()) return std::nullopt;
    } catch (const Truncated&) {
        return std::nullopt;
    }
    return scene;
}

}  // namespace flypath::assimp
