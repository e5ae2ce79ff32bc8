#include "texture_filter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "flypath/core/texel.h"
#include "flypath/core/texture_wrap.h"

namespace flypath {

namespace {

// One axis of a box downsampling from `from` to `to` texels: destination texel i averages the
// source interval [i * from / to, (i + 1) * from / to), partial texels weighted by coverage.
struct Tap {
    int index;
    float weight;
};
std::vector<std::vector<Tap>> boxTaps(int from, int to) {
    std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(to));
    const double ratio = double(from) / double(to);
    for (int i = 0; i < to; ++i) {
        const double a = i * ratio, b = (i + 1) * ratio;
        for (int s = int(std::floor(a)); s < int(std::ceil(b)) && s < from; ++s) {
            const double overlap = std::min(b, s + 1.0) - std::max(a, double(s));
            if (overlap > 0.0) taps[std::size_t(i)].push_back({s, float(overlap / ratio)});
        }
    }
    return taps;
}

}  // namespace

MipTexture::Level MipTexture::downsample(const Texels& source) {
    const int width = source.width, height = source.height;
    const int w = std::max(1, width / 2), h = std::max(1, height / 2);
    const auto tapsX = boxTaps(width, w), tapsY = boxTaps(height, h);
    Level level;
    level.width = w;
    level.height = h;
    level.texels.resize(std::size_t(w) * std::size_t(h) * 4);
    // Separable, each destination row on its own (in parallel): the source rows under it
    // filtered across, then summed down, in the order of a whole rows-then-columns pass.
    tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& rows) {
        std::vector<glm::vec4> row(static_cast<std::size_t>(w));
        for (int y = rows.begin(); y != rows.end(); ++y) {
            std::fill(row.begin(), row.end(), glm::vec4(0.0f));
            for (const Tap& down : tapsY[std::size_t(y)]) {
                const std::uint8_t* line =
                    source.rgba + std::size_t(down.index) * std::size_t(width) * 4;
                for (int x = 0; x < w; ++x) {
                    glm::vec4 across(0.0f);
                    for (const Tap& t : tapsX[std::size_t(x)]) {
                        across += t.weight * decodeTexel(line + std::size_t(t.index) * 4);
                    }
                    row[std::size_t(x)] += down.weight * across;
                }
            }
            std::uint8_t* out = level.texels.data() + std::size_t(y) * std::size_t(w) * 4;
            for (int x = 0; x < w; ++x) encodeTexel(row[std::size_t(x)], out + std::size_t(x) * 4);
        }
    });
    return level;
}

MipTexture::MipTexture(const Texture& texture) {
    if (texture.width <= 0 || texture.height <= 0 ||
        texture.rgba.size() < std::size_t(texture.width) * std::size_t(texture.height) * 4) {
        return;
    }
    base_ = &texture;
    for (Texels level = texels(0); level.width > 1 || level.height > 1;
         level = texels(levels() - 1)) {
        levels_.push_back(downsample(level));
    }
}

glm::vec4 MipTexture::bilinear(int level, glm::vec2 uv) const {
    if (level == 0) return base_->sample(uv);
    const Level& l = levels_[std::size_t(level - 1)];
    // Texel centres at (i + 0.5) / size, as Texture::sample.
    const double x = wrapUnit(uv.x) * l.width - 0.5;
    const double y = wrapUnit(uv.y) * l.height - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const float fx = float(x - x0), fy = float(y - y0);
    const int left = wrapIndex((long long)x0, l.width),
              right = wrapIndex((long long)x0 + 1, l.width);
    const int top = wrapIndex((long long)y0, l.height);
    const int bottom = wrapIndex((long long)y0 + 1, l.height);
    auto texel = [&](int column, int row) {
        return decodeTexel(
            &l.texels[(std::size_t(row) * std::size_t(l.width) + std::size_t(column)) * 4]);
    };
    const glm::vec4 upper = glm::mix(texel(left, top), texel(right, top), fx);
    const glm::vec4 lower = glm::mix(texel(left, bottom), texel(right, bottom), fx);
    return glm::mix(upper, lower, fy);
}

glm::vec4 MipTexture::mean() const {
    if (!base_) return glm::vec4(1.0f);
    if (levels_.empty()) return base_->sample({0.5f, 0.5f});  // a 1 x 1 texture
    return decodeTexel(levels_.back().texels.data());
}

MipTexture::Texels MipTexture::texels(int level) const {
    if (level == 0) return {base_->rgba.data(), base_->width, base_->height};
    const Level& l = levels_[std::size_t(level - 1)];
    return {l.texels.data(), l.width, l.height};
}

