#include "adaptive_sampling.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fast_math.h"
#include "sample_pattern.h"
#include "surfaces.h"

namespace flypath {

namespace {

// Pixels are compared as the 8-bit sRGB values they are written as (tile_loop.h's Srgb8).
int difference(const Srgb8& a, const Srgb8& b) {
    return std::max({std::abs(int(a.c[0]) - int(b.c[0])), std::abs(int(a.c[1]) - int(b.c[1])),
                     std::abs(int(a.c[2]) - int(b.c[2]))});
}

// An object or depth edge refines a pixel only where its two sides differ by more than this
// many 8-bit steps in a channel: beyond it, more samples would change the pixel by less.
constexpr int kEdgeContrast = 2;
// A pixel whose colour bends by more than kStrongBend times the limit takes all its samples
// whatever its second stage's say: a strong edge near its centre that those few may all miss.
constexpr int kStrongBend = 4;

// Whether a depth edge runs through pixel p between its neighbours a and b (`sideA`/`sideB`: the
// ones that count), in inverse depth, 0 on open water: it is linear across the image on any
// plane, so a plane at a grazing angle is no edge and a step in depth is one (docs/rendering.md
// "Sampling").
inline bool depthEdge(float ip, float ia, float ib, float ratio, bool sideA, bool sideB) {
    const bool finiteA = ia > 0.0f, finiteB = ib > 0.0f;
    const bool bend = std::abs(2.0f * ip - ia - ib) > ratio * ip;
    const bool stepA = sideA & finiteA & (std::abs(ia - ip) > ratio * std::min(ip, ia));
    const bool stepB = sideB & finiteB & (std::abs(ib - ip) > ratio * std::min(ip, ib));
    return (ip > 0.0f) & (finiteA & finiteB ? (sideA | sideB) & bend : stepA | stepB);
}

// Which pixels of the first pass's image take more samples: 1, or 2 where the colour bends so
// far that the pixel takes all of them (kStrongBend), else 0.
class RefinementMarks {
public:
    // `srgb`: the image as 8-bit sRGB; `detail`: the image whose colour must bend through a pixel
    // to refine it (srgb, or on a textured model the first pass's untextured colours: more
    // samples on one textured surface read the same filtered texture); `tags`: the first pass's
    // surface tags on a textured model; `inverseDepth`: 1 / depth, 0 on open water.
    RefinementMarks(const ImageBuffers& image, const AdaptiveSampling& rules,
                    const std::vector<std::uint8_t>& srgb, const std::vector<std::uint8_t>& detail,
                    const std::uint8_t* tags, const std::vector<float>& inverseDepth)
        : image_(image),
          rules_(rules),
          colours_(reinterpret_cast<const Srgb8*>(srgb.data())),
          details_(reinterpret_cast<const Srgb8*>(detail.data())),
          detail_(detail.data()),
          tags_(tags),
          inverseDepth_(inverseDepth.data()),
          w_(image.width),
          h_(image.height) {}

    // The marks of rows [y0, y1).
    void mark(std::vector<std::uint8_t>& marks, int y0, int y1) const;

private:
    // The seafloor's patterns are filtered over each sample's footprint: where they bend, the
    // centre sample already reads the pixel's average.
    int curvatureLimit(std::size_t p) const {
        return 2 *
               (image_.id[p] == kIdSeafloor ? rules_.seafloorContrast : rules_.neighbourContrast);
    }
    std::uint8_t refine(int x, int y) const;
    void rowBends(int y, std::uint16_t* bends) const;
    void rowCandidates(int y, std::uint8_t* candidates) const;

