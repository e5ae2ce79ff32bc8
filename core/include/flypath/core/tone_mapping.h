#pragma once
// The display transform's middle step: scene light (linear, unbounded) to display light (linear,
// in [0, 1)), before the sRGB encoding (docs/rendering.md "Tone mapping"). Every colour buffer a
// render returns has been through it, so stills, frames, overlays and the report agree.
#include <cstddef>
#include <glm/glm.hpp>

#include "flypath/core/settings.h"

namespace flypath {

// Khronos PBR Neutral (the reference of the Khronos 3D Commerce group, which model-viewer and
// three.js use for product views): the colour as it is below a peak of 0.76, less a small
// offset that takes the black level of a dielectric's specular out; above it, the peak rolls off
// towards 1 without reaching it, and very bright colours fade towards white.
glm::vec3 pbrNeutral(glm::vec3 linear);

// The scene light that pbrNeutral maps to `display` (each channel in [0, 1); brighter is taken
// as just below 1): what an unlit surface must send so that its colour is shown as it is.
glm::vec3 pbrNeutralInverse(glm::vec3 display);

// One colour through `mapping` (None: clipped to [0, 1] by the encoding, as it stands).
inline glm::vec3 toneMap(ToneMapping mapping, glm::vec3 linear) {
    return mapping == ToneMapping::PbrNeutral ? pbrNeutral(linear) : linear;
}
inline glm::vec3 inverseToneMap(ToneMapping mapping, glm::vec3 display) {
    return mapping == ToneMapping::PbrNeutral ? pbrNeutralInverse(display) : display;
}

// Pixels [first, last) of an RGBA buffer, in place (alpha kept).
void toneMapPixels(ToneMapping mapping, float* rgba, std::size_t first, std::size_t last);

}  // namespace flypath
