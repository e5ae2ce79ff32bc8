#include "gltf_materials.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

#include "flypath/core/texel.h"
#include "gltf_schema.h"
#include "stb_image.h"
#include "texture_codecs.h"

namespace flypath::gltf {
namespace {

struct StbImageDeleter {
    void operator()(void* pixels) const { stbi_image_free(pixels); }
};

// A non-owning view of encoded image bytes.
struct ByteSpan {
    const unsigned char* data = nullptr;
    std::size_t size = 0;
};

class MaterialBuilder {
public:
    MaterialBuilder(const tinygltf::Model& document, const EncodedImages& encodedImages,
                    const std::string& fileLabel, const GltfLoadOptions& options, Model& model)
        : document_(document),
          encodedImages_(encodedImages),
          fileLabel_(fileLabel),
          options_(options),
          model_(model) {}

    Status run() {
        model_.materials.clear();
        model_.materials.reserve(document_.materials.size());
        for (std::size_t i = 0; i < document_.materials.size(); ++i) {
            Material material;
            if (auto s = buildMaterial(i, material); !s) return s;
            model_.materials.push_back(material);
        }
        return {};
    }

private:
    void warn(const std::string& what) { model_.warnings.push_back(fileLabel_ + ": " + what); }

    Status buildMaterial(std::size_t index, Material& material) {
        const tinygltf::Material& source = document_.materials[index];
        const std::string label = "material " + std::to_string(index);
        const std::vector<double>& factor = source.pbrMetallicRoughness.baseColorFactor;
        bool factorValid = factor.size() == 4;
        for (double f : factor) factorValid = factorValid && std::isfinite(f);
        if (factorValid) {
            material.baseColorFactor = glm::vec4(factor[0], factor[1], factor[2], factor[3]);
        } else {
            warn(label + " has a malformed baseColorFactor; using white");
        }
        material.unlit = source.extensions.count("KHR_materials_unlit") > 0;
        readFactors(source, label, material);

        Expected<int> base =
            textureOf(source.pbrMetallicRoughness.baseColorTexture, label + " baseColorTexture");
        if (!base) return base.error();
        material.baseColorTexture = *base;
        Expected<int> emissive = textureOf(source.emissiveTexture, label + " emissiveTexture");
        if (!emissive) return emissive.error();
        material.emissiveTexture = *emissive;
        return {};
    }

    // Metallic-roughness, emission (times KHR_materials_emissive_strength) and alpha mode; a
    // value out of its range is clamped into it, a malformed one keeps the default.
    void readFactors(const tinygltf::Material& source, const std::string& label,
                     Material& material) {
        const auto unit = [](double value, float fallback) {
            return std::isfinite(value) ? float(std::clamp(value, 0.0, 1.0)) : fallback;
        };
        material.metallicFactor = unit(source.pbrMetallicRoughness.metallicFactor, 1.0f);
        material.roughnessFactor = unit(source.pbrMetallicRoughness.roughnessFactor, 1.0f);
        material.alphaCutoff =
            std::isfinite(source.alphaCutoff) ? float(std::max(source.alphaCutoff, 0.0)) : 0.5f;
        if (source.alphaMode == "MASK") {
            material.alphaMode = AlphaMode::Mask;
        } else if (source.alphaMode == "BLEND") {
            material.alphaMode = AlphaMode::Blend;
        } else if (source.alphaMode != "OPAQUE") {
            warn(label + " has an unknown alphaMode \"" + source.alphaMode + "\"; using OPAQUE");
        }
        const std::vector<double>& emissive = source.emissiveFactor;
        double strength = 1.0;
        if (auto it = source.extensions.find("KHR_materials_emissive_strength");
            it != source.extensions.end() && it->second.IsObject() &&
            it->second.Get("emissiveStrength").IsNumber()) {
            strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
        }
        bool valid = emissive.size() == 3 && std::isfinite(strength) && strength >= 0.0;
        for (double e : emissive) valid = valid && std::isfinite(e) && e >= 0.0;
        if (valid) {
            material.emissiveFactor =
                glm::vec3(glm::dvec3(emissive[0], emissive[1], emissive[2]) * strength);
        } else if (!emissive.empty()) {
            warn(label + " has a malformed emissiveFactor; using none");
        }
    }

