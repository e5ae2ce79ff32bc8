#pragma once
// The renderer's output buffers (AOVs), one value set per pixel, rows from the top.
#include <cstdint>
#include <vector>

namespace flypath {

enum ObjectId : std::uint8_t {
    kIdNothing = 0,
    kIdSubject = 1,
    kIdSeafloor = 2,  // also the studio ground plane
    kIdRocks = 3,
    kIdSeaweed = 4,
    kIdBubbles = 5,
};

struct ImageBuffers {
    int width = 0;
    int height = 0;
    std::vector<float> color;      // RGBA, 4 per pixel, linear (empty when not rendered)
    std::vector<float> normal;     // eye-space xyz, 3 per pixel; camera looks down -z
    std::vector<float> depth;      // distance along the ray; +inf where nothing was hit
    std::vector<std::uint8_t> id;  // ObjectId per pixel

    std::size_t pixelCount() const { return std::size_t(width) * std::size_t(height); }
};

// sRGB transfer, exact and shared by every 8-bit writer.
std::uint8_t linearToSrgb8(float linear);
// 8-bit sRGB RGB pixels of a colour buffer (width * height * 3 bytes).
std::vector<std::uint8_t> toRgb8(const ImageBuffers& image);

}  // namespace flypath
