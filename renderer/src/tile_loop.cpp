#include "tile_loop.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "sample_pattern.h"

namespace flypath {

namespace {

// Writes the depth, id, subject and eye-space normal of a pixel's first sample.
void writeAovs(const View& v, const SurfaceHit& hit, std::size_t pixel, ImageBuffers& out) {
    out.depth[pixel] = hit.hit ? hit.distance : kInfinity;
    out.id[pixel] = hit.id;
    out.subject[pixel] = hit.subject;
    const glm::dvec3 n = hit.hit ? v.eyeFromWorld * hit.normal : glm::dvec3(0.0);
    out.normal[3 * pixel + 0] = float(n.x);
    out.normal[3 * pixel + 1] = float(n.y);
    out.normal[3 * pixel + 2] = float(n.z);
}

// Lane l of the packet at (xs, ys) is pixel (xs + l % 4, ys + l / 4); lanes outside the tile
// stay invalid.
struct PacketLanes {
    alignas(32) int valid[kPacket];
    std::array<std::size_t, kPacket> pixels{};
    int inside = 0;
};
PacketLanes packetLanes(int xs, int ys, const TileRect& tile, int width) {
    PacketLanes lanes;
    for (int lane = 0; lane < kPacket; ++lane) {
        const int x = xs + lane % kPacketWidth, y = ys + lane / kPacketWidth;
        const bool inside = x < tile.x1 && y < tile.y1;
        lanes.valid[lane] = inside ? -1 : 0;
        lanes.pixels[lane] = inside ? std::size_t(y) * width + x : 0;
        lanes.inside += inside ? 1 : 0;
    }
    return lanes;
}

// The AOVs of one tile without shading (one sample a pixel): all its packets are traced first
// and their hits read after, so that the fetches of the hit triangles' attributes, prefetched
// as each packet returns, overlap the tracing of the packets after it.
class AovTile {
public:
    AovTile(const FrameContext& frame, const TilePass& pass, const TileRect& tile)
        : frame_(frame), pass_(pass), tile_(tile) {
        rtcInitIntersectContext(&context_);
        context_.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    }

    std::uint64_t run() {
        std::uint64_t samples = 0;
        for (int ys = tile_.y0; ys < tile_.y1; ys += kPacketHeight) {
            for (int xs = tile_.x0; xs < tile_.x1; xs += kPacketWidth) {
                if (pass_.mask && !pass_.mask->traced(xs, ys)) continue;
                samples += trace(xs, ys);
            }
        }
        prefetchAttributes();
        SurfaceHit hit;
        for (int i = 0; i < count_; ++i) {
            const Traced& t = traced_[std::size_t(i)];
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!t.valid[lane]) continue;
                const int x = t.xs + lane % kPacketWidth, y = t.ys + lane / kPacketWidth;
                frame_.surfaces.surface(frame_.view, t.packet.rh, lane, {false, 0.0, false}, hit);
                writeAovs(frame_.view, hit, std::size_t(y) * pass_.options.width + x, pass_.out);
            }
        }
        return samples;
    }

private:
    static constexpr int kTilePackets = (kTileWidth / kPacketWidth) * (kTileHeight / kPacketHeight);
    struct Traced {
        RayHitPacket packet;
        alignas(32) int valid[kPacket];
        int xs = 0, ys = 0;
    };

    // Traces the packet at (xs, ys) and prefetches its hit triangles' indices.
    int trace(int xs, int ys) {
        Traced& t = traced_[std::size_t(count_++)];
        t.xs = xs;
        t.ys = ys;
        const glm::vec2 offset = sampleOffset(0);
        float px[kPacket], py[kPacket];
        int samples = 0;
        for (int lane = 0; lane < kPacket; ++lane) {
            const int x = xs + lane % kPacketWidth, y = ys + lane / kPacketWidth;
            const bool inside = x < tile_.x1 && y < tile_.y1;
            t.valid[lane] = inside ? -1 : 0;
            samples += inside ? 1 : 0;
            px[lane] = float(x) + offset.x;
            py[lane] = float(y) + offset.y;
        }
        PacketColours directions{};
        castPrimary(frame_, px, py, t.valid, context_, t.packet, directions);
        const RTCRayHit8& rh = t.packet.rh;
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!t.valid[lane] || rh.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
            const GeometryInfo* info =
                frame_.scene.geometryOf(rh.hit.instID[0][lane], rh.hit.geomID[lane]);
            if (info && !info->mesh->isPointCloud())
                __builtin_prefetch(&info->mesh->triangles[rh.hit.primID[lane]]);
        }
        return samples;
    }

    // The hit triangles' indices are in cache (or on their way): fetch the vertex attributes
    // surface() reads.
    void prefetchAttributes() const {
        for (int i = 0; i < count_; ++i) {
            const Traced& t = traced_[std::size_t(i)];
            const RTCRayHit8& rh = t.packet.rh;
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!t.valid[lane] || rh.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
                const GeometryInfo* info =
                    frame_.scene.geometryOf(rh.hit.instID[0][lane], rh.hit.geomID[lane]);
                if (!info) continue;
                const TriangleMesh& mesh = *info->mesh;
                if (mesh.isPointCloud()) {
                    __builtin_prefetch(&mesh.normals[rh.hit.primID[lane]]);
                    continue;
                }
                const glm::uvec3 tri = mesh.triangles[rh.hit.primID[lane]];
                const std::vector<glm::vec3>& attribute =
                    mesh.normals.empty() ? mesh.positions : mesh.normals;
                for (unsigned vertex : {tri.x, tri.y, tri.z}) {
                    __builtin_prefetch(&attribute[vertex]);
                }
            }
        }
    }

    const FrameContext& frame_;
    const TilePass& pass_;
    const TileRect& tile_;
    RTCIntersectContext context_;
    std::array<Traced, kTilePackets> traced_;
    int count_ = 0;
};

