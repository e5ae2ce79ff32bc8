#pragma once
// Where in its pixel each sample of a pixel lies (RenderOptions::spp, adaptive sampling).
#include <array>
#include <glm/glm.hpp>

namespace flypath {

// Sample `sample`'s offset in [0, 1)^2 from the pixel's top left corner (pixelSampleOffset
// without the table).
glm::vec2 computeSampleOffset(int sample);

// The offsets of the first kSampleOffsets samples, computed once: a render reads one for
// every sample it traces.
constexpr int kSampleOffsets = 1024;
using SampleOffsetTable = std::array<glm::vec2, kSampleOffsets>;
SampleOffsetTable computeSampleOffsets();
inline const SampleOffsetTable& sampleOffsets() {
    static const SampleOffsetTable table = computeSampleOffsets();
    return table;
}
inline glm::vec2 sampleOffset(int sample) {
    return sample >= 0 && sample < kSampleOffsets ? sampleOffsets()[std::size_t(sample)]
                                                  : computeSampleOffset(sample < 0 ? 0 : sample);
}

}  // namespace flypath
