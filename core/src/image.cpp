#include "flypath/core/image.h"

#include <cmath>

namespace flypath {

std::uint8_t linearToSrgb8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    const float srgb =
        linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
    return std::uint8_t(std::lround(srgb * 255.0f));
}

std::vector<std::uint8_t> toRgb8(const ImageBuffers& image) {
    std::vector<std::uint8_t> rgb(image.pixelCount() * 3, 0);
    if (image.color.size() != image.pixelCount() * 4) return rgb;
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = linearToSrgb8(image.color[4 * i + c]);
    }
    return rgb;
}

}  // namespace flypath
