#pragma once
// How legible a render is (docs/rendering.md "The studio"), as scripts/legibility.py measures a
// still: the share of pixels clipped (a channel at 254 or more) and the mean 8-bit luminance
// step across the subject's silhouette, a ring just inside the subject mask against a ring just
// outside it.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "flypath/core/image.h"

namespace flypath::testing {

constexpr int kSilhouetteRing = 3;  // pixels either side of the silhouette

inline double luminance8(const std::uint8_t* rgb) {
    return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

inline double clippedFraction(const std::vector<std::uint8_t>& rgb) {
    std::size_t clipped = 0;
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
        clipped += std::max({rgb[i], rgb[i + 1], rgb[i + 2]}) >= 254 ? 1 : 0;
    return rgb.empty() ? 0.0 : double(clipped) / double(rgb.size() / 3);
}

// Mean luminance of the subject pixels within kSilhouetteRing of a non-subject pixel, less that
// of the non-subject pixels within kSilhouetteRing of a subject pixel.
inline double silhouetteStep(const std::vector<std::uint8_t>& rgb,
                             const std::vector<std::uint8_t>& subject, int width, int height) {
    double sums[2] = {0.0, 0.0};
    std::size_t counts[2] = {0, 0};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const bool inside = subject[std::size_t(y) * width + x] != 0;
            bool nearOther = false;
            for (int dy = -kSilhouetteRing; dy <= kSilhouetteRing && !nearOther; ++dy) {
                for (int dx = -kSilhouetteRing; dx <= kSilhouetteRing && !nearOther; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    nearOther = xx >= 0 && xx < width && yy >= 0 && yy < height &&
                                (subject[std::size_t(yy) * width + xx] != 0) != inside;
                }
            }
            if (!nearOther) continue;
            const std::size_t p = std::size_t(y) * width + x;
            sums[inside ? 0 : 1] += luminance8(&rgb[3 * p]);
            ++counts[inside ? 0 : 1];
        }
    }
    if (counts[0] == 0 || counts[1] == 0) return 0.0;
    return sums[0] / double(counts[0]) - sums[1] / double(counts[1]);
}

}  // namespace flypath::testing
