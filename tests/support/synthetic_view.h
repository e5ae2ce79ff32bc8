#pragma once
// Views drawn by hand for the scoring tests and benchmarks (bench/scoring_bench.cpp): buffers
// shaped like an evaluation render's, filled with nothing, for the caller to paint a subject
// into. Header-only, without GoogleTest, so the benchmarks can use it.
#include <cmath>
#include <cstddef>

#include "flypath/core/image.h"

namespace flypath::testing {

// width x height of nothing: ids kIdNothing, eye-space normals (0, 0, normalZ), depth +inf,
// and colour (background, background, background, 1).
inline ImageBuffers blankView(int width, int height, float background = 0.0f,
                              float normalZ = 0.0f) {
    ImageBuffers view;
    view.width = width;
    view.height = height;
    const std::size_t pixels = view.pixelCount();
    view.id.assign(pixels, kIdNothing);
    view.normal.assign(3 * pixels, 0.0f);
    for (std::size_t i = 0; i < pixels; ++i) view.normal[3 * i + 2] = normalZ;
    view.color.assign(4 * pixels, background);
    for (std::size_t i = 0; i < pixels; ++i) view.color[4 * i + 3] = 1.0f;
    view.depth.assign(pixels, INFINITY);
    return view;
}

}  // namespace flypath::testing
