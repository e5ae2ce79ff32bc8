#pragma once
// 8-bit texels, as image files store them (colour sRGB-encoded, alpha linear), to linear colour
// and back. Decoding is a table of the sRGB curve, so a texel reads as the same float wherever
// it is read; encoding picks the nearest byte, so encoding a decoded texel gives its byte back.
#include <cstdint>
#include <glm/glm.hpp>

namespace flypath {

// The sRGB transfer function, encoded value in [0, 1] to linear.
float srgbToLinear(float encoded);

struct TexelTables {
    float colour[256];  // srgbToLinear(byte / 255)
    float alpha[256];   // byte / 255
};
extern const TexelTables kTexelTables;

inline glm::vec4 decodeTexel(const std::uint8_t* texel) {
    return {kTexelTables.colour[texel[0]], kTexelTables.colour[texel[1]],
            kTexelTables.colour[texel[2]], kTexelTables.alpha[texel[3]]};
}

// The byte whose decoded value is nearest (ties to the lower byte); NaN and below 0 give 0,
// above 1 gives 255.
std::uint8_t encodeColour(float linear);
std::uint8_t encodeAlpha(float alpha);

inline void encodeTexel(const glm::vec4& linear, std::uint8_t* texel) {
    texel[0] = encodeColour(linear.r);
    texel[1] = encodeColour(linear.g);
    texel[2] = encodeColour(linear.b);
    texel[3] = encodeAlpha(linear.a);
}

}  // namespace flypath
