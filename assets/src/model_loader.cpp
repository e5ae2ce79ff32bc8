#include "flypath/assets/model_loader.h"

#include <algorithm>
#include <sstream>
#include <string>

#include "assimp_loader.h"
#include "model_format.h"
#include "point_cloud.h"

namespace flypath {

namespace fs = std::filesystem;

namespace {

bool hasZeroArea(const TriangleMesh& mesh, const glm::uvec3& t) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    return glm::cross(b - a, c - a) == glm::dvec3(0.0);
}

// Below this the scene built around a model (the camera's distances, the seafloor, the ray
// tracer's bounding boxes) works in numbers near float's smallest, and Embree's BVH builder
// fails an assertion on its subnormal differences; far above what any real model comes to.
constexpr float kMinModelExtent = 1e-15f;

// What every format's model must have to be framed and rendered: an extent, and a triangle of
// some area. Triangles of none (repeated or collinear corners) cover no pixel and are left as
// they are: many models have a few (the built-in wreck does), and dropping them would renumber
// the rest.
Status checkGeometry(const Model& model, const std::string& fileLabel) {
    const Bounds bounds = model.bounds();
    if (!bounds.empty() && bounds.min == bounds.max) {
        return Error::badInput(fileLabel +
                               ": the model has zero extent (all its vertices are at one point; "
                               "a node scale of 0 does that too)");
    }
    if (!bounds.empty()) {
        const glm::vec3 size = bounds.max - bounds.min;
        const float extent = std::max({size.x, size.y, size.z});
        if (extent < kMinModelExtent) {
            std::ostringstream message;
            message << fileLabel << ": the model is " << extent
                    << " units across, too small to render (at least " << kMinModelExtent
                    << "): scale it up (subject.scale in a scene file)";
            return Error::badInput(message.str());
        }
    }
    for (const TriangleMesh& mesh : model.meshes) {
        for (const glm::uvec3& t : mesh.triangles) {
            if (!hasZeroArea(mesh, t)) return {};
        }
    }
    const std::size_t count = model.triangleCount();
    if (count == 0) return {};  // each loader reports a model without triangles its own way
    return Error::badInput(fileLabel +
                           (count == 1 ? ": its one triangle has"
                                       : ": all its " + std::to_string(count) + " triangles have") +
                           " zero area (repeated or collinear corners): there is nothing to "
                           "render");
}

}  // namespace

Expected<Model> loadModel(const fs::path& file, const ModelLoadOptions& options,
                          const glm::mat4& placement) {
    std::error_code error;
    if (fs::is_directory(file, error)) {
        return Error::badInput(file.string() + ": is a directory, not a model file");
    }
    if (!fs::exists(file, error)) return Error::badInput(file.string() + ": file not found");
    const std::optional<ModelFormat> format = modelFormatOf(file);
    if (!format) return Error::badInput(file.string() + ": " + unreadableFormatReason(file));
    const bool points =
        *format == ModelFormat::Xyz || *format == ModelFormat::Pts || *format == ModelFormat::Las;
    Expected<Model> model = *format == ModelFormat::Gltf ? loadGltf(file, options, placement)
                            : points ? points::loadPointFile(file, *format, options, placement)
                                     : loadAssimpModel(file, *format, options, placement);
    if (!model) return model;
    if (auto status = checkGeometry(*model, file.string()); !status) return status.error();
    return model;
}

}  // namespace flypath
