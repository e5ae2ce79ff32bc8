#pragma once
// The procedural surroundings of the subject: seafloor or studio ground, rocks, seaweed and
// bubbles, all generated from the scene seed. Static parts are triangle meshes; seaweed and
// bubbles are re-posed for every time t.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "fast_math.h"
#include "flypath/core/mesh.h"
#include "flypath/core/settings.h"

namespace flypath {

// A regular grid of heights whose triangles are exactly what heightAt interpolates, so the
// clearance test and the rendered ground agree.
struct Heightfield {
    double originX = 0.0;
    double originZ = 0.0;
    double spacing = 1.0;
    int countX = 2;  // vertices along x
    int countZ = 2;
    std::vector<float> heights;  // countX * countZ, x fastest

    double heightAt(double x, double z) const;
    float vertex(int i, int j) const { return heights[std::size_t(j) * countX + i]; }
    TriangleMesh mesh() const;
};

struct SeaweedStrand {
    glm::vec3 root{0.0f};
    float height = 1.0f;
    float radius = 0.05f;
    float phase = 0.0f;
    glm::vec2 swayDirection{1.0f, 0.0f};
    glm::vec2 lean{0.0f};  // constant bend of the tip, in x and z
    glm::vec3 color{0.1f, 0.3f, 0.1f};
};

struct BubbleStream {
    glm::vec3 source{0.0f};
    float columnHeight = 10.0f;
    float radius = 0.06f;
    float phase = 0.0f;
};

class Environment {
public:
    static constexpr int kSeaweedSegments = 6;
    static constexpr int kSeaweedSides = 5;  // of the tube around each strand
    static constexpr int kBubblesPerStream = 12;
    static constexpr int kBubbleSubdivisions = 1;  // of the icosahedron: 80 triangles a bubble

    // `scale` stretches every distance (1 for the built-in scene; models brought with --model
    // are scaled to their size).
    Environment(const SceneSettings& settings, double scale);

    // Called once the subject is placed: rocks and seaweed keep out of its footprint.
    void populate(const Bounds& subject);

    bool underwater() const { return underwater_; }
    double scale() const { return scale_; }
    const Heightfield& ground() const { return ground_; }
    const TriangleMesh& rocks() const { return rocks_; }
    const std::vector<SeaweedStrand>& seaweed() const { return seaweed_; }
    const std::vector<BubbleStream>& bubbleStreams() const { return bubbles_; }

    // Curve vertices (x, y, z, radius), kSeaweedSegments + 1 per strand, posed at time t.
    void seaweedVertices(double t, std::vector<glm::vec4>& out) const;
    // Bubble spheres (x, y, z, radius) at time t.
    void bubbleSpheres(double t, std::vector<glm::vec4>& out) const;
    // The same, as triangle meshes the ray caster traces with the static geometry's
    // intersector: a closed tube around every strand, an icosphere for every bubble. Vertices
    // (positions and radial normals) follow t; triangles and colours are the same for every t,
    // so re-posing `out` keeps its topology and only rewrites vertices.
    void seaweedMesh(double t, TriangleMesh& out) const;
    void bubbleMesh(double t, TriangleMesh& out) const;

    // The patterns below are filtered over a pixel's footprint on the surface, `footprint`
    // scene units wide (0: a point), as the subject's textures are: where many caustic lines,
    // sand grains or ripples fall under one pixel it reads as their average, so one sample a
    // pixel does not alias (and adaptive sampling spends no samples there).
    //
    // Light pattern of the animated caustics on a surface at (x, z): about 1 on average.
    double caustics(double x, double z, double t, double footprint = 0.0) const;
    // Sand albedo and a shading normal perturbed by the ripples, at (x, z) on the ground of
    // geometric `normal`. `stepX` and `stepY` are the sides of the footprint on the ground, the
    // parallelogram that a pixel's (or a sample's) square covers (0: a point); `footprint` its
    // width, the square root of its area, as for caustics. The ripples are a wave across the
    // ground, averaged over the parallelogram (to second order in the phase's spread over it),
    // and the normal comes out shorter by what the slopes averaged away would have taken from
    // its lighting, so that far sand is as bright as its pixels' many samples make it.
    struct Sand {
        glm::dvec3 albedo{0.0};
        glm::dvec3 normal{0.0, 1.0, 0.0};  // unit length for a point, shorter when filtered
    };
    Sand sand(double x, double z, const glm::dvec3& normal, const glm::dvec3& stepX = {},
              const glm::dvec3& stepY = {}, double footprint = 0.0) const;

    // The same for up to kLanes points at once (a ray packet's seafloor hits), in single
    // precision: each lane gets what the one-point functions above give it (they are these with
    // one lane).
    static constexpr int kLanes = 8;
    struct SandQuery {
        double x = 0.0, z = 0.0;
        glm::dvec3 normal{0.0, 1.0, 0.0};
        glm::dvec3 stepX{0.0}, stepY{0.0};
        double footprint = 0.0;
    };
    void sand(const SandQuery* queries, int count, Sand* out) const;
    void caustics(const double* x, const double* z, double t, const double* footprint, int count,
                  double* out) const;

private:
    // A square, periodic tile of two values a texel, sampled bilinearly with wrap-around:
    // procedural patterns are baked once at build time so shading a sample is a few texel
    // reads. Its box-filtered mip levels (each halves the side, down to one texel) give the
    // average over a footprint: sampled trilinearly at log2 of the footprint in texels.
    struct Tile {
        int size = 0;  // of level 0, a power of two
        // Level l: (size >> l)^2 texels with the first row and column repeated after the last,
        // rows (size >> l) + 1 texels apart, so a bilinear lookup's four texels are two
        // 16-byte loads, without wrapping.
        std::vector<std::vector<glm::vec2>> padded;
        void build(int tileSize, std::vector<glm::vec2> texels);
        // Eight lanes at a level of detail each: log2 of the footprint in level-0 texels.
        void sample(fastmath::f8 u, fastmath::f8 v, fastmath::f8 lod, fastmath::f8& x,
                    fastmath::f8& y) const;
        void bilinear(fastmath::i8 level, fastmath::f8 u, fastmath::f8 v, fastmath::f8& x,
                      fastmath::f8& y) const;
    };
    void bakeTiles();
    void buildRocks(const Bounds& subject);
    void buildSeaweed(const Bounds& subject);
    void buildBubbles(const Bounds& subject);

    UnderwaterSettings water_;
    std::uint64_t seed_;
    bool underwater_;
    double scale_;
    Heightfield ground_;
    TriangleMesh rocks_;
    std::vector<SeaweedStrand> seaweed_;
    std::vector<BubbleStream> bubbles_;
    Tile causticTile_;  // Voronoi cell edges, where refracted light gathers: (a, sqrt(a))
    // Large-scale light and dark patches of the sand, and (y) the same half a tile away, which
    // bends the ripples' crests: one lookup gives both.
    Tile sandTile_;
    double rippleCos_ = 1.0, rippleSin_ = 0.0;
};

}  // namespace flypath
