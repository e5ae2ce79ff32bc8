#pragma once
// Scene JSON files: reading and validation (the schema is docs/scene_schema.md), the built-in
// scene, and the scene a `--model FILE` run makes.
#include <filesystem>
#include <string>

#include "flypath/core/expected.h"
#include "flypath/core/settings.h"

namespace flypath {

// Reads and validates a scene file. Errors name the file and the JSON path:
// "scene.json: orbit.radius_min: expected a number >= 0, got \"far\"".
Expected<SceneSettings> loadSceneFile(const std::filesystem::path& file);

// A scene for `--model FILE [--up z]`: the model in the chosen environment. Orbit, heights and
// deltas are scaled to the model's bounding sphere once it is loaded (see RenderScene::build).
SceneSettings sceneForModel(const std::filesystem::path& model, EnvironmentType environment,
                            UpAxis up = UpAxis::Y);

// The built-in shipwreck scene file, found from the build tree or an installed tree.
Expected<std::filesystem::path> builtInScenePath();

}  // namespace flypath