// Always inlined into the parallelogram's loop: as a call it returns its vec4 through memory,
// on the textured frame's hottest path.
__attribute__((always_inline)) inline glm::vec4 MipTexture::bilinearWrapped(const Texels& level,
                                                                            glm::vec2 uv) {
    // Texel centres at (i + 0.5) / size, as Texture::sample; uv in [0, 1] puts x in
    // [-0.5, width - 0.5], so the left texel is -1 (the last, wrapped) to width - 1.
    const float x = uv.x * float(level.width) - 0.5f, y = uv.y * float(level.height) - 0.5f;
    const float x0 = std::floor(x), y0 = std::floor(y);
    const float fx = x - x0, fy = y - y0;
    const int w = level.width, h = level.height;
    int left = int(x0), top = int(y0);
    int right = left + 1, bottom = top + 1;
    left = left < 0 ? w - 1 : std::min(left, w - 1);
    right = right >= w ? right - w : right;
    top = top < 0 ? h - 1 : std::min(top, h - 1);
    bottom = bottom >= h ? bottom - h : bottom;
    const auto texel = [&](int column, int row) {
        return decodeTexel(level.rgba +
                           (std::size_t(row) * std::size_t(w) + std::size_t(column)) * 4);
    };
    const glm::vec4 upper = glm::mix(texel(left, top), texel(right, top), fx);
    const glm::vec4 lower = glm::mix(texel(left, bottom), texel(right, bottom), fx);
    return glm::mix(upper, lower, fy);
}

MipTexture::Lod MipTexture::lodOf(float texels) const {
    const int top = levels() - 1;
    if (!(texels > 1.0f)) return {};  // also NaN: level 0
    const float lod = std::min(std::log2(texels), float(top));
    const int lower = std::min(int(lod), top);
    return {lower, lower < top ? lod - float(lower) : 0.0f};
}

glm::vec4 MipTexture::trilinear(const Lod& lod, glm::vec2 uv) const {
    const glm::vec4 finer = bilinear(lod.lower, uv);
    return lod.t > 0.0f ? glm::mix(finer, bilinear(lod.lower + 1, uv), lod.t) : finer;
}

glm::vec4 MipTexture::sample(glm::vec2 uv, float texels) const {
    if (!base_) return glm::vec4(1.0f);
    return trilinear(lodOf(texels), uv);
}

glm::vec4 MipTexture::sample(glm::vec2 uv, glm::vec2 sideA, glm::vec2 sideB) const {
    if (!base_) return glm::vec4(1.0f);
    const glm::vec2 size{float(width()), float(height())};
    const glm::vec2 a = sideA * size, b = sideB * size;  // in texels
    const float lengthA = std::sqrt(glm::dot(a, a)), lengthB = std::sqrt(glm::dot(b, b));
    // NaN or infinite sides: the one lookup of their sum (Texture::sample for NaN, the coarsest
    // level for infinity).
    if (!std::isfinite(lengthA) || !std::isfinite(lengthB)) return sample(uv, lengthA + lengthB);
    if (!(std::max(lengthA, lengthB) > 1.0f)) return base_->sample(uv);
    // kTapsAcross taps across the shorter side, as many along the longer one as keep the
    // shares about square (up to kMaxTaps).
    const float shortest = std::max(std::min(lengthA, lengthB), 1e-6f);
    const auto taps = [&](float length) {
        return int(std::clamp(std::ceil(float(kTapsAcross) * length / shortest - 0.25f), 1.0f,
                              float(kMaxTaps)));
    };
    const int tapsA = taps(lengthA), tapsB = taps(lengthB);
    // A share's width: the square root of its area, but never below its longer side (a
    // parallelogram flattened to a line still covers its length, and beyond kMaxTaps a share
    // along the longer side is longer than it is wide: its taps must not alias).
    const float area = std::abs(a.x * b.y - a.y * b.x) / float(tapsA * tapsB);
    const float share =
        std::max(std::sqrt(area), std::max(lengthA / float(tapsA), lengthB / float(tapsB)));
    const glm::vec2 stepA = sideA / float(tapsA), stepB = sideB / float(tapsB);
    // Every share has the same width: one level of detail for all taps.
    const Lod lod = lodOf(share);
    const Texels finer = texels(lod.lower);
    const Texels coarser = lod.t > 0.0f ? texels(lod.lower + 1) : finer;
    const glm::vec2 centre(float(wrapUnit(uv.x)), float(wrapUnit(uv.y)));
    glm::vec4 sum(0.0f);
    for (int j = 0; j < tapsB; ++j) {
        for (int i = 0; i < tapsA; ++i) {
            glm::vec2 tap = centre + (float(i) + 0.5f - 0.5f * float(tapsA)) * stepA +
                            (float(j) + 0.5f - 0.5f * float(tapsB)) * stepB;
            tap -= glm::floor(tap);
            const glm::vec4 near = bilinearWrapped(finer, tap);
            sum += lod.t > 0.0f ? glm::mix(near, bilinearWrapped(coarser, tap), lod.t) : near;
        }
    }
    return sum / float(tapsA * tapsB);
}

}  // namespace flypath
