#pragma once
// What a packet's rays hit: position, normal and material, with textures and the ground's
// patterns filtered over each ray's footprint; and a pixel's samples on textured surfaces,
// which read each texture once over the part of the pixel they cover.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <utility>
#include <vector>

#include "embree_scene.h"
#include "environment.h"
#include "flypath/core/mesh.h"
#include "surface_hit.h"
#include "texture_filter.h"
#include "view.h"

namespace flypath {

// The albedo of a subject mesh without colours or a material.
constexpr double kBareSubjectAlbedo = 0.8;

// On a textured model, the first pass tags each pixel with the surface its centre saw (0: none;
// kSurfaceBits: the geometry, wrapped, so that two neighbours on different meshes or materials
// almost always differ) and whether that surface's texture was read there (kTexturedBit).
constexpr std::uint8_t kSurfaceBits = 0x7f;
constexpr std::uint8_t kTexturedBit = 0x80;
inline std::uint8_t surfaceTag(unsigned geomId, unsigned instId, bool textured) {
    const unsigned surface = 1u + (geomId + 37u * instId) % 127u;
    return std::uint8_t(surface | (textured ? kTexturedBit : 0u));
}

// The sides of a primary ray's footprint on a surface's plane (unit normal `n`), at `distance`
// along `d`: where the rays through the image points `spread` (a pixel's, or a sample's share
// of it) to the right and below meet the plane. A primary direction's derivative along the
// image is right (or up) times the pixel step / |D|, with 1 / |D| = -d.back.
inline std::pair<glm::dvec3, glm::dvec3> footprintSides(const View& v, double spread,
                                                        const glm::dvec3& d, const glm::dvec3& n,
                                                        double distance) {
    const double step = spread * -glm::dot(d, glm::dvec3(v.back));
    double nd = glm::dot(n, d);
    nd = nd < 0.0 ? std::min(nd, -1e-3) : std::max(nd, 1e-3);
    const double inverse = distance / nd;
    const auto onPlane = [&](const glm::dvec3& side) {
        return distance * side - d * (glm::dot(n, side) * inverse);
    };
    return {onPlane(glm::dvec3(v.right) * step), onPlane(glm::dvec3(v.up) * step)};
}

// What to read of a surface beyond its position and normal.
struct SurfaceQuery {
    bool material = false;  // albedo and shading normal
    double spread = 0.0;    // the ray's width in radians, which textures are filtered over
    // Leave a texture unread in the hit (SurfaceHit::texture), with its footprint over the whole
    // pixel, for the pixel to read once for all its samples on that surface. A triangle without
    // a footprint (degenerate, or infinite at a grazing angle) is read at once.
    bool deferTexture = false;
};

class SurfaceReader {
public:
    SurfaceReader(const EmbreeScene& scene, const Environment& environment,
                  const std::vector<Material>& materials, const std::vector<MipTexture>& mips)
        : scene_(scene), environment_(environment), materials_(materials), mips_(mips) {}

    bool textured() const { return !mips_.empty(); }
    // The surface one lane of a traced packet hit. The ground's material is left to surfaces().
    void surface(const View& v, const RTCRayHit8& rh, int lane, const SurfaceQuery& query,
                 SurfaceHit& out) const;
    // The same for every valid lane, the ground's materials for all its lanes at once.
    void surfaces(const View& v, const RTCRayHit8& rh, const int* valid, const SurfaceQuery& query,
                  PacketHits& hits) const;

private:
    // Where on its triangle a ray hit, and its direction.
    struct TrianglePoint {
        unsigned prim = 0;
        float u = 0.0f, v = 0.0f;
        glm::dvec3 direction{0.0};
    };
    // A subject or solid's albedo at the hit: vertex colour, material and texture (or, with
    // query.deferTexture, the texture left in `s`).
    glm::dvec3 albedo(const View& v, const GeometryInfo& info, const TrianglePoint& at,
                      const SurfaceQuery& query, SurfaceHit& s) const;
    // The same on a point cloud's disc (TriangleMesh::pointRadii): its point's normal, colour
    // and material.
    void pointSurface(const GeometryInfo& info, const TrianglePoint& at, const SurfaceQuery& query,
                      SurfaceHit& s) const;
    void widenFootprints(const int* valid, PacketHits& hits) const;
    void groundMaterials(const View& v, const RTCRayHit8& rh, const int* valid, double spread,
                         PacketHits& hits) const;

    const EmbreeScene& scene_;
    const Environment& environment_;
    const std::vector<Material>& materials_;
    const std::vector<MipTexture>& mips_;
};

// A pixel's samples on one textured surface: its texture is read once, after all of them, over
// the part of the pixel they cover (a box with their centroid and spread), and multiplies what
// they summed of the albedo's gain; so a surface seen in part of a pixel (a silhouette) reads the
// texture where it is seen, and every sample on it the same filtered colour (docs/rendering.md
// "Sampling").
struct TexturedPart {
    const TriangleMesh* mesh;
    const MipTexture* texture;
    glm::vec2 offset;        // the first sample's offset in the pixel, from its top left
    glm::vec2 uv, uvX, uvY;  // its uv, and the uv one pixel to the right / up the image moves
    glm::dvec3 estimate;     // the texture over the whole pixel around that sample
    glm::dvec3 weight;       // the samples' albedo x gain: what the texture's colour multiplies
    glm::dvec2 sum;          // of the samples' offsets
    glm::dvec3 moments;      // of the offsets: xx, xy, yy
    int count;

