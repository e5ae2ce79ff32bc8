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

// The subject placement (translation, then rotation Z*Y*X, then uniform scale, after the file's
// up axis is turned to y) as a matrix: worldFromFile.
glm::dmat4 placementMatrix(const SubjectSettings& subject);
// The turn from a model file's frame to flypath's y-up one: z-up (x, y, z) becomes (x, z, -y).
glm::dmat4 yUpFromFile(UpAxis up);

// Loads the subject named by `settings`, then builds the scene (RenderScene::fromModel). A
// subject placed on the ground is re-centred in double before its positions become float
// (ModelLoadOptions::recentre), so a georeferenced model renders as finely as one at the origin.
Expected<RenderScene> loadRenderScene(SceneSettings settings, const BuildOptions& options = {});

// Where the scene's origin lies in the model file's own coordinates (docs/file_formats.md
// "settings.origin"), for a scene of one subject placed on the ground; nothing otherwise (the
// scene keeps the positions it was given).
std::optional<glm::dvec3> modelOrigin(const RenderScene& scene);

// The model's own frame, its up axis turned to y as glTF has it, from the scene's: for
// export-gltf --model-frame, with `origin` as modelOrigin gave it for `subject`. A translation
// by the origin for --model; the placement's rotation and scale undone too for a scene file's.
glm::dmat4 modelFrameFromScene(const SubjectSettings& subject, const glm::dvec3& origin);

}  // namespace flypath