    // The model texture a textureInfo names, decoded; -1 (with a warning) when it has none.
    Expected<int> textureOf(const tinygltf::TextureInfo& info, const std::string& textureLabel) {
        if (info.index == -1) return -1;
        if (info.index < 0 || static_cast<std::size_t>(info.index) >= document_.textures.size()) {
            warn(textureLabel + " refers to texture " + std::to_string(info.index) +
                 ", but there are " + std::to_string(document_.textures.size()) +
                 " textures; using no texture");
            return -1;
        }
        const int image = imageOfTexture(document_.textures[info.index]);
        if (image < 0 || static_cast<std::size_t>(image) >= document_.images.size()) {
            warn(textureLabel + ": texture " + std::to_string(info.index) +
                 " has no usable image (source " + std::to_string(image) + "); using no texture");
            return -1;
        }
        return textureForImage(image);
    }

    // The image a texture reads: its EXT_texture_webp or EXT_texture_avif source when it has
    // one (its plain source is then a fallback for viewers without them), else its source.
    static int imageOfTexture(const tinygltf::Texture& texture) {
        for (const char* name : {"EXT_texture_avif", "EXT_texture_webp"}) {
            auto it = texture.extensions.find(name);
            if (it == texture.extensions.end() || !it->second.IsObject()) continue;
            const tinygltf::Value& source = it->second.Get("source");
            if (source.IsInt() || source.IsNumber()) return source.GetNumberAsInt();
        }
        return texture.source;
    }

    ByteSpan encodedBytes(int imageIndex) const {
        const tinygltf::Image& image = document_.images[imageIndex];
        if (image.bufferView >= 0) {
            // bufferViews were validated to lie inside their buffers before we get here.
            if (static_cast<std::size_t>(image.bufferView) >= document_.bufferViews.size()) {
                return {};
            }
            const tinygltf::BufferView& view = document_.bufferViews[image.bufferView];
            return {document_.buffers[view.buffer].data.data() + view.byteOffset, view.byteLength};
        }
        auto it = encodedImages_.find(imageIndex);
        if (it == encodedImages_.end()) return {};
        return {it->second.data(), it->second.size()};
    }

    // Decodes an image once, however many textures use it, and one file once, however many
    // images name it. -1 when it cannot be decoded.
    Expected<int> textureForImage(int imageIndex) {
        auto cached = textureOfImage_.find(imageIndex);
        if (cached != textureOfImage_.end()) return cached->second;
        const std::string& uri = document_.images[imageIndex].uri;
        const bool file = !uri.empty() && uri.rfind("data:", 0) != 0;
        if (auto same = textureOfUri_.find(uri); file && same != textureOfUri_.end()) {
            textureOfImage_.emplace(imageIndex, same->second);
            return same->second;
        }
        Expected<int> texture = decodeImage(imageIndex);
        if (texture) {
            textureOfImage_.emplace(imageIndex, *texture);
            if (file) textureOfUri_.emplace(uri, *texture);
        }
        return texture;
    }

    Expected<int> decodeImage(int imageIndex) {
        const tinygltf::Image& image = document_.images[imageIndex];
        const std::string label =
            "image " + std::to_string(imageIndex) +
            (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? std::string()
                                                                   : " (\"" + image.uri + "\")");
        if (image.uri == kUnusableImageUri) return -1;  // the schema check warned already
        const ByteSpan bytes = encodedBytes(imageIndex);
        if (bytes.data == nullptr || bytes.size == 0) {
            warn(label + " could not be read; using no texture");
            return -1;
        }
        return addTexture(bytes.data, bytes.size, label, fileLabel_, options_, model_);
    }

