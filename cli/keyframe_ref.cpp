#include "keyframe_ref.h"

#include "common.h"
#include "flypath/assets/scene_file.h"

namespace flypath::cli {

SceneSettings settingsForPath(const PathFile& path) {
    SceneSettings settings =
        path.scene.isModel()
            ? sceneForModel(path.scene.model, path.scene.environment, path.scene.up)
            : orFail(loadSceneFile(path.scene.sceneFile));
    if (path.scene.isModel()) settings.subjects.front().lighting = path.scene.lighting;
    // Views are scored as the path was planned: its evaluation size and framing, and the render
    // aspect the --model orbit was fitted to.
    settings.evaluation = path.evaluation;
    settings.render = path.render;
    return settings;
}

KeyframeView loadKeyframe(const std::string& reference) {
    const auto colon = reference.rfind(':');
    if (colon == std::string::npos || colon + 1 == reference.size()) {
        fail(Error::badInput("--keyframe " + reference + ": expected PATH.json:K"));
    }
    const std::string file = reference.substr(0, colon);
    const std::string indexText = reference.substr(colon + 1);
    long index = -1;
    try {
        std::size_t used = 0;
        index = std::stol(indexText, &used);
        if (used != indexText.size()) throw std::invalid_argument("");
    } catch (const std::exception&) {
        fail(Error::badInput("--keyframe " + reference + ": K '" + indexText +
                             "' is not a whole number"));
    }
    const PathFile path = orFail(readPathFile(file));
    if (index < 0 || std::size_t(index) >= path.keyframes.size()) {
        fail(Error::badInput(file + ": has keyframes 0.." +
                             std::to_string(path.keyframes.size() - 1) + ", not " + indexText));
    }
    return {settingsForPath(path), keyframePose(path, std::size_t(index))};
}

}  // namespace flypath::cli
