#include "flypath/core/texel.h"

#include <algorithm>
#include <cmath>

namespace flypath {
namespace {

TexelTables makeTables() {
    TexelTables tables;
    for (int b = 0; b < 256; ++b) {
        const float encoded = static_cast<float>(b) / 255.0f;
        tables.colour[b] = srgbToLinear(encoded);
        tables.alpha[b] = encoded;
    }
    return tables;
}

std::uint8_t nearest(const float (&table)[256], float value) {
    if (!(value > table[0])) return 0;  // also NaN
    if (value >= table[255]) return 255;
    // The first entry at or above the value, then whichever neighbour is nearer.
    const int above = int(std::lower_bound(table, table + 256, value) - table);
    const int below = above - 1;
    return std::uint8_t(value - table[below] <= table[above] - value ? below : above);
}

}  // namespace

float srgbToLinear(float encoded) {
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

const TexelTables kTexelTables = makeTables();

std::uint8_t encodeColour(float linear) { return nearest(kTexelTables.colour, linear); }
std::uint8_t encodeAlpha(float alpha) { return nearest(kTexelTables.alpha, alpha); }

}  // namespace flypath
