#pragma once
// glTF materials and base colour textures for the loader. Private to the renderer.
#include <tiny_gltf.h>

#include <map>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"

namespace flypath::gltf {

// Encoded bytes of images that came from a URI (data URI or file), by image index. Images in a
// bufferView are read from the validated bufferView instead.
using EncodedImages = std::map<int, std::vector<unsigned char>>;

// Fills model.materials (one per glTF material, same indices) and model.textures (decoded
// baseColorTexture images, linear RGBA). Material mistakes become warnings and fall back to
// the default; only a texture over options.maxTextureDimension is an error.
Status buildMaterials(const tinygltf::Model& document, const EncodedImages& encodedImages,
                      const std::string& fileLabel, const GltfLoadOptions& options, Model& model);

// sRGB transfer function to linear, for colour texels.
float srgbToLinear(float encoded);

}  // namespace flypath::gltf
