#pragma once
// Loading a subject model in any format flypath reads (docs/own_model.md "Formats"): glTF
// 2.0 (.gltf, .glb), OBJ with its MTL materials and textures, PLY with vertex colours, and STL,
// FBX, COLLADA (.dae), 3DS and OFF; each recognised by its content before its name. All go
// through the same limits and URI sandbox (GltfLoadOptions) and report errors as "FILE: what is
// wrong"; other formats are refused with a message that says how to convert them.
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"
#include "flypath/core/settings.h"

namespace flypath {

using ModelLoadOptions = GltfLoadOptions;

// Xyz, Pts and Las hold points only; PLY and OBJ files without faces are point clouds too
// (docs/own_model.md "Point clouds").
enum class ModelFormat { Gltf, Obj, Ply, Stl, Fbx, Collada, ThreeDs, Off, Xyz, Pts, Las };

// The format of a file: by its first bytes when they tell ("glTF" or "{" for glTF, "ply" for
// PLY, "LASF" for LAS, the FBX, COLLADA, OFF, STL and 3DS signatures), else by its extension
// (case-insensitive; .gltf, .glb, .obj, .ply, .stl, .fbx, .dae, .3ds, .off, .xyz, .pts, .las,
// .laz). Nothing when it is none of them; a file that cannot be read is left to the loader to
// report.
std::optional<ModelFormat> modelFormatOf(const std::filesystem::path& file);

// The up axis a file has when nothing says otherwise: z for LAS (by its specification), y for
// the others (glTF's).
UpAxis naturalUpAxis(const std::filesystem::path& file);

// Loads the model with the loader of its format (loadGltf for glTF), applies `placement`.
Expected<Model> loadModel(const std::filesystem::path& file, const ModelLoadOptions& options = {},
                          const glm::mat4& placement = glm::mat4(1.0f));

}  // namespace flypath
