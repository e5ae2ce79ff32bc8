#include "flypath/core/tone_mapping.h"

#include <algorithm>
#include <cmath>

namespace flypath {

namespace {
constexpr float kStartCompression = 0.8f - 0.04f;
constexpr float kDesaturation = 0.15f;
}  // namespace

glm::vec3 pbrNeutral(glm::vec3 color) {
    // No negative light; std::max(0, NaN) is 0, so a NaN reads as black.
    for (int c = 0; c < 3; ++c) color[c] = std::max(0.0f, color[c]);
    const float lowest = std::min({color.r, color.g, color.b});
    const float offset = lowest < 0.08f ? lowest - 6.25f * lowest * lowest : 0.04f;
    color -= offset;
    const float peak = std::max({color.r, color.g, color.b});
    if (peak < kStartCompression) return color;
    constexpr float d = 1.0f - kStartCompression;
    const float newPeak = 1.0f - d * d / (peak + d - kStartCompression);
    color *= newPeak / peak;
    const float g = 1.0f - 1.0f / (kDesaturation * (peak - newPeak) + 1.0f);
    return glm::mix(color, glm::vec3(newPeak), g);
}

glm::vec3 pbrNeutralInverse(glm::vec3 display) {
    constexpr float kBrightest = 0.9999f;
    for (int c = 0; c < 3; ++c) display[c] = std::clamp(display[c], 0.0f, kBrightest);
    glm::vec3 color = display;
    const float newPeak = std::max({display.r, display.g, display.b});
    if (newPeak >= kStartCompression) {
        // The peak the compression came from, then the fade towards it undone.
        constexpr float d = 1.0f - kStartCompression;
        const float peak = d * d / (1.0f - newPeak) - d + kStartCompression;
        const float g = 1.0f - 1.0f / (kDesaturation * (peak - newPeak) + 1.0f);
        color = (display - g * newPeak) / (1.0f - g) * (peak / newPeak);
    }
    // The offset: 0.04 from a lowest channel of 0.08 up, else lowest - 6.25 lowest^2, which left
    // 6.25 lowest^2.
    const float lowest = std::max(0.0f, std::min({color.r, color.g, color.b}));
    const float offset = lowest >= 0.04f ? 0.04f : std::sqrt(lowest / 6.25f) - lowest;
    return color + offset;
}

void toneMapPixels(ToneMapping mapping, float* rgba, std::size_t first, std::size_t last) {
    if (mapping == ToneMapping::None) return;
    for (std::size_t p = first; p < last; ++p) {
        float* c = rgba + 4 * p;
        const glm::vec3 mapped = pbrNeutral({c[0], c[1], c[2]});
        c[0] = mapped.r;
        c[1] = mapped.g;
        c[2] = mapped.b;
    }
}

}  // namespace flypath
