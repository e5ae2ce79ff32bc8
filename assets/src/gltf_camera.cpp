#include "flypath/assets/gltf_camera.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <glm/gtc/quaternion.hpp>
#include <map>

#include "flypath/core/atomic_file.h"
#include "stb_image_write.h"

namespace flypath {

namespace {

// Appends values to the single buffer as a new bufferView + accessor; returns the accessor.
class BufferBuilder {
public:
    explicit BufferBuilder(tinygltf::Model& model) : model_(model) {
        model_.buffers.emplace_back();
    }

    template <class T>
    int add(const std::vector<T>& values, int type, int componentType, int target,
            std::vector<double> min = {}, std::vector<double> max = {}) {
        auto& bytes = model_.buffers[0].data;
        while (bytes.size() % 4 != 0) bytes.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bytes.size();
        view.byteLength = values.size() * sizeof(T);
        view.target = target;
        const auto* raw = reinterpret_cast<const unsigned char*>(values.data());
        bytes.insert(bytes.end(), raw, raw + view.byteLength);
        model_.bufferViews.push_back(view);
        tinygltf::Accessor accessor;
        accessor.bufferView = int(model_.bufferViews.size() - 1);
        accessor.componentType = componentType;
        accessor.type = type;
        accessor.count = values.size() * sizeof(T) /
                         (tinygltf::GetComponentSizeInBytes(componentType) *
                          tinygltf::GetNumComponentsInType(type));
        accessor.minValues = std::move(min);
        accessor.maxValues = std::move(max);
        model_.accessors.push_back(accessor);
        return int(model_.accessors.size() - 1);
    }

    // Encoded bytes (an image) as a bufferView of their own; returns the bufferView.
    int addBytes(const std::vector<unsigned char>& encoded) {
        auto& bytes = model_.buffers[0].data;
        while (bytes.size() % 4 != 0) bytes.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bytes.size();
        view.byteLength = encoded.size();
        bytes.insert(bytes.end(), encoded.begin(), encoded.end());
        model_.bufferViews.push_back(view);
        return int(model_.bufferViews.size() - 1);
    }

private:
    tinygltf::Model& model_;
};

// A float factor as the shortest decimal that reads back as it (0.9f as 0.9), for the JSON.
double decimal(float value) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    *end = '\0';
    return std::strtod(text, nullptr);
}

glm::quat cameraRotation(const CameraPose& pose) {
    const glm::dmat3 worldFromEye = glm::transpose(eyeFromWorld(pose));
    return glm::normalize(glm::quat(glm::quat_cast(glm::mat3(worldFromEye))));
}

// The model's textures as PNG images in the buffer, one glTF texture each, made as the
// materials first name them; and each mesh's material with the factors the renderer reads.
class MaterialWriter {
public:
    MaterialWriter(tinygltf::Model& gltf, BufferBuilder& buffers, const Model& subject)
        : gltf_(gltf), buffers_(buffers), subject_(subject) {}

    // The glTF material for mesh `m`: flypath's default (a diffuse white) where the mesh has
    // none; textures only where the mesh has the TEXCOORD_0 they read.
    int add(std::size_t m, const TriangleMesh& mesh) {
        tinygltf::Material out;
        out.name = "subject material " + std::to_string(m);
        out.doubleSided = true;
        tinygltf::PbrMetallicRoughness& pbr = out.pbrMetallicRoughness;
        pbr.metallicFactor = 0.0;
        pbr.roughnessFactor = 0.9;
        if (mesh.material >= 0 && mesh.material < int(subject_.materials.size())) {
            const Material& material = subject_.materials[std::size_t(mesh.material)];
            const glm::vec4& factor = material.baseColorFactor;
            pbr.baseColorFactor = {decimal(factor.r), decimal(factor.g), decimal(factor.b),
                                   decimal(factor.a)};
            pbr.metallicFactor = decimal(material.metallicFactor);
            pbr.roughnessFactor = decimal(material.roughnessFactor);
            if (!mesh.uvs.empty()) {
                pbr.baseColorTexture.index = texture(material.baseColorTexture);
                out.emissiveTexture.index = texture(material.emissiveTexture);
            }
            addEmission(material.emissiveFactor, out);
            addAlpha(material, out);
            if (material.unlit) addExtension(out, "KHR_materials_unlit", {});
        }
        gltf_.materials.push_back(out);
        return int(gltf_.materials.size() - 1);
    }

private:
    void addExtension(tinygltf::Material& out, const std::string& name,
                      tinygltf::Value::Object value) {
        out.extensions[name] = tinygltf::Value(std::move(value));
        auto& used = gltf_.extensionsUsed;
        if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
    }

    // glTF's emissiveFactor stops at 1; a brighter emission keeps its colour there and its
    // strength in KHR_materials_emissive_strength.
    void addEmission(const glm::vec3& emissive, tinygltf::Material& out) {
        const float strength = std::max({emissive.r, emissive.g, emissive.b});
        if (!(strength > 0.0f)) return;
        const glm::vec3 colour = strength > 1.0f ? emissive / strength : emissive;
        out.emissiveFactor = {decimal(colour.r), decimal(colour.g), decimal(colour.b)};
        if (strength > 1.0f) {
            addExtension(out, "KHR_materials_emissive_strength",
                         {{"emissiveStrength", tinygltf::Value(decimal(strength))}});
        }
    }

