#pragma once
// The underwater look's seafloor patterns, caustics and sand, each filtered over a pixel's
// footprint on the surface (as the subject's textures are) so that one sample a pixel reads
// their average where many caustic lines, grains or ripples fall under it.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "environment.h"
#include "fast_math.h"
#include "flypath/core/settings.h"

namespace flypath {

class SeafloorPatterns {
public:
    static constexpr int kLanes = 8;

    // The patterns of a scene seed, every length stretched by `scale`.
    SeafloorPatterns(const UnderwaterSettings& water, std::uint64_t seed, double scale);

    // Light of the animated caustics at (x, z) and time t, about 1 on average, over a footprint
    // `footprint` scene units wide (0: a point).
    double caustics(double x, double z, double t, double footprint = 0.0) const;
    // Sand albedo and the shading normal its ripples tilt, at (x, z) on ground of geometric
    // `normal`: the ripples are averaged over the footprint's parallelogram, and the normal is
    // shortened by what the slopes averaged away would have taken from its lighting.
    GroundMaterial sand(double x, double z, const glm::dvec3& normal, const glm::dvec3& stepX = {},
                        const glm::dvec3& stepY = {}, double footprint = 0.0) const;

    // The same for up to kLanes points at once, in single precision: each lane gets what the
    // one-point functions give it (they are these with one lane).
    void sand(const GroundPoint* points, int count, GroundMaterial* out) const;
    void caustics(const double* x, const double* z, double t, const double* footprint, int count,
                  double* out) const;

private:
    // A square, periodic tile of two values a texel, baked once so that shading a sample is a
    // few bilinear reads; its box-filtered mip levels give the average over a footprint.
    struct Tile {
        int size = 0;  // of level 0, a power of two
        // Level l: (size >> l)^2 texels, the first row and column repeated after the last, so
        // that a bilinear lookup's four texels are two 16-byte loads without wrapping.
        std::vector<std::vector<glm::vec2>> padded;
        void build(int tileSize, std::vector<glm::vec2> texels);
        // Eight lanes at a level of detail each: log2 of the footprint in level-0 texels.
        void sample(fastmath::f8 u, fastmath::f8 v, fastmath::f8 lod, fastmath::f8& x,
                    fastmath::f8& y) const;
        void bilinear(fastmath::i8 level, fastmath::f8 u, fastmath::f8 v, fastmath::f8& x,
                      fastmath::f8& y) const;
    };
    void bakeTiles();
    // The sand grains' share of a lane's colour mix.
    fastmath::f8 grainTerm(fastmath::f8 X, fastmath::f8 Z, fastmath::f8 footprint, int count) const;

    UnderwaterSettings water_;
    std::uint64_t seed_;
    double scale_;
    Tile causticTile_;  // Voronoi cell edges, where refracted light gathers: (a, sqrt(a))
    // Large light and dark patches of the sand, and (y) the same half a tile away, which bends
    // the ripples' crests: one lookup gives both.
    Tile sandTile_;
    double rippleCos_ = 1.0, rippleSin_ = 0.0;
};

}  // namespace flypath