    const ImageBuffers& image_;
    const AdaptiveSampling& rules_;
    const Srgb8* colours_;
    const Srgb8* details_;
    const std::uint8_t* detail_;
    const std::uint8_t* tags_;
    const float* inverseDepth_;
    int w_, h_;
};

// The whole test for pixel (x, y), its neighbours clamped at the image's border.
std::uint8_t RefinementMarks::refine(int x, int y) const {
    const int w = w_;
    const std::size_t row = std::size_t(y) * w;
    const std::size_t up = std::size_t(std::max(y - 1, 0)) * w;
    const std::size_t down = std::size_t(std::min(y + 1, h_ - 1)) * w;
    const std::size_t left = std::size_t(std::max(x - 1, 0));
    const std::size_t right = std::size_t(std::min(x + 1, w - 1));
    const std::size_t p = row + x;
    // The neighbours in opposite pairs (a, b): left/right, up/down and the two diagonals.
    const std::size_t as[4] = {row + left, up + x, up + left, down + left};
    const std::size_t bs[4] = {row + right, down + x, down + right, up + right};
    const Srgb8& cp = colours_[p];
    // Colour that does not change linearly through the pixel (an edge, a thin line, detail); a
    // smooth gradient is sampled well by its centre. Beside another surface of the model
    // (another mesh or material), the textures' own colours count too.
    bool otherSurface = false;
    if (tags_) {
        for (int k = 0; k < 4; ++k) {
            otherSurface |= ((tags_[as[k]] ^ tags_[p]) & kSurfaceBits) != 0;
            otherSurface |= ((tags_[bs[k]] ^ tags_[p]) & kSurfaceBits) != 0;
        }
    }
    const Srgb8* bent = otherSurface ? colours_ : details_;
    const int limit = curvatureLimit(p);
    int bend = 0;
    for (int k = 0; k < 4; ++k) {
        const Srgb8 &cq = bent[p], &ca = bent[as[k]], &cb = bent[bs[k]];
        for (int c = 0; c < 3; ++c) {
            bend = std::max(bend, std::abs(2 * int(cq.c[c]) - int(ca.c[c]) - int(cb.c[c])));
        }
    }
    if (bend > limit) return bend > kStrongBend * limit ? 2 : 1;
    const float ip = inverseDepth_[p];
    const std::uint8_t idp = image_.id[p];
    for (int k = 0; k < 4; ++k) {
        const std::size_t a = as[k], b = bs[k];
        // Edges of objects and in depth count only where the two sides differ in colour: far
        // away, fog makes them the water's colour.
        const bool contrastA = difference(cp, colours_[a]) > kEdgeContrast;
        const bool contrastB = difference(cp, colours_[b]) > kEdgeContrast;
        if (!contrastA && !contrastB) continue;
        if ((contrastA && image_.id[a] != idp) || (contrastB && image_.id[b] != idp)) return 1;
        if (depthEdge(ip, inverseDepth_[a], inverseDepth_[b], rules_.depthRatio, contrastA,
                      contrastB)) {
            return 1;
        }
    }
    return 0;
}

// |2 c - a - b| at most over the four pairs of neighbours, a channel, for the inside of row y.
__attribute__((always_inline)) inline void RefinementMarks::rowBends(int y,
                                                                     std::uint16_t* bends) const {
    const int w = w_;
    const std::uint8_t* c = &detail_[std::size_t(y) * w * 3];
    const std::uint8_t* cu = c - std::size_t(3) * w;
    const std::uint8_t* cd = c + std::size_t(3) * w;
    for (int j = 3; j < 3 * (w - 1); ++j) {
        const int twice = 2 * int(c[j]);
        const int horizontal = std::abs(twice - int(c[j - 3]) - int(c[j + 3]));
        const int vertical = std::abs(twice - int(cu[j]) - int(cd[j]));
        const int diagonal = std::abs(twice - int(cu[j - 3]) - int(cd[j + 3]));
        const int antidiagonal = std::abs(twice - int(cd[j - 3]) - int(cu[j + 3]));
        bends[std::size_t(j)] = std::uint16_t(
            std::max(std::max(horizontal, vertical), std::max(diagonal, antidiagonal)));
    }
}

// Whether a pixel inside row y might be at an object, depth or surface edge whatever the
// colours: a superset of the pixels refine() marks for those.
__attribute__((always_inline)) inline void RefinementMarks::rowCandidates(
    int y, std::uint8_t* candidates) const {
    const int w = w_;
    const float ratio = rules_.depthRatio;
    const std::uint8_t* id = &image_.id[std::size_t(y) * w];
    const std::uint8_t* idu = id - w;
    const std::uint8_t* idd = id + w;
    const float* d = &inverseDepth_[std::size_t(y) * w];
    const float* du = d - w;
    const float* dd = d + w;
    for (int x = 1; x < w - 1; ++x) {
        const std::uint8_t i = id[x];
        const bool objects = (id[x - 1] != i) | (id[x + 1] != i) | (idu[x] != i) | (idd[x] != i) |
                             (idu[x - 1] != i) | (idd[x + 1] != i) | (idd[x - 1] != i) |
                             (idu[x + 1] != i);
        const float ip = d[x];
        const bool depths = depthEdge(ip, d[x - 1], d[x + 1], ratio, true, true) |
                            depthEdge(ip, du[x], dd[x], ratio, true, true) |
                            depthEdge(ip, du[x - 1], dd[x + 1], ratio, true, true) |
                            depthEdge(ip, dd[x - 1], du[x + 1], ratio, true, true);
        bool surfaces = false;
        if (tags_) {
            const std::uint8_t* t = &tags_[std::size_t(y) * w + x];
            const std::ptrdiff_t row = w;
            const std::ptrdiff_t around[8] = {-1,       1,        -row,    row,
                                              -row - 1, -row + 1, row - 1, row + 1};
            const std::uint8_t tp = t[0] & kSurfaceBits;
            for (const std::ptrdiff_t o : around) surfaces |= (t[o] & kSurfaceBits) != tp;
        }
        candidates[std::size_t(x)] = objects | depths | surfaces;
    }
}

// Inside the border, two passes over a row that the compiler can vectorize find the pixels
// whose colour bends (refined) and those that might be at an edge; only the latter take the
// whole test.
FLYPATH_SIMD_CLONES void RefinementMarks::mark(std::vector<std::uint8_t>& marks, int y0,
                                               int y1) const {
    const int w = w_;
    std::vector<std::uint16_t> bends(std::size_t(3) * w);
    std::vector<std::uint8_t> candidates(w);
    for (int y = y0; y < y1; ++y) {
        std::uint8_t* mark = &marks[std::size_t(y) * w];
        if (y == 0 || y == h_ - 1 || w < 3) {
            for (int x = 0; x < w; ++x) mark[x] = refine(x, y);
            continue;
        }
        rowBends(y, bends.data());
        rowCandidates(y, candidates.data());
        mark[0] = refine(0, y);
        mark[w - 1] = refine(w - 1, y);
        for (int x = 1; x < w - 1; ++x) {
            const std::size_t j = std::size_t(3) * x;
            const int bend = std::max(std::max(bends[j], bends[j + 1]), bends[j + 2]);
            if (bend > curvatureLimit(std::size_t(y) * w + x)) {
                mark[x] = bend > kStrongBend * curvatureLimit(std::size_t(y) * w + x) ? 2 : 1;
            } else {
                mark[x] = candidates[std::size_t(x)] ? refine(x, y) : std::uint8_t(0);
            }
        }
    }
}

bool anyMarked(const std::vector<std::uint8_t>& marks, const TileRect& tile, int width) {
    bool any = false;
    for (int y = tile.y0; y < tile.y1 && !any; ++y) {
        const std::uint8_t* row = &marks[std::size_t(y) * width];
        for (int x = tile.x0; x < tile.x1; ++x) any |= row[x] != 0;
    }
    return any;
}

// More samples in the marked pixels of one tile: a second stage for all of them, the rest up to
// options.spp where the second stage's samples disagree or the mark is 2.
class RefinedTile {
public:
    RefinedTile(const FrameContext& frame, const RenderOptions& options,
                const std::vector<std::uint8_t>& marks, const std::uint8_t* tags, ImageBuffers& out,
                const TileRect& tile)
        : frame_(frame),
          options_(options),
          rules_(options.adaptive),
          marks_(marks),
          tags_(tags),
          out_(out),
          tile_(tile),
          shadows_(frame.scene.shadowTarget(), frame.view.shadowBias) {
        rtcInitIntersectContext(&primaryContext_);
        primaryContext_.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    }