    static void addAlpha(const Material& material, tinygltf::Material& out) {
        if (material.alphaMode == AlphaMode::Mask) {
            out.alphaMode = "MASK";
            out.alphaCutoff = decimal(material.alphaCutoff);
        } else if (material.alphaMode == AlphaMode::Blend) {
            out.alphaMode = "BLEND";
        }
    }

    // The glTF texture of model texture `index` (-1 for none), its image encoded once.
    int texture(int index) {
        if (index < 0 || index >= int(subject_.textures.size())) return -1;
        if (auto found = textureOf_.find(index); found != textureOf_.end()) return found->second;
        if (gltf_.samplers.empty()) {
            tinygltf::Sampler sampler;  // the renderer's: repeat, filtered between mip levels
            sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
            sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
            sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
            gltf_.samplers.push_back(sampler);
        }
        const Texture& source = subject_.textures[std::size_t(index)];
        tinygltf::Image image;
        image.name = "texture " + std::to_string(index);
        image.mimeType = "image/png";
        image.bufferView = buffers_.addBytes(pngBytes(source));
        image.width = source.width;
        image.height = source.height;
        gltf_.images.push_back(image);
        tinygltf::Texture texture;
        texture.sampler = 0;
        texture.source = int(gltf_.images.size() - 1);
        gltf_.textures.push_back(texture);
        const int made = int(gltf_.textures.size() - 1);
        textureOf_.emplace(index, made);
        return made;
    }

    // The texels as the model holds them (sRGB colour, linear alpha), so a reader gets the
    // same bytes back.
    static std::vector<unsigned char> pngBytes(const Texture& texture) {
        std::vector<unsigned char> png;
        stbi_write_png_to_func(
            [](void* context, void* data, int size) {
                auto* out = static_cast<std::vector<unsigned char>*>(context);
                const auto* bytes = static_cast<const unsigned char*>(data);
                out->insert(out->end(), bytes, bytes + size);
            },
            &png, texture.width, texture.height, 4, texture.rgba.data(), texture.width * 4);
        return png;
    }