    // Where the texture at `o` is predicted from the first sample.
    glm::vec2 uvAt(glm::vec2 o) const {
        return uv + (o.x - offset.x) * uvX - (o.y - offset.y) * uvY;
    }
    // The texture's colour over the covered part of a pixel of `samples` samples.
    glm::dvec3 resolve(int samples) const;
};

// A pixel's textured parts so far.
struct TexturedParts {
    static constexpr int kParts = 4;
    int count = 0;
    TexturedPart part[kParts];  // set as they are found

    // Sample `h` at `offset` in the pixel, its texture left unread, with the shading's `gain` and
    // `colour`: returns what goes into the pixel's sum now (what the texture does not multiply)
    // and, with `judged`, the colour as judged with the part's whole-pixel estimate. A surface
    // whose uv does not continue from a part's (a seam) is a part of its own; beyond kParts, a
    // sample reads the texture over its own `share` of the pixel's side at once.
    glm::dvec3 add(const SurfaceHit& h, glm::vec2 offset, const glm::dvec3& gain,
                   const glm::dvec3& colour, float share, glm::dvec3* judged);
    // The colour the parts add to a pixel of `samples` samples.
    glm::dvec3 resolve(int samples) const {
        glm::dvec3 sum(0.0);
        for (int k = 0; k < count; ++k) sum += part[k].resolve(samples);
        return sum;
    }
};

inline glm::dvec3 TexturedPart::resolve(int samples) const {
    const double k = double(count), covered = k / double(samples);
    const glm::dvec2 mean = sum / k;
    // The box with the samples' spread (a box of sides a, b has variances a^2 / 12, b^2 / 12
    // along them) and the area they cover: the whole pixel where they all are on it.
    glm::dvec2 axisA{1.0, 0.0}, axisB{0.0, 1.0};
    double lengthA = 1.0, lengthB = 1.0;
    if (count < samples) {
        const double xx = std::max(0.0, moments.x / k - mean.x * mean.x);
        const double xy = moments.y / k - mean.x * mean.y;
        const double yy = std::max(0.0, moments.z / k - mean.y * mean.y);
        const double half = 0.5 * (xx + yy);
        const double root = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
        const double larger = half + root;
        if (std::abs(xy) > 1e-12) {
            axisA = glm::normalize(glm::dvec2(xy, larger - xx));
        } else if (yy > xx) {
            axisA = {0.0, 1.0};
        }
        axisB = {-axisA.y, axisA.x};
        lengthA = std::clamp(std::sqrt(12.0 * larger), std::sqrt(covered), 1.0);
        lengthB = covered / lengthA;
    }
    const glm::vec2 centre = uvAt(glm::vec2(mean));
    const auto inUv = [&](const glm::dvec2& side) {
        return float(side.x) * uvX - float(side.y) * uvY;
    };
    const glm::dvec4 texel(texture->sample(centre, inUv(lengthA * axisA), inUv(lengthB * axisB)));
    return weight * glm::dvec3(texel);
}

inline glm::dvec3 TexturedParts::add(const SurfaceHit& h, glm::vec2 offset, const glm::dvec3& gain,
                                     const glm::dvec3& colour, float share, glm::dvec3* judged) {
    const glm::dvec3 weight = h.albedo * gain;
    const glm::dvec3 rest = colour - weight;
    // A quarter of the uv a pixel spans, and never below half a texel (a texture seen
    // magnified, or a triangle whose uv are all one point).
    const float reach = std::max(0.25f * std::max(std::max(std::abs(h.uvX.x), std::abs(h.uvX.y)),
                                                  std::max(std::abs(h.uvY.x), std::abs(h.uvY.y))),
                                 0.5f / float(std::max(h.texture->width(), h.texture->height())));
    TexturedPart* found = nullptr;
    for (int i = 0; i < count && !found; ++i) {
        TexturedPart& p = part[i];
        if (p.mesh != h.mesh || p.texture != h.texture) continue;
        const glm::vec2 miss = glm::abs(h.uv - p.uvAt(offset));
        if (std::max(miss.x, miss.y) <= reach) found = &p;
    }
    if (!found && count < kParts) {
        found = &part[count++];
        *found = {h.mesh,
                  h.texture,
                  offset,
                  h.uv,
                  h.uvX,
                  h.uvY,
                  judged ? glm::dvec3(h.texture->sample(h.uv, h.uvX, h.uvY)) : glm::dvec3(1.0),
                  glm::dvec3(0.0),
                  glm::dvec2(0.0),
                  glm::dvec3(0.0),
                  0};
    }
    if (!found) {
        const glm::dvec3 own =
            rest + weight * glm::dvec3(h.texture->sample(h.uv, share * h.uvX, share * h.uvY));
        if (judged) *judged = own;
        return own;
    }
    const glm::dvec2 o(offset);
    found->weight += weight;
    found->sum += o;
    found->moments += glm::dvec3(o.x * o.x, o.x * o.y, o.y * o.y);
    ++found->count;
    if (judged) *judged = rest + weight * found->estimate;
    return rest;
}

}  // namespace flypath