    // Returns the rays traced.
    std::uint64_t run() {
        collect();
        if (marked_ == 0) return 0;
        const int spp = std::max(1, options_.spp);
        // Second stage: a few samples in every marked pixel (the centres to trace again first).
        const int second = std::clamp(rules_.secondStageSamples, 1, spp);
        if (retraced_ > 0) trace(retraced_, 0, 1, second);
        for (int i = 0; i < marked_; ++i) list_[std::size_t(i)] = i;
        if (second > 1) trace(marked_, 1, second, second);
        // Third stage: the rest, where those samples disagree (an edge or detail in the pixel).
        if (spp > second) {
            const int listed = listDisagreeing();
            if (listed > 0) trace(listed, second, spp, spp);
        }
        write();
        return traced_;
    }

private:
    static constexpr int kTilePixels = kTileWidth * kTileHeight;
    struct PixelSamples {
        std::size_t pixel = 0;
        int x = 0, y = 0;
        glm::dvec3 sum{0.0};
        Srgb8 low{{255, 255, 255}}, high{};  // the range of the samples so far, as 8-bit sRGB
        unsigned ids = 0;                    // bit i: a sample saw object id i
        int count = 0;
        TexturedParts textured;
    };

    // The marked pixels, their first sample from the first pass. A pixel whose centre read a
    // texture (tags) has its centre traced again instead (listed first): the first pass read
    // the texture over the whole pixel, of which the surface may cover a part.
    void collect() {
        for (int y = tile_.y0; y < tile_.y1; ++y) {
            for (int x = tile_.x0; x < tile_.x1; ++x) {
                const std::size_t p = std::size_t(y) * options_.width + x;
                if (!marks_[p]) continue;
                PixelSamples& s = pixels_[std::size_t(marked_)];
                s.pixel = p;
                s.x = x;
                s.y = y;
                if (tags_ && (tags_[p] & kTexturedBit)) {
                    list_[std::size_t(retraced_++)] = marked_++;
                    continue;
                }
                ++marked_;
                const float* c = &out_.color[4 * p];
                s.sum = glm::dvec3(c[0], c[1], c[2]);
                s.low = s.high = displayToSrgb8(frame_.toneMapping, {c[0], c[1], c[2]});
                s.ids = 1u << (out_.id[p] & 31u);
                s.count = 1;
            }
        }
    }

