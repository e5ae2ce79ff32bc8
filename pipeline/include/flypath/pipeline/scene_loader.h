#pragma once
// A scene file's settings made into a RenderScene: the subject model read from its file
// (assets), placed, and handed to the renderer.
#include <glm/glm.hpp>
#include <optional>

#include "flypath/assets/model_loader.h"
#include "flypath/core/expected.h"
#include "flypath/core/settings.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {

struct BuildOptions {
    bool allowExternalFiles = false;  // files outside the model's folder (glTF URIs, MTL, textures)
    GltfLoadOptions limits;     // the subject's size limits (its allowExternalFiles is unused)
    std::optional<RayIsa> isa;  // the Embree kernels; default widestRayIsa()
};

// The subject placement (translation, then rotation Z*Y*X, then uniform scale) as a matrix.
glm::dmat4 placementMatrix(const SubjectSettings& subject);

// Loads the subject named by `settings`, then builds the scene (RenderScene::fromModel).
Expected<RenderScene> loadRenderScene(SceneSettings settings, const BuildOptions& options = {});

}  // namespace flypath
