#pragma once
// The tile loop: primary rays through one tile's packets, their surfaces shaded by the look,
// and the AOVs (depth, id, subject, normal) of each pixel's first sample.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "embree_scene.h"
#include "environment.h"
#include "flypath/core/image.h"
#include "flypath/core/tone_mapping.h"
#include "flypath/renderer/render_scene.h"
#include "subject_hierarchy.h"
#include "surface_hit.h"
#include "surfaces.h"
#include "view.h"

namespace flypath {

constexpr int kTileWidth = 16;
constexpr int kTileHeight = 8;
static_assert(kTileWidth % kPacketWidth == 0 && kTileHeight % kPacketHeight == 0,
              "a tile is a whole number of packets");

// What every tile of one render reads.
struct FrameContext {
    const EmbreeScene& scene;
    const Environment& environment;
    const SurfaceReader& surfaces;
    View view;
    double time = 0.0;  // of the animated elements
    // What the colours go through before they are written (render() applies it to the finished
    // image); whatever judges a colour as 8-bit sRGB judges it after this (displayToSrgb8).
    ToneMapping toneMapping = ToneMapping::PbrNeutral;
};

// A scene-light colour as the 8-bit sRGB it will be written as.
struct Srgb8 {
    std::uint8_t c[3];
};
inline Srgb8 displayToSrgb8(ToneMapping mapping, const glm::vec3& linear) {
    const glm::vec3 shown = toneMap(mapping, linear);
    return {{linearToSrgb8Fast(shown.r), linearToSrgb8Fast(shown.g), linearToSrgb8Fast(shown.b)}};
}

// The pixels [x0, x1) x [y0, y1).
struct TileRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// What a pass over the image writes, besides `out`.
struct TilePass {
    const RenderOptions& options;  // options.spp samples a pixel
    ImageBuffers& out;
    const PacketMask* mask = nullptr;  // only its marked packets, when given
    // One sample a pixel on a textured model (adaptive sampling's first pass): each pixel's
    // colour with its texture's average in place of the texture, as 8-bit sRGB, 3 bytes a pixel
    // (what is left of the image's detail once the texture filter has taken its own); and in
    // `tags`, a byte a pixel, its surfaceTag.
    std::uint8_t* untextured = nullptr;
    std::uint8_t* tags = nullptr;
};

// Primary rays through the image points (px[l], py[l]) of the valid lanes.
void castPrimary(const FrameContext& frame, const float* px, const float* py, const int* valid,
                 RTCIntersectContext& context, RayHitPacket& packet, PacketColours& directions);

// One tile of a pass. Returns the primary rays traced.
std::uint64_t renderTile(const FrameContext& frame, const TilePass& pass, const TileRect& tile);

// Runs `work(TileRect)` on every tile of a width x height image, on the TBB pool when
// `parallel`. Returns the sum of what it returned.
template <class Work>
std::uint64_t forEachTile(int width, int height, bool parallel, Work&& work) {
    const int tilesX = (width + kTileWidth - 1) / kTileWidth;
    const int tilesY = (height + kTileHeight - 1) / kTileHeight;
    std::atomic<std::uint64_t> total{0};
    const auto run = [&](int begin, int end) {
        std::uint64_t sum = 0;
        for (int tile = begin; tile < end; ++tile) {
            const int x = (tile % tilesX) * kTileWidth, y = (tile / tilesX) * kTileHeight;
            sum += work(
                TileRect{x, y, std::min(x + kTileWidth, width), std::min(y + kTileHeight, height)});
        }
        total += sum;
    };
    if (parallel) {
        tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY),
                          [&](const tbb::blocked_range<int>& r) { run(r.begin(), r.end()); });
    } else {
        run(0, tilesX * tilesY);
    }
    return total.load();
}

}  // namespace flypath
