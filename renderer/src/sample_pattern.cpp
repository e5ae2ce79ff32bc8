#include "sample_pattern.h"

#include <algorithm>
#include <cmath>

#include "flypath/renderer/render_scene.h"

namespace flypath {

// The first sample is the pixel's centre (it also fills the AOVs); samples 1-3 ring it and 4-11
// are four pairs mirrored through it, placed so that a straight edge's covered area is measured
// well; from 12 on, points of the R2 sequence in mirrored pairs. Every prefix a render stops at
// (1, 4, 6, 8, 10, 12 or any even count beyond) averages to the centre, so that no edge shifts.
glm::vec2 computeSampleOffset(int sample) {
    static constexpr float kFirst[12][2] = {
        {0.5000f, 0.5000f}, {0.7571f, 0.8064f}, {0.1061f, 0.5695f}, {0.6368f, 0.1241f},
        {0.7994f, 0.4979f}, {0.2006f, 0.5021f}, {0.1461f, 0.1540f}, {0.8539f, 0.8460f},
        {0.1500f, 0.8552f}, {0.8500f, 0.1448f}, {0.5095f, 0.7904f}, {0.4905f, 0.2096f}};
    if (sample < 12) return {kFirst[sample][0], kFirst[sample][1]};
    constexpr double g = 1.32471795724474602596;
    const double a1 = 1.0 / g, a2 = 1.0 / (g * g);
    const int j = (sample - 12) / 2 + 1;
    double x = 0.5 + a1 * j, y = 0.5 + a2 * j;
    x -= std::floor(x);
    y -= std::floor(y);
    if (sample % 2 == 1) {
        x = 1.0 - x;
        y = 1.0 - y;
    }
    return {float(x), float(y)};
}

SampleOffsetTable computeSampleOffsets() {
    SampleOffsetTable offsets{};
    for (int i = 0; i < kSampleOffsets; ++i) offsets[std::size_t(i)] = computeSampleOffset(i);
    return offsets;
}

glm::vec2 pixelSampleOffset(int sample) { return sampleOffset(sample); }

const char* samplePattern(const RenderSettings& settings) {
    return settings.sampling == Sampling::Adaptive ? kAdaptiveSamplePattern : kSamplePattern;
}

}  // namespace flypath
