#pragma once
// Filtered texture lookups: a mip pyramid of a model's base colour texture, sampled
// trilinearly at the level that matches a ray's footprint, so that a texture seen from afar
// (many texels under a pixel) reads as its average instead of shimmering from frame to frame.
// Everything here is plain arithmetic on fixed data: the same lookup gives the same bits on
// any thread.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "flypath/core/mesh.h"

namespace flypath {

class MipTexture {
public:
    MipTexture() = default;
    // Level 0 is `texture` itself, which must outlive this; levels 1.. halve each side (to at
    // least 1) with an exact box filter (any size, not only powers of two).
    explicit MipTexture(const Texture& texture);

    bool empty() const { return base_ == nullptr; }
    int width() const { return base_ ? base_->width : 0; }
    int height() const { return base_ ? base_->height : 0; }
    int levels() const { return int(levels_.size()) + (base_ ? 1 : 0); }
    // The whole texture's average (its coarsest level); white when empty.
    glm::vec4 mean() const;

    // The colour at uv (repeat wrapping) over a footprint `texels` level-0 texels wide:
    // bilinear on level 0 up to one texel, trilinear between the two levels around
    // log2(texels) above it. texels <= 1 is exactly Texture::sample.
    glm::vec4 sample(glm::vec2 uv, float texels) const;

    // The texture's average over the parallelogram centred on uv with sides `sideA` and
    // `sideB` (in uv units: what a pixel, or a sample's share of it, covers), as the mean of
    // shares about square, kTapsAcross across and up to kMaxTaps in all, each read trilinearly
    // at its own width: one trilinear lookup is aligned to a grid of 2^l texels, so a footprint
    // beside an edge of that grid would read nothing of the other side (BENCHMARKS.md "Final
    // frames" has the choice of kTapsAcross).
    glm::vec4 sample(glm::vec2 uv, glm::vec2 sideA, glm::vec2 sideB) const;
    static constexpr int kTapsAcross = 3;
    static constexpr int kMaxTaps = 16;

private:
    // Levels are stored as textures are (8-bit, flypath/core/texel.h): a pyramid costs a third
    // of its texture again, not four times that.
    struct Level {
        int width = 0;
        int height = 0;
        std::vector<std::uint8_t> texels;  // width * height * 4
    };
    glm::vec4 bilinear(int level, glm::vec2 uv) const;
    // A level's texels, 4 bytes each (level 0: the texture's own).
    struct Texels {
        const std::uint8_t* rgba = nullptr;
        int width = 0;
        int height = 0;
    };
    // The level below `source`, half its size, box-filtered in linear colour.
    static Level downsample(const Texels& source);
    Texels texels(int level) const;
    // The bilinear lookup of the parallelogram's taps: uv already in [0, 1], in single
    // precision and without a division (Texture::sample wraps any coordinate exactly; a tap
    // is its centre's wrapped coordinate plus less than the footprint).
    static glm::vec4 bilinearWrapped(const Texels& level, glm::vec2 uv);
    // The two levels around log2(texels) (level 0 up to one texel, the top one beyond) and
    // the weight of the coarser one.
    struct Lod {
        int lower = 0;
        float t = 0.0f;
    };
    Lod lodOf(float texels) const;
    glm::vec4 trilinear(const Lod& lod, glm::vec2 uv) const;

    const Texture* base_ = nullptr;
    std::vector<Level> levels_;  // levels 1..
};

}  // namespace flypath
