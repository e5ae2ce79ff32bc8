#include "flypath/assets/gltf_camera.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <glm/gtc/quaternion.hpp>

#include "flypath/core/atomic_file.h"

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

private:
    tinygltf::Model& model_;
};

glm::quat cameraRotation(const CameraPose& pose) {
    const glm::dmat3 worldFromEye = glm::transpose(eyeFromWorld(pose));
    return glm::normalize(glm::quat(glm::quat_cast(glm::mat3(worldFromEye))));
}

void addSubject(tinygltf::Model& gltf, BufferBuilder& buffers, const Model& subject,
                tinygltf::Scene& scene) {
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
        tinygltf::Material material;
        material.name = "subject material " + std::to_string(m);
        glm::vec4 factor{1.0f};
        if (mesh.material >= 0 && mesh.material < int(subject.materials.size())) {
            factor = subject.materials[std::size_t(mesh.material)].baseColorFactor;
        }
        material.pbrMetallicRoughness.baseColorFactor = {factor.r, factor.g, factor.b, factor.a};
        material.pbrMetallicRoughness.metallicFactor = 0.0;
        material.pbrMetallicRoughness.roughnessFactor = 0.9;
        material.doubleSided = true;
        gltf.materials.push_back(material);
        primitive.material = int(gltf.materials.size() - 1);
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
