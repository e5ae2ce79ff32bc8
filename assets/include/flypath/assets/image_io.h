#pragma once
// Writing and reading image buffers through OpenImageIO (kept private to this module).
// Every write goes to a temporary name in the same folder and is renamed when complete.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/core/image.h"

namespace flypath {

// Text attributes stored in an image's header (PNG tEXt chunks, EXR string attributes), e.g.
// {"flypath:isa", "avx2"}; names must not be OpenImageIO's own ("oiio:", "compression", ...).
using ImageText = std::vector<std::pair<std::string, std::string>>;

// 8-bit sRGB PNG of the colour buffer (alpha dropped: frames are opaque).
Status writePng(const std::filesystem::path& file, const ImageBuffers& image,
                const ImageText& text = {});
// Any 8-bit sRGB RGB image (overlays, contact sheets): rgb is width * height * 3 bytes.
Status writePngRgb8(const std::filesystem::path& file, int width, int height,
                    const std::uint8_t* rgb);
// Multi-channel EXR: R,G,B,A, N.X,N.Y,N.Z (eye-space normal), Z (depth), id.
Status writeExr(const std::filesystem::path& file, const ImageBuffers& image,
                const ImageText& text = {});
// Either, chosen by the extension (.png or .exr).
Status writeImage(const std::filesystem::path& file, const ImageBuffers& image,
                  const ImageText& text = {});

// An image's size and its text attributes, without decoding the pixels.
struct ImageHeader {
    int width = 0;
    int height = 0;
    std::map<std::string, std::string> text;
};
Expected<ImageHeader> readImageHeader(const std::filesystem::path& file);

// Reads an EXR written by writeExr back into buffers.
Expected<ImageBuffers> readExr(const std::filesystem::path& file);
// Reads any 8-bit image as RGB (for tests and the report).
Expected<ImageBuffers> readPngAsColor(const std::filesystem::path& file);

// An 8-bit sRGB RGB image encoded as PNG in memory (the bytes writePngRgb8 would write).
Expected<std::string> encodePngRgb8(int width, int height, const std::uint8_t* rgb);
// Standard base64 (RFC 4648, with padding), for data URIs.
std::string base64Encode(const std::string& bytes);

}  // namespace flypath