    // Lists the pixels whose samples disagree (or are marked 2); returns how many.
    int listDisagreeing() {
        int listed = 0;
        for (int i = 0; i < marked_; ++i) {
            const PixelSamples& s = pixels_[std::size_t(i)];
            const bool mixed = (s.ids & (s.ids - 1)) != 0;
            const int spread = difference(s.high, s.low);
            const int limit =
                (s.ids & (1u << kIdSubject)) ? rules_.subjectSpread : rules_.sampleSpread;
            if ((mixed && spread > rules_.mixedSpread) || spread > limit || marks_[s.pixel] > 1) {
                list_[std::size_t(listed++)] = i;
            }
        }
        return listed;
    }

    // Samples [first, last) of the first `listed` pixels of list_, eight (pixel, sample) pairs a
    // packet in pixel order then sample order, so that every pixel's sum adds its samples in
    // the same order; textures filtered as for a pixel of `ofSamples` samples.
    void trace(int listed, int first, int last, int ofSamples) {
        const int perPixel = last - first;
        const long items = long(listed) * perPixel;
        const double spread = frame_.view.pixelAngle / std::sqrt(double(ofSamples));
        const float share = float(1.0 / std::sqrt(double(ofSamples)));
        for (long begin = 0; begin < items; begin += kPacket) {
            float px[kPacket], py[kPacket];
            glm::vec2 offsets[kPacket];
            alignas(32) int valid[kPacket];
            int owner[kPacket];
            for (int lane = 0; lane < kPacket; ++lane) {
                const long item = begin + lane;
                valid[lane] = item < items ? -1 : 0;
                // Unused lanes repeat the last item's ray, so the packet stays coherent.
                const long used = std::min(item, items - 1);
                owner[lane] = list_[std::size_t(used / perPixel)];
                const PixelSamples& s = pixels_[std::size_t(owner[lane])];
                offsets[lane] = sampleOffset(first + int(used % perPixel));
                px[lane] = float(s.x) + offsets[lane].x;
                py[lane] = float(s.y) + offsets[lane].y;
            }
            RayHitPacket packet;
            PacketColours directions{};
            castPrimary(frame_, px, py, valid, primaryContext_, packet, directions);
            frame_.surfaces.surfaces(frame_.view, packet.rh, valid, {true, spread, true}, hits_);
            PacketColours colours{}, gains{};
            frame_.environment.shade({hits_, directions, valid, frame_.time}, shadows_, colours,
                                     &gains);
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!valid[lane]) continue;
                addSample(pixels_[std::size_t(owner[lane])], hits_[lane], offsets[lane],
                          gains[lane], colours[lane], share);
            }
        }
    }

