#pragma once
// glTF materials and base colour textures for the loader. Private to the renderer.
#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <map>
#include <optional>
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
// baseColorTexture images, 8-bit RGBA). Material mistakes become warnings and fall back to
// the default; only a texture over options.maxTextureDimension is an error.
Status buildMaterials(const tinygltf::Model& document, const EncodedImages& encodedImages,
                      const std::string& fileLabel, const GltfLoadOptions& options, Model& model);

// Which uv set a material's base colour texture reads (textureInfo.texCoord, or the
// KHR_texture_transform texCoord that overrides it) and the transform of that extension
// (uv' = matrix * (u, v, 1)); nothing when the material has no base colour texture. A material
// with an emissive texture and no base colour texture reads the emissive texture's.
struct BaseColorUvs {
    int texCoord = 0;
    std::optional<glm::dmat3> transform;
};
std::optional<BaseColorUvs> baseColorUvs(const tinygltf::Model& document, int material);

// Decodes an encoded image (PNG, JPEG, WebP, AVIF) into model.textures as 8-bit RGBA (sRGB
// colour, linear alpha); its index, or -1 with a warning naming `label` when it cannot be decoded.
// An image larger than options.maxTextureDimension is an error.
Expected<int> addTexture(const unsigned char* bytes, std::size_t size, const std::string& label,
                         const std::string& fileLabel, const GltfLoadOptions& options,
                         Model& model);

}  // namespace flypath::gltf