// The pixels of one tile, options.spp samples each, shaded (or, castOnly, depth and ids alone).
class ShadedTile {
public:
    ShadedTile(const FrameContext& frame, const TilePass& pass, const TileRect& tile)
        : frame_(frame),
          pass_(pass),
          tile_(tile),
          castOnly_(pass.options.castOnly),
          spp_(castOnly_ ? 1 : std::max(1, pass.options.spp)),
          // Several samples a pixel on a textured model: each textured surface read once a
          // pixel, over the part its samples cover, unless the textures are supersampled.
          inParts_(!castOnly_ && spp_ > 1 && frame.surfaces.textured() &&
                   !pass.options.supersampleTextures),
          // Each sample filters textures over its share of the pixel, so that their average is
          // the pixel's box filter, as one sample's lookup over the whole pixel is.
          spread_(frame.view.pixelAngle / std::sqrt(double(spp_))),
          shadows_(frame.scene.shadowTarget(), frame.view.shadowBias) {
        rtcInitIntersectContext(&primaryContext_);
        primaryContext_.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    }

    std::uint64_t run() {
        std::uint64_t samples = 0;
        for (int ys = tile_.y0; ys < tile_.y1; ys += kPacketHeight) {
            for (int xs = tile_.x0; xs < tile_.x1; xs += kPacketWidth) {
                if (pass_.mask && !pass_.mask->traced(xs, ys)) continue;
                samples += renderPacket(xs, ys);
            }
        }
        return samples;
    }

private:
    std::uint64_t renderPacket(int xs, int ys) {
        const PacketLanes lanes = packetLanes(xs, ys, tile_, pass_.options.width);
        PacketColours accumulated{};
        if (inParts_) {
            for (TexturedParts& p : parts_) p.count = 0;
        }
        for (int sample = 0; sample < spp_; ++sample)
            traceSample(xs, ys, sample, lanes, accumulated);
        if (!castOnly_) writeColours(lanes, accumulated);
        return std::uint64_t(lanes.inside) * std::uint64_t(spp_);
    }

    void traceSample(int xs, int ys, int sample, const PacketLanes& lanes,
                     PacketColours& accumulated) {
        const glm::vec2 offset = sampleOffset(sample);
        float px[kPacket], py[kPacket];
        for (int lane = 0; lane < kPacket; ++lane) {
            px[lane] = float(xs + lane % kPacketWidth) + offset.x;
            py[lane] = float(ys + lane / kPacketWidth) + offset.y;
        }
        RayHitPacket packet;
        PacketColours directions{};
        castPrimary(frame_, px, py, lanes.valid, primaryContext_, packet, directions);
        if (castOnly_) {
            writeCast(packet.rh, lanes);
            return;
        }
        const bool gains = pass_.untextured || inParts_;
        frame_.surfaces.surfaces(frame_.view, packet.rh, lanes.valid, {true, spread_, gains},
                                 hits_);
        if (sample == 0) {
            for (int lane = 0; lane < kPacket; ++lane) {
                if (lanes.valid[lane])
                    writeAovs(frame_.view, hits_[lane], lanes.pixels[lane], pass_.out);
            }
        }
        PacketColours colours{};
        PacketColours gain;  // written for the valid lanes, when asked for
        frame_.environment.shade({hits_, directions, lanes.valid, frame_.time}, shadows_, colours,
                                 gains ? &gain : nullptr);
        if (inParts_) {
            const float share = float(1.0 / std::sqrt(double(spp_)));
            for (int lane = 0; lane < kPacket; ++lane) {
                const SurfaceHit& h = hits_[lane];
                if (!lanes.valid[lane] || !h.hit || !h.texture) continue;
                colours[lane] =
                    parts_[lane].add(h, offset, gain[lane], colours[lane], share, nullptr);
            }
        }
        if (pass_.untextured) writeUntextured(packet.rh, lanes, gain, colours);
        for (int lane = 0; lane < kPacket; ++lane) accumulated[lane] += colours[lane];
    }