    void addSample(PixelSamples& s, const SurfaceHit& h, glm::vec2 offset, const glm::dvec3& gain,
                   const glm::dvec3& colour, float share) {
        glm::dvec3 judged = colour;
        if (h.hit && h.texture) {
            s.sum += s.textured.add(h, offset, gain, colour, share, &judged);
        } else {
            s.sum += colour;
        }
        const Srgb8 c = displayToSrgb8(frame_.toneMapping, glm::vec3(judged));
        for (int k = 0; k < 3; ++k) {
            s.low.c[k] = std::min(s.low.c[k], c.c[k]);
            s.high.c[k] = std::max(s.high.c[k], c.c[k]);
        }
        s.ids |= 1u << (h.id & 31u);
        ++s.count;
        ++traced_;
    }

    void write() {
        for (int i = 0; i < marked_; ++i) {
            PixelSamples& s = pixels_[std::size_t(i)];
            s.sum += s.textured.resolve(s.count);
            const glm::dvec3 c = s.sum / double(s.count);
            out_.color[4 * s.pixel + 0] = float(c.r);
            out_.color[4 * s.pixel + 1] = float(c.g);
            out_.color[4 * s.pixel + 2] = float(c.b);
        }
    }

    const FrameContext& frame_;
    const RenderOptions& options_;
    const AdaptiveSampling& rules_;
    const std::vector<std::uint8_t>& marks_;
    const std::uint8_t* tags_;
    ImageBuffers& out_;
    const TileRect& tile_;
    RTCIntersectContext primaryContext_;
    ShadowRays shadows_;
    std::array<PixelSamples, kTilePixels> pixels_;
    std::array<int, kTilePixels> list_{};
    int marked_ = 0, retraced_ = 0;
    std::uint64_t traced_ = 0;
    PacketHits hits_;  // reused by every packet (surface() sets what it reads)
};