    const tinygltf::Model& document_;
    const EncodedImages& encodedImages_;
    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    Model& model_;
    std::map<int, int> textureOfImage_;
    std::map<std::string, int> textureOfUri_;
};

// RGBA pixels as the texture keeps them: 8 bits a channel, as the file encoded them (16-bit
// images rounded to 8).
template <class Channel>
void fillTexture(Texture& texture, int width, int height, const Channel* pixels) {
    texture.width = width;
    texture.height = height;
    const std::size_t values = static_cast<std::size_t>(width) * height * 4;
    if constexpr (sizeof(Channel) == 1) {
        texture.rgba.assign(pixels, pixels + values);
    } else {
        texture.rgba.resize(values);
        for (std::size_t i = 0; i < values; ++i) {
            texture.rgba[i] =
                static_cast<std::uint8_t>((unsigned(pixels[i]) * 255u + 32767u) / 65535u);
        }
    }
}

// The transform KHR_texture_transform gives a textureInfo, when it has one.
std::optional<glm::dmat3> textureTransform(const tinygltf::TextureInfo& info, int& texCoord) {
    auto it = info.extensions.find("KHR_texture_transform");
    if (it == info.extensions.end() || !it->second.IsObject()) return std::nullopt;
    const tinygltf::Value& ext = it->second;
    auto pair = [&](const char* key, glm::dvec2 fallback) {
        if (!ext.Has(key)) return fallback;
        const tinygltf::Value& v = ext.Get(key);
        if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber()) {
            return fallback;
        }
        return glm::dvec2(v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble());
    };
    const glm::dvec2 offset = pair("offset", glm::dvec2(0.0));
    const glm::dvec2 scale = pair("scale", glm::dvec2(1.0));
    double rotation = 0.0;
    if (ext.Has("rotation") && ext.Get("rotation").IsNumber()) {
        rotation = ext.Get("rotation").GetNumberAsDouble();
    }
    if (ext.Has("texCoord") && ext.Get("texCoord").IsInt() &&
        ext.Get("texCoord").GetNumberAsInt() >= 0) {
        texCoord = ext.Get("texCoord").GetNumberAsInt();
    }
    // uv' = T R S uv. R rotates counter-clockwise in uv space, where v points down, which is
    // clockwise in the usual y-up sense: u' = cos u + sin v, v' = -sin u + cos v (the
    // sample models, glTF-Sample-Viewer and three.js agree on this direction).
    const double c = std::cos(rotation);
    const double s = std::sin(rotation);
    const glm::dmat3 translation(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::dmat3 rotate(c, -s, 0, s, c, 0, 0, 0, 1);
    const glm::dmat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    const glm::dmat3 matrix = translation * rotate * scaling;
    for (int col = 0; col < 3; ++col) {
        for (int row = 0; row < 3; ++row) {
            if (!std::isfinite(matrix[col][row])) return std::nullopt;
        }
    }
    return matrix;
}

// A PNG's width and height from its IHDR chunk, or nothing for bytes that do not begin a PNG.
std::optional<glm::ivec2> pngSize(const unsigned char* bytes, std::size_t byteCount) {
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (byteCount < 24 || std::memcmp(bytes, kSignature, 8) != 0 ||
        std::memcmp(bytes + 12, "IHDR", 4) != 0) {
        return std::nullopt;
    }
    auto big32 = [&](std::size_t at) {
        return std::uint32_t(bytes[at]) << 24 | std::uint32_t(bytes[at + 1]) << 16 |
               std::uint32_t(bytes[at + 2]) << 8 | std::uint32_t(bytes[at + 3]);
    };
    const std::uint32_t width = big32(16), height = big32(20);
    constexpr std::uint32_t kLargest = std::numeric_limits<int>::max();
    return glm::ivec2(int(std::min(width, kLargest)), int(std::min(height, kLargest)));
}

// What a texture of `size` holds in memory, its mip levels (a third more) with it.
std::uint64_t textureBytes(glm::ivec2 size) {
    return std::uint64_t(size.x) * std::uint64_t(size.y) * 4 * 4 / 3;
}

std::string megabytes(std::uint64_t bytes) {
    return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB";
}

// The rules for a texture's size, whatever decodes it: each side within maxTextureDimension,
// and the model's textures together within maxTextureBytes.
std::optional<Error> sizeLimitError(glm::ivec2 size, const std::string& label,
                                    const std::string& fileLabel, const GltfLoadOptions& options,
                                    const Model& model) {
    if (size.x > options.maxTextureDimension || size.y > options.maxTextureDimension) {
        return Error::badInput(fileLabel + ": " + label + " is " + std::to_string(size.x) + "x" +
                               std::to_string(size.y) +
                               ", larger than the limit maxTextureDimension (" +
                               std::to_string(options.maxTextureDimension) + ")");
    }
    std::uint64_t before = 0;
    for (const Texture& texture : model.textures)
        before += textureBytes({texture.width, texture.height});
    const std::uint64_t total = before + textureBytes(size);
    if (total <= options.maxTextureBytes) return std::nullopt;
    const std::size_t count = model.textures.size();
    return Error::badInput(
        fileLabel + ": " + label + " (" + std::to_string(size.x) + "x" + std::to_string(size.y) +
        ", " + megabytes(textureBytes(size)) + " with its mip levels)" +
        (count == 0
             ? std::string()
             : " and the " + std::to_string(count) + (count == 1 ? " texture" : " textures") +
                   " before it (" + megabytes(before) + ")") +
        " need more than the limit maxTextureBytes (" + megabytes(options.maxTextureBytes) + ")");
}

}  // namespace

std::optional<BaseColorUvs> baseColorUvs(const tinygltf::Model& document, int material) {
    if (material < 0 || static_cast<std::size_t>(material) >= document.materials.size()) {
        return std::nullopt;
    }
    // A material with an emissive texture alone reads that texture's uv set instead.
    const tinygltf::Material& source = document.materials[material];
    const tinygltf::TextureInfo& info = source.pbrMetallicRoughness.baseColorTexture.index >= 0
                                            ? source.pbrMetallicRoughness.baseColorTexture
                                            : source.emissiveTexture;
    if (info.index < 0) return std::nullopt;
    BaseColorUvs uvs;
    uvs.texCoord = std::max(info.texCoord, 0);
    uvs.transform = textureTransform(info, uvs.texCoord);
    return uvs;
}

Expected<int> addTexture(const unsigned char* bytes, std::size_t byteCount,
                         const std::string& label, const std::string& fileLabel,
                         const GltfLoadOptions& options, Model& model) {
    auto warn = [&](const std::string& what) { model.warnings.push_back(fileLabel + ": " + what); };
    if (bytes == nullptr || byteCount == 0) {
        warn(label + " could not be read; using no texture");
        return -1;
    }
    if (byteCount > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        warn(label + " is too large to decode; using no texture");
        return -1;
    }
    const int size = static_cast<int>(byteCount);
    int width = 0;
    int height = 0;
    int channels = 0;
    const CodedImage coded = codedImageOf(bytes, byteCount);
    if (coded != CodedImage::Other) {
        std::string failure;
        const std::optional<glm::ivec2> header = codedImageSize(coded, bytes, byteCount, failure);
        if (!header) {
            warn(label + " could not be decoded (" + failure + "); using no texture");
            return -1;
        }
        if (auto limit = sizeLimitError(*header, label, fileLabel, options, model)) return *limit;
        std::vector<unsigned char> rgba;
        if (!decodeCodedImage(coded, bytes, byteCount, *header, rgba, failure)) {
            warn(label + " could not be decoded (" + failure + "); using no texture");
            return -1;
        }
        Texture texture;
        fillTexture(texture, header->x, header->y, rgba.data());
        model.textures.push_back(std::move(texture));
        return static_cast<int>(model.textures.size() - 1);
    }
    const bool known = stbi_info_from_memory(bytes, size, &width, &height, &channels) != 0;
    if (!known) {
        // stb refuses a PNG over 2^30 bytes decoded before it gives its size; the limit below
        // names such an image as it names any other too large.
        const std::optional<glm::ivec2> png = pngSize(bytes, byteCount);
        if (!png) {
            warn(label + " could not be decoded (" + stbi_failure_reason() + "); using no texture");
            return -1;
        }
        width = png->x;
        height = png->y;
    }
    if (auto limit = sizeLimitError({width, height}, label, fileLabel, options, model)) {
        return *limit;
    }
    if (!known) {
        warn(label + " could not be decoded (" + stbi_failure_reason() + "); using no texture");
        return -1;
    }
    Texture texture;
    const bool sixteenBit = stbi_is_16_bit_from_memory(bytes, size) != 0;
    bool decoded = false;
    if (sixteenBit) {
        std::unique_ptr<stbi_us, StbImageDeleter> pixels(
            stbi_load_16_from_memory(bytes, size, &width, &height, &channels, 4));
        if (pixels) fillTexture(texture, width, height, pixels.get());
        decoded = pixels != nullptr;
    } else {
        std::unique_ptr<stbi_uc, StbImageDeleter> pixels(
            stbi_load_from_memory(bytes, size, &width, &height, &channels, 4));
        if (pixels) fillTexture(texture, width, height, pixels.get());
        decoded = pixels != nullptr;
    }
    if (!decoded) {
        warn(label + " could not be decoded (" + stbi_failure_reason() + "); using no texture");
        return -1;
    }
    model.textures.push_back(std::move(texture));
    return static_cast<int>(model.textures.size() - 1);
}

Status buildMaterials(const tinygltf::Model& document, const EncodedImages& encodedImages,
                      const std::string& fileLabel, const GltfLoadOptions& options, Model& model) {
    return MaterialBuilder(document, encodedImages, fileLabel, options, model).run();
}

}  // namespace flypath::gltf
