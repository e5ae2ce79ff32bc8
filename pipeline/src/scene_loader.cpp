#include "flypath/pipeline/scene_loader.h"

#include <glm/gtc/matrix_transform.hpp>
#include <utility>

namespace flypath {

glm::dmat4 placementMatrix(const SubjectSettings& subject) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), subject.translation);
    m = glm::rotate(m, glm::radians(subject.rotationDeg.z), glm::dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(subject.rotationDeg.y), glm::dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(subject.rotationDeg.x), glm::dvec3(1, 0, 0));
    return glm::scale(m, glm::dvec3(subject.scale));
}

Expected<RenderScene> loadRenderScene(SceneSettings settings, const BuildOptions& options) {
    GltfLoadOptions loadOptions = options.limits;
    loadOptions.allowExternalFiles = options.allowExternalFiles;
    Expected<Model> model = loadModel(settings.subject.model, loadOptions,
                                      glm::mat4(placementMatrix(settings.subject)));
    if (!model) return model.error();
    return RenderScene::fromModel(std::move(model).value(), std::move(settings), options.isa);
}

}  // namespace flypath
