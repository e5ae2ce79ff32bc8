// The built-in wreck as one binary glTF: positions, normals and COLOR_0 in one buffer, one
// weathered-steel material.
#include <tiny_gltf.h>

#include "wreck_mesh.h"

namespace wreckgen {
namespace {

template <class T>
void appendBytes(std::vector<unsigned char>& buffer, const std::vector<T>& values) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    buffer.insert(buffer.end(), bytes, bytes + values.size() * sizeof(T));
}

int addView(tinygltf::Model& model, std::size_t offset, std::size_t length, int target) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    view.target = target;
    model.bufferViews.push_back(view);
    return int(model.bufferViews.size() - 1);
}

int addAccessor(tinygltf::Model& model, int view, int componentType, int type, std::size_t count) {
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = componentType;
    accessor.type = type;
    accessor.count = count;
    model.accessors.push_back(accessor);
    return int(model.accessors.size() - 1);
}

}  // namespace

bool writeGlb(const MeshBuilder& mesh, std::uint64_t seed, const std::string& file) {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "flypath-wreckgen (seed " + std::to_string(seed) + ")";

    tinygltf::Buffer buffer;
    const std::size_t positionsAt = buffer.data.size();
    appendBytes(buffer.data, mesh.positions());
    const std::size_t normalsAt = buffer.data.size();
    appendBytes(buffer.data, mesh.normals());
    const std::size_t coloursAt = buffer.data.size();
    appendBytes(buffer.data, mesh.colours());
    const std::size_t indicesAt = buffer.data.size();
    appendBytes(buffer.data, mesh.indices());
    model.buffers.push_back(buffer);

    const std::size_t vertexCount = mesh.positions().size();
    const std::size_t vec3Bytes = vertexCount * sizeof(glm::vec3);
    const int position =
        addAccessor(model, addView(model, positionsAt, vec3Bytes, TINYGLTF_TARGET_ARRAY_BUFFER),
                    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertexCount);
    glm::vec3 low(1e30f), high(-1e30f);
    for (const glm::vec3& p : mesh.positions()) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    model.accessors[position].minValues = {low.x, low.y, low.z};
    model.accessors[position].maxValues = {high.x, high.y, high.z};
    const int normal =
        addAccessor(model, addView(model, normalsAt, vec3Bytes, TINYGLTF_TARGET_ARRAY_BUFFER),
                    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertexCount);
    const int colour =
        addAccessor(model, addView(model, coloursAt, vec3Bytes, TINYGLTF_TARGET_ARRAY_BUFFER),
                    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertexCount);
    const std::size_t indexCount = mesh.indices().size();
    const int index =
        addAccessor(model,
                    addView(model, indicesAt, indexCount * sizeof(std::uint32_t),
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indexCount);

    tinygltf::Material steel;
    steel.name = "weathered steel";
    steel.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
    steel.pbrMetallicRoughness.metallicFactor = 0.0;
    steel.pbrMetallicRoughness.roughnessFactor = 0.9;
    steel.doubleSided = false;
    model.materials.push_back(steel);

    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = position;
    primitive.attributes["NORMAL"] = normal;
    primitive.attributes["COLOR_0"] = colour;
    primitive.indices = index;
    primitive.material = 0;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh wreckMesh;
    wreckMesh.name = "X127 lighter";
    wreckMesh.primitives.push_back(primitive);
    model.meshes.push_back(wreckMesh);

    tinygltf::Node node;
    node.name = "wreck";
    node.mesh = 0;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.name = "shipwreck";
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    tinygltf::TinyGLTF writer;
    return writer.WriteGltfSceneToFile(&model, file, /*embedImages=*/true, /*embedBuffers=*/true,
                                       /*prettyPrint=*/false, /*writeBinary=*/true);
}

}  // namespace wreckgen
