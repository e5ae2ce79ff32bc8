// WebP and AVIF textures (glTF's EXT_texture_webp and EXT_texture_avif, or an OBJ material's
// map_Kd), which stb_image does not read: libwebp and libavif decode them to 8-bit RGBA.
#pragma once

#include <cstddef>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

namespace flypath::gltf {

enum class CodedImage { Other, Webp, Avif };

// Which of the two the bytes are, by their signature.
CodedImage codedImageOf(const unsigned char* bytes, std::size_t size);

// The image's width and height from its header, before anything is decoded; nothing (and why
// in `failure`) when the header does not parse.
std::optional<glm::ivec2> codedImageSize(CodedImage format, const unsigned char* bytes,
                                         std::size_t size, std::string& failure);

// The pixels as sRGB-encoded RGBA, 8 bits a channel, rows tightly packed; false (and why in
// `failure`) when they do not decode. `size` is what codedImageSize gave.
bool decodeCodedImage(CodedImage format, const unsigned char* bytes, std::size_t byteCount,
                      glm::ivec2 size, std::vector<unsigned char>& rgba, std::string& failure);

}  // namespace flypath::gltf