// The first pass's image as the 8-bit sRGB it will be written as and its inverse depths, rows
// [y0, y1).
void convertRows(const ImageBuffers& out, ToneMapping mapping, int y0, int y1,
                 std::vector<std::uint8_t>& srgb, std::vector<float>& inverseDepth) {
    if (mapping == ToneMapping::None) {
        toRgb8Rows(out, y0, y1, &srgb[std::size_t(y0) * out.width * 3]);
    } else {
        for (std::size_t p = std::size_t(y0) * out.width; p < std::size_t(y1) * out.width; ++p) {
            const float* c = &out.color[4 * p];
            const Srgb8 shown = displayToSrgb8(mapping, {c[0], c[1], c[2]});
            std::copy(shown.c, shown.c + 3, &srgb[3 * p]);
        }
    }
    for (std::size_t p = std::size_t(y0) * out.width; p < std::size_t(y1) * out.width; ++p) {
        inverseDepth[p] = 1.0f / out.depth[p];  // 0 on open water
    }
}

void adaptivePass(const FrameContext& frame, const RenderOptions& options, ImageBuffers& out,
                  RenderStats& stats) {
    // Scratch kept from frame to frame on each calling thread (a video renders hundreds of
    // frames of one size); every byte of it is written before it is read. The pass runs
    // isolated (renderAdaptive), so that this thread, while it waits for the pool, never takes
    // up another render's task that would use them too.
    thread_local std::vector<std::uint8_t> marks, srgb, untextured, tagsScratch;
    thread_local std::vector<float> inverseDepth;
    const std::size_t pixels = out.pixelCount();
    marks.resize(pixels);
    srgb.resize(pixels * 3);
    inverseDepth.resize(pixels);
    // On a textured model, the first pass also finds the image's detail without the textures'
    // own (RefinementMarks).
    const bool textured = frame.surfaces.textured();
    if (textured) {
        untextured.resize(pixels * 3);
        tagsScratch.resize(pixels);
    }
    RenderOptions first = options;
    first.spp = 1;
    const TilePass pass{first, out, nullptr, textured ? untextured.data() : nullptr,
                        textured ? tagsScratch.data() : nullptr};
    stats.samples +=
        forEachTile(options.width, options.height, options.parallel,
                    [&](const TileRect& tile) { return renderTile(frame, pass, tile); });
    // References: the lambdas below run on other threads, whose own thread_local copies these
    // are not.
    std::vector<std::uint8_t>& marksRef = marks;
    std::vector<std::uint8_t>& srgbRef = srgb;
    std::vector<float>& inverseDepthRef = inverseDepth;
    const RefinementMarks refinement(out, options.adaptive, srgb, textured ? untextured : srgb,
                                     pass.tags, inverseDepth);
    const auto markRows = [&](int y0, int y1) {
        convertRows(out, frame.toneMapping, y0, y1, srgbRef, inverseDepthRef);
    };
    const auto refineRows = [&](int y0, int y1) { refinement.mark(marksRef, y0, y1); };
    if (options.parallel) {
        const tbb::blocked_range<int> rows(0, options.height);
        tbb::parallel_for(rows,
                          [&](const tbb::blocked_range<int>& r) { markRows(r.begin(), r.end()); });
        tbb::parallel_for(
            rows, [&](const tbb::blocked_range<int>& r) { refineRows(r.begin(), r.end()); });
    } else {
        markRows(0, options.height);
        refineRows(0, options.height);
    }
    for (std::uint8_t m : marks) stats.refinedPixels += m != 0 ? 1 : 0;
    stats.samples +=
        forEachTile(options.width, options.height, options.parallel,
                    [&](const TileRect& tile) -> std::uint64_t {
                        if (!anyMarked(marksRef, tile, options.width)) return 0;
                        return RefinedTile(frame, options, marksRef, pass.tags, out, tile).run();
                    });
}

}  // namespace

void renderAdaptive(const FrameContext& frame, const RenderOptions& options, ImageBuffers& out,
                    RenderStats& stats) {
    if (options.parallel) {
        tbb::this_task_arena::isolate([&] { adaptivePass(frame, options, out, stats); });
    } else {
        adaptivePass(frame, options, out, stats);
    }
}

}  // namespace flypath
