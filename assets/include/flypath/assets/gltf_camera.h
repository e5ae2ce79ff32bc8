#pragma once
// The fly-through's camera as a glTF 2.0 animation, for Blender, three.js and friends.
#include <filesystem>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"

namespace flypath {

// The camera of a played-back path: one pose a frame, frame f at f / fps seconds.
struct CameraAnimation {
    std::vector<CameraPose> poses;
    double fps = 30.0;
    double fovDeg = 50.0;  // vertical
    double aspectRatio = 16.0 / 9.0;
};

// A perspective camera node animated by translation and rotation samplers, one LINEAR key per
// pose; with `subject`, the model's triangles too, so the file opens as a whole scene. With
// `rootFromScene`, both go under a root node of that transform (in double), which puts them in
// the model's own frame (export-gltf --model-frame). .glb writes binary, .gltf JSON with the
// buffer embedded; either through a temporary file.
Status writeCameraGltf(const std::filesystem::path& file, const CameraAnimation& animation,
                       const Model* subject, const glm::dmat4* rootFromScene = nullptr);

}  // namespace flypath
