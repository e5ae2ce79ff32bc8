#include "gltf_instancing.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "gltf_validate.h"

namespace flypath::gltf {
namespace {

constexpr const char* kExtension = "EXT_mesh_gpu_instancing";

int attributeIndex(const tinygltf::Value& attributes, const char* name) {
    if (!attributes.Has(name)) return -1;
    const tinygltf::Value& value = attributes.Get(name);
    if (!value.IsNumber() && !value.IsInt()) return -2;  // present but not an index
    const double index = value.GetNumberAsDouble();
    return index >= 0 && index < 2147483647.0 && index == std::floor(index) ? int(index) : -2;
}

}  // namespace

std::optional<Instancing> instancingOf(const tinygltf::Model& model, const tinygltf::Node& node) {
    auto it = node.extensions.find(kExtension);
    if (it == node.extensions.end() || !it->second.IsObject()) return std::nullopt;
    const tinygltf::Value& attributes = it->second.Get("attributes");
    if (!attributes.IsObject()) return std::nullopt;
    Instancing instancing;
    instancing.translation = attributeIndex(attributes, "TRANSLATION");
    instancing.rotation = attributeIndex(attributes, "ROTATION");
    instancing.scale = attributeIndex(attributes, "SCALE");
    for (int accessor : {instancing.translation, instancing.rotation, instancing.scale}) {
        if (accessor >= 0 && std::size_t(accessor) < model.accessors.size()) {
            instancing.count = model.accessors[accessor].count;
        }
    }
    if (instancing.count == 0) return std::nullopt;
    return instancing;
}

Status checkInstancing(const tinygltf::Model& model, const tinygltf::Node& node,
                       const std::string& label, const std::string& fileLabel,
                       const GltfLoadOptions& options) {
    auto fail = [&](const std::string& what) {
        return Error::badInput(fileLabel + ": " + label + " " + kExtension + " " + what);
    };
    auto it = node.extensions.find(kExtension);
    if (it == node.extensions.end()) return {};
    if (!it->second.IsObject() || !it->second.Get("attributes").IsObject()) {
        return fail("has no attributes object");
    }
    if (node.mesh < 0) return fail("is on a node without a mesh");
    const tinygltf::Value& attributes = it->second.Get("attributes");
    struct Attribute {
        const char* name;
        int type;
    };
    std::size_t count = 0;
    bool any = false;
    for (const Attribute& attribute :
         {Attribute{"TRANSLATION", TINYGLTF_TYPE_VEC3}, Attribute{"ROTATION", TINYGLTF_TYPE_VEC4},
          Attribute{"SCALE", TINYGLTF_TYPE_VEC3}}) {
        const int index = attributeIndex(attributes, attribute.name);
        if (index == -1) continue;
        const std::string what = std::string("attribute ") + attribute.name;
        if (index < 0 || std::size_t(index) >= model.accessors.size()) {
            return fail(what + " is not an accessor index (there are " +
                        std::to_string(model.accessors.size()) + " accessors)");
        }
        const tinygltf::Accessor& accessor = model.accessors[index];
        if (accessor.type != attribute.type) {
            return fail(what + " (accessor " + std::to_string(index) + ") must be " +
                        (attribute.type == TINYGLTF_TYPE_VEC3 ? "VEC3" : "VEC4"));
        }
        if (any && accessor.count != count) {
            return fail(what + " has " + std::to_string(accessor.count) + " elements, the others " +
                        std::to_string(count));
        }
        any = true;
        count = accessor.count;
        const AccessorReader reader(model, index);
        for (std::size_t i = 0; i < reader.count(); ++i) {
            float v[4] = {0, 0, 0, 0};
            reader.floats(i, v);
            bool finite = true;
            for (int c = 0; c < reader.components(); ++c) finite = finite && std::isfinite(v[c]);
            if (!finite) return fail(what + " element " + std::to_string(i) + " is not finite");
            if (attribute.type == TINYGLTF_TYPE_VEC4 &&
                !(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3] > 1e-12f)) {
                return fail(what + " element " + std::to_string(i) +
                            " is a quaternion of length 0");
            }
        }
    }
    if (!any) return {};
    std::uint64_t meshTriangles = 0;
    for (const tinygltf::Primitive& primitive : model.meshes[node.mesh].primitives) {
        auto position = primitive.attributes.find("POSITION");
        const int source = primitive.indices >= 0                   ? primitive.indices
                           : position != primitive.attributes.end() ? position->second
                                                                    : -1;
        if (source >= 0 && std::size_t(source) < model.accessors.size()) {
            meshTriangles += model.accessors[source].count / 3;
        }
    }
    if (double(count) * double(std::max<std::uint64_t>(meshTriangles, 1)) >
        double(options.maxTriangles)) {
        return fail("draws its mesh of " + std::to_string(meshTriangles) + " triangles " +
                    std::to_string(count) + " times, more than the limit maxTriangles (" +
                    std::to_string(options.maxTriangles) + ")");
    }
    return {};
}

glm::dmat4 nodeFromInstance(const tinygltf::Model& model, const Instancing& instancing,
                            std::size_t i) {
    auto read = [&](int accessor, glm::dvec4 fallback) {
        if (accessor < 0) return fallback;
        float v[4] = {0, 0, 0, 0};
        AccessorReader(model, accessor).floats(i, v);
        return glm::dvec4(v[0], v[1], v[2], v[3]);
    };
    const glm::dvec3 translation(read(instancing.translation, glm::dvec4(0.0)));
    const glm::dvec4 q = read(instancing.rotation, glm::dvec4(0, 0, 0, 1));
    const glm::dvec3 scale(read(instancing.scale, glm::dvec4(1.0)));
    // glTF stores x, y, z, w; glm's constructor takes w first.
    const glm::dquat rotation = glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
    return glm::translate(glm::dmat4(1.0), translation) * glm::mat4_cast(rotation) *
           glm::scale(glm::dmat4(1.0), scale);
}

}  // namespace flypath::gltf