    // Depth and ids alone (castOnly).
    void writeCast(const RTCRayHit8& rh, const PacketLanes& lanes) {
        ImageBuffers& out = pass_.out;
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!lanes.valid[lane]) continue;
            const std::size_t pixel = lanes.pixels[lane];
            const unsigned geomId = rh.hit.geomID[lane];
            const GeometryInfo* info =
                geomId == RTC_INVALID_GEOMETRY_ID
                    ? nullptr
                    : frame_.scene.geometryOf(rh.hit.instID[0][lane], geomId);
            out.depth[pixel] = info ? rh.ray.tfar[lane] : kInfinity;
            out.id[pixel] = info ? info->id : kIdNothing;
            out.subject[pixel] = info && info->id == kIdSubject
                                     ? std::uint8_t(info->mesh->subject + 1)
                                     : std::uint8_t(0);
        }
    }

    // One sample a pixel: applies the textures left in the hits (over the whole pixel), and
    // writes the colour with their averages instead and the surface tags.
    void writeUntextured(const RTCRayHit8& rh, const PacketLanes& lanes, const PacketColours& gain,
                         PacketColours& colours) {
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!lanes.valid[lane]) continue;
            const SurfaceHit& h = hits_[lane];
            glm::dvec3 flat = colours[lane];
            if (h.hit && h.texture) {
                const glm::dvec3 weight = h.albedo * gain[lane];
                const glm::dvec3 rest = colours[lane] - weight;
                colours[lane] = rest + weight * glm::dvec3(h.texture->sample(h.uv, h.uvX, h.uvY));
                flat = rest + weight * glm::dvec3(h.texture->mean());
            }
            const std::size_t pixel = lanes.pixels[lane];
            pass_.tags[pixel] = h.hit ? surfaceTag(rh.hit.geomID[lane], rh.hit.instID[0][lane],
                                                   h.texture != nullptr)
                                      : std::uint8_t(0);
            const Srgb8 shown = displayToSrgb8(frame_.toneMapping, glm::vec3(flat));
            std::copy(shown.c, shown.c + 3, &pass_.untextured[3 * pixel]);
        }
    }

    void writeColours(const PacketLanes& lanes, PacketColours& accumulated) {
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!lanes.valid[lane]) continue;
            const std::size_t pixel = lanes.pixels[lane];
            if (inParts_) accumulated[lane] += parts_[lane].resolve(spp_);
            const glm::dvec3 c = accumulated[lane] / double(spp_);
            float* out = &pass_.out.color[4 * pixel];
            out[0] = float(c.r);
            out[1] = float(c.g);
            out[2] = float(c.b);
            out[3] = 1.0f;
        }
    }

    const FrameContext& frame_;
    const TilePass& pass_;
    const TileRect& tile_;
    const bool castOnly_;
    const int spp_;
    const bool inParts_;
    const double spread_;
    RTCIntersectContext primaryContext_;
    ShadowRays shadows_;
    PacketHits hits_;  // reused by every packet (surface() sets what it reads)
    std::array<TexturedParts, kPacket> parts_;
};

}  // namespace

void castPrimary(const FrameContext& frame, const float* px, const float* py, const int* valid,
                 RTCIntersectContext& context, RayHitPacket& packet, PacketColours& directions) {
    const View& v = frame.view;
    for (int lane = 0; lane < kPacket; ++lane) {
        const float ex = px[lane] * v.sx - v.ax;
        const float ey = v.ay - py[lane] * v.sy;
        glm::vec3 d = v.right * ex + v.up * ey - v.back;
        d *= 1.0f / std::sqrt(glm::dot(d, d));
        directions[lane] = glm::dvec3(d);
        setRay(packet, lane, v.origin, directions[lane], kInfinity);
    }
    // valid is not const in Embree's signature but is only read.
    rtcIntersect8(const_cast<int*>(valid), frame.scene.scene(), &context, &packet.rh);
}

std::uint64_t renderTile(const FrameContext& frame, const TilePass& pass, const TileRect& tile) {
    if (!pass.options.shade && !pass.options.castOnly) return AovTile(frame, pass, tile).run();
    return ShadedTile(frame, pass, tile).run();
}

}  // namespace flypath
