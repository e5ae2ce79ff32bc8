#include "flypath/pipeline/scene_loader.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <utility>

namespace flypath {

glm::dmat4 placementMatrix(const SubjectSettings& subject) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), subject.translation);
    m = glm::rotate(m, glm::radians(subject.rotationDeg.z), glm::dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(subject.rotationDeg.y), glm::dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(subject.rotationDeg.x), glm::dvec3(1, 0, 0));
    return glm::scale(m, glm::dvec3(subject.scale)) * yUpFromFile(subject.up);
}

glm::dmat4 yUpFromFile(UpAxis up) {
    if (up == UpAxis::Y) return glm::dmat4(1.0);
    // Columns: where the file's x, y and z axes go.
    return glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 0, -1, 0), glm::dvec4(0, 1, 0, 0),
                      glm::dvec4(0, 0, 0, 1));
}

std::optional<glm::dvec3> modelOrigin(const RenderScene& scene) {
    const SceneSettings& settings = scene.settings();
    if (settings.subjects.size() != 1 || !settings.subjects[0].placeOnGround) return std::nullopt;
    // The scene's origin is the loader's world point subject().origin; the file's frame is the
    // placement undone (as the loader applied it, in float).
    const glm::dmat4 worldFromFile(glm::mat4(placementMatrix(settings.subjects[0])));
    return glm::dvec3(glm::inverse(worldFromFile) * glm::dvec4(scene.subject().origin, 1.0));
}

glm::dmat4 modelFrameFromScene(const SubjectSettings& subject, const glm::dvec3& origin) {
    // fileFromScene = T(origin) * (the placement's linear part)^-1: the scene's origin is the
    // file's `origin`, and directions turn back as the placement turned them.
    const glm::dmat4 worldFromFile(glm::mat4(placementMatrix(subject)));
    const glm::dmat4 fileFromSceneLinear(glm::inverse(glm::dmat3(worldFromFile)));
    return yUpFromFile(subject.up) * glm::translate(glm::dmat4(1.0), origin) * fileFromSceneLinear;
}

namespace {

// Appends `part` (subject `index`) to `into`: meshes, materials and textures, indices shifted.
void appendSubject(Model& into, Model part, int index) {
    const int materialBase = int(into.materials.size());
    const int textureBase = int(into.textures.size());
    for (Material& material : part.materials) {
        if (material.baseColorTexture >= 0) material.baseColorTexture += textureBase;
        if (material.emissiveTexture >= 0) material.emissiveTexture += textureBase;
        into.materials.push_back(material);
    }
    for (Texture& texture : part.textures) into.textures.push_back(std::move(texture));
    for (TriangleMesh& mesh : part.meshes) {
        if (mesh.material >= 0) mesh.material += materialBase;
        mesh.subject = index;
        into.meshes.push_back(std::move(mesh));
    }
    for (std::string& warning : part.warnings) into.warnings.push_back(std::move(warning));
}

// Gives each point of interest that names a node its world position.
Status resolvePoints(SceneSettings& settings, const std::vector<std::vector<NamedNode>>& nodes) {
    for (PointOfInterest& point : settings.pointsOfInterest) {
        if (point.node.empty()) continue;
        for (std::size_t s = 0; s < settings.subjects.size(); ++s) {
            if (settings.subjects[s].name != point.subject) continue;
            const auto& named = nodes[s];
            const auto found = std::find_if(named.begin(), named.end(), [&](const NamedNode& n) {
                return n.name == point.node;
            });
            if (found == named.end()) {
                const std::string where =
                    settings.file.empty() ? std::string("the scene") : settings.file.string();
                return Error::badInput(where + ": point of interest \"" + point.name +
                                       "\": " + settings.subjects[s].model.string() +
                                       " has no node named \"" + point.node + "\"");
            }
            point.position = glm::dvec3(found->origin);
        }
    }
    return Status::success();
}

}  // namespace

Expected<RenderScene> loadRenderScene(SceneSettings settings, const BuildOptions& options) {
    GltfLoadOptions loadOptions = options.limits;
    loadOptions.allowExternalFiles = options.allowExternalFiles;
    loadOptions.recentre = settings.subjects.size() == 1 && settings.subjects[0].placeOnGround;
    Model merged;
    std::vector<std::vector<NamedNode>> nodes;
    std::uint64_t triangles = 0, points = 0;
    for (std::size_t s = 0; s < settings.subjects.size(); ++s) {
        const SubjectSettings& subject = settings.subjects[s];
        Expected<Model> model =
            loadModel(subject.model, loadOptions, glm::mat4(placementMatrix(subject)));
        if (!model) return model.error();
        triangles += model->triangleCount();
        points += model->pointCount();
        if (points > loadOptions.maxPoints) {
            return Error::badInput(subject.model.string() +
                                   ": the subjects together have more points than the limit "
                                   "maxPoints (" +
                                   std::to_string(loadOptions.maxPoints) + ")");
        }
        if (triangles > loadOptions.maxTriangles) {
            return Error::badInput(subject.model.string() +
                                   ": the subjects together have more triangles than the limit "
                                   "maxTriangles (" +
                                   std::to_string(loadOptions.maxTriangles) + ")");
        }
        nodes.push_back(std::move(model->nodes));
        if (settings.subjects.size() == 1) {
            merged = std::move(model).value();
            break;
        }
        appendSubject(merged, std::move(model).value(), int(s));
    }
    if (auto status = resolvePoints(settings, nodes); !status) return status.error();
    return RenderScene::fromModel(std::move(merged), std::move(settings), options.isa);
}

}  // namespace flypath
