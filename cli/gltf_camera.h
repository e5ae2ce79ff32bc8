#pragma once
// The fly-through's camera as a glTF 2.0 animation, for Blender, three.js and friends.
#include <filesystem>

#include "flypath/assets/path_file.h"
#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"
#include "render_job.h"

namespace flypath::cli {

// A perspective camera node animated by translation and rotation samplers, one LINEAR key per
// frame time; with `subject`, the model's triangles too, so the file opens as a whole scene.
// .glb writes binary, .gltf JSON with the buffer embedded.
Status writeCameraGltf(const std::filesystem::path& file, const PathFile& path,
                       const FrameSettings& frames, const Model* subject);

}  // namespace flypath::cli