    tinygltf::Model& gltf_;
    BufferBuilder& buffers_;
    const Model& subject_;
    std::map<int, int> textureOf_;
};

void addSubject(tinygltf::Model& gltf, BufferBuilder& buffers, const Model& subject,
                tinygltf::Scene& scene) {
    MaterialWriter materials(gltf, buffers, subject);
    for (std::size_t m = 0; m < subject.meshes.size(); ++m) {
        const TriangleMesh& mesh = subject.meshes[m];
        if (mesh.triangles.empty() && !mesh.isPointCloud()) continue;
        Bounds bounds;
        for (const auto& p : mesh.positions) bounds.extend(p);
        tinygltf::Primitive primitive;
        // A point cloud is a POINTS primitive: its vertices without indices.
        primitive.mode = mesh.isPointCloud() ? TINYGLTF_MODE_POINTS : TINYGLTF_MODE_TRIANGLES;
        primitive.attributes["POSITION"] =
            buffers.add(mesh.positions, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                        TINYGLTF_TARGET_ARRAY_BUFFER, {bounds.min.x, bounds.min.y, bounds.min.z},
                        {bounds.max.x, bounds.max.y, bounds.max.z});
        primitive.attributes["NORMAL"] =
            buffers.add(mesh.normals, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                        TINYGLTF_TARGET_ARRAY_BUFFER);
        if (!mesh.uvs.empty()) {
            primitive.attributes["TEXCOORD_0"] =
                buffers.add(mesh.uvs, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT,
                            TINYGLTF_TARGET_ARRAY_BUFFER);
        }
        if (!mesh.colors.empty()) {
            primitive.attributes["COLOR_0"] =
                buffers.add(mesh.colors, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                            TINYGLTF_TARGET_ARRAY_BUFFER);
        }
        if (!mesh.isPointCloud()) {
            primitive.indices = buffers.add(mesh.triangles, TINYGLTF_TYPE_SCALAR,
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        }
        primitive.material = materials.add(m, mesh);
        tinygltf::Mesh gltfMesh;
        gltfMesh.name = "subject " + std::to_string(m);
        gltfMesh.primitives.push_back(primitive);
        gltf.meshes.push_back(gltfMesh);
        tinygltf::Node node;
        node.name = gltfMesh.name;
        node.mesh = int(gltf.meshes.size() - 1);
        gltf.nodes.push_back(node);
        scene.nodes.push_back(int(gltf.nodes.size() - 1));
    }
}

// The animation's keys as glTF stores them: times, translations, and rotations as x, y, z, w.
struct CameraKeys {
    std::vector<float> times;
    std::vector<glm::vec3> translations;
    std::vector<glm::vec4> rotations;
};

CameraKeys cameraKeys(const CameraAnimation& animation) {
    const std::vector<CameraPose>& poses = animation.poses;
    CameraKeys keys;
    keys.times.resize(poses.size());
    keys.translations.resize(poses.size());
    keys.rotations.resize(poses.size());
    glm::quat previous;
    for (std::size_t f = 0; f < poses.size(); ++f) {
        keys.times[f] = float(double(f) / animation.fps);
        keys.translations[f] = glm::vec3(poses[f].position);
        glm::quat rotation = cameraRotation(poses[f]);
        // Neighbouring keys on the same hemisphere, so LINEAR interpolation takes the short way.
        if (f > 0 && glm::dot(rotation, previous) < 0.0f) rotation = -rotation;
        keys.rotations[f] = {rotation.x, rotation.y, rotation.z, rotation.w};
        previous = rotation;
    }
    return keys;
}

// The camera, its node (node 0, placed at the first key) and the animation that moves it.
void addAnimatedCamera(tinygltf::Model& gltf, BufferBuilder& buffers,
                       const CameraAnimation& animation, tinygltf::Scene& scene) {
    tinygltf::Camera camera;
    camera.type = "perspective";
    camera.name = "flypath camera";
    camera.perspective.yfov = glm::radians(animation.fovDeg);
    camera.perspective.aspectRatio = animation.aspectRatio;
    camera.perspective.znear = 0.05;
    camera.perspective.zfar = 2000.0;
    gltf.cameras.push_back(camera);

    const CameraKeys keys = cameraKeys(animation);
    tinygltf::Node cameraNode;
    cameraNode.name = "flypath camera";
    cameraNode.camera = 0;
    const glm::vec3& position = keys.translations[0];
    const glm::vec4& rotation = keys.rotations[0];
    cameraNode.translation = {position.x, position.y, position.z};
    cameraNode.rotation = {rotation.x, rotation.y, rotation.z, rotation.w};
    gltf.nodes.push_back(cameraNode);
    scene.nodes.push_back(0);

    const int input = buffers.add(keys.times, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                  0, {keys.times.front()}, {keys.times.back()});
    const int translationOutput =
        buffers.add(keys.translations, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, 0);
    const int rotationOutput =
        buffers.add(keys.rotations, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT, 0);
    tinygltf::Animation clip;
    clip.name = "flypath fly-through";
    for (const auto& [output, property] :
         {std::pair{translationOutput, "translation"}, std::pair{rotationOutput, "rotation"}}) {
        tinygltf::AnimationSampler sampler;
        sampler.input = input;
        sampler.output = output;
        sampler.interpolation = "LINEAR";
        clip.samplers.push_back(sampler);
        tinygltf::AnimationChannel channel;
        channel.sampler = int(clip.samplers.size() - 1);
        channel.target_node = 0;
        channel.target_path = property;
        clip.channels.push_back(channel);
    }
    gltf.animations.push_back(clip);
}

// Puts the scene's nodes under a new root node of `rootFromScene`: a translation when that is
// all it is (what Blender shows as the root's location), else its matrix.
void addRoot(tinygltf::Model& gltf, tinygltf::Scene& scene, const glm::dmat4& rootFromScene) {
    tinygltf::Node root;
    root.name = "model frame";
    root.children = scene.nodes;
    if (glm::dmat3(rootFromScene) == glm::dmat3(1.0)) {
        root.translation = {rootFromScene[3].x, rootFromScene[3].y, rootFromScene[3].z};
    } else {
        for (int column = 0; column < 4; ++column)
            for (int row = 0; row < 4; ++row) root.matrix.push_back(rootFromScene[column][row]);
    }
    gltf.nodes.push_back(root);
    scene.nodes = {int(gltf.nodes.size() - 1)};
}

}  // namespace

Status writeCameraGltf(const std::filesystem::path& file, const CameraAnimation& animation,
                       const Model* subject, const glm::dmat4* rootFromScene) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".gltf" && ext != ".glb") {
        return Error::badInput(file.string() + ": expected a .gltf or .glb file name");
    }
    if (animation.poses.empty()) {
        return Error::badInput(file.string() + ": a camera animation needs a pose");
    }
    if (Status status = checkWritableFolder(file); !status) return status;

    tinygltf::Model gltf;
    gltf.asset.version = "2.0";
    gltf.asset.generator = "flypath";
    BufferBuilder buffers(gltf);
    tinygltf::Scene scene;
    scene.name = "flypath fly-through";
    addAnimatedCamera(gltf, buffers, animation, scene);
    if (subject) addSubject(gltf, buffers, *subject, scene);
    if (rootFromScene) addRoot(gltf, scene, *rootFromScene);
    gltf.scenes.push_back(scene);
    gltf.defaultScene = 0;

    const std::filesystem::path temporary = temporarySibling(file);
    tinygltf::TinyGLTF writer;
    const bool binary = ext == ".glb";
    if (!writer.WriteGltfSceneToFile(&gltf, temporary.string(), true, true, !binary, binary)) {
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        return Error::runtime(file.string() + ": cannot write the glTF file");
    }
    return commitTemporary(temporary, file);
}

}  // namespace flypath
