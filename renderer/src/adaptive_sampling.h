#pragma once
// Adaptive anti-aliasing (docs/rendering.md "Sampling"): one sample a pixel first, then more in the
// pixels that differ from a neighbour, and the rest up to RenderOptions::spp where those
// samples disagree. Every decision reads only the first pass's finished image or a pixel's own
// samples, so the result is the same for any thread count and tile order.
#include "flypath/core/image.h"
#include "flypath/renderer/render_scene.h"
#include "tile_loop.h"

namespace flypath {

// Renders the whole image adaptively into `out` (sized and with its AOV buffers), counting
// the rays and refined pixels in `stats`.
void renderAdaptive(const FrameContext& frame, const RenderOptions& options, ImageBuffers& out,
                    RenderStats& stats);

}  // namespace flypath
