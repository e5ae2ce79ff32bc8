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
    // The 1-based index of the subject a kIdSubject pixel shows (scene "subjects"), 0 elsewhere.
    std::vector<std::uint8_t> subject;

    std::size_t pixelCount() const { return std::size_t(width) * std::size_t(height); }
};

// An 8-bit sRGB RGB picture drawn for people (a score overlay), rows from the top: what a PNG
// holds, with no float buffers to convert.
struct Rgb8Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3

    bool empty() const { return rgb.empty(); }
};

// sRGB transfer, exact and shared by every 8-bit writer.
std::uint8_t linearToSrgb8(float linear);
// The same value from a table of the 255 thresholds between 8-bit steps, without a pow: what
// every image conversion below uses (tests/core compare the two).
std::uint8_t linearToSrgb8Fast(float linear);
// 8-bit sRGB RGB pixels of a colour buffer (width * height * 3 bytes).
std::vector<std::uint8_t> toRgb8(const ImageBuffers& image);
// The same into `rgb`, whose memory is reused.
void toRgb8(const ImageBuffers& image, std::vector<std::uint8_t>& rgb);
// Rows [y0, y1) of the colour buffer (which must be there) into (y1 - y0) * width * 3 bytes.
void toRgb8Rows(const ImageBuffers& image, int y0, int y1, std::uint8_t* rgb);

// Peak signal-to-noise ratio in dB of two colour buffers of one size as 8-bit sRGB images
// (R, G and B): 10 log10(255^2 / mean squared difference); +inf when they are the same.
double psnr8(const ImageBuffers& a, const ImageBuffers& b);

}  // namespace flypath
