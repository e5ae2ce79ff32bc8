#pragma once
// The underwater look: a seafloor of dunes with rocks, swaying seaweed and rising bubbles, all
// generated from the scene seed, lit by the sun through water with caustics, absorption and fog.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "environment.h"
#include "flypath/core/mesh.h"
#include "flypath/core/settings.h"
#include "seafloor_patterns.h"

namespace flypath {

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

class UnderwaterEnvironment final : public Environment {
public:
    static constexpr int kSeaweedSegments = 6;
    static constexpr int kSeaweedSides = 5;  // of the tube around each strand
    static constexpr int kBubblesPerStream = 12;
    static constexpr int kBubbleSubdivisions = 1;  // of the icosahedron: 80 triangles a bubble

    UnderwaterEnvironment(const SceneSettings& settings, double scale);

    const TriangleMesh& rocks() const { return rocks_; }
    const std::vector<SeaweedStrand>& seaweed() const { return seaweed_; }
    const std::vector<BubbleStream>& bubbleStreams() const { return bubbles_; }
    const SeafloorPatterns& patterns() const { return patterns_; }

    // Curve vertices (x, y, z, radius), kSeaweedSegments + 1 per strand, posed at time t.
    void seaweedVertices(double t, std::vector<glm::vec4>& out) const;
    // Bubble spheres (x, y, z, radius) at time t.
    void bubbleSpheres(double t, std::vector<glm::vec4>& out) const;
    // The same as the triangles the ray caster traces: a closed tube around every strand, an
    // icosphere for every bubble. Re-posing `out` for another t only rewrites its vertices.
    void seaweedMesh(double t, TriangleMesh& out) const;
    void bubbleMesh(double t, TriangleMesh& out) const;

    void populate(const Bounds& subject) override;
    std::vector<GeneratedMesh> solids() const override;
    std::vector<ObjectId> animatedIds() const override;
    void poseAnimated(std::size_t index, double t, TriangleMesh& out) const override;
    void countElements(SceneStats& stats) const override;
    double sink(double subjectRadius) const override;
    glm::dvec3 background(const glm::dvec3& direction) const override;
    void groundMaterials(const GroundPoint* points, int count, GroundMaterial* out) const override;
    void shade(const ShadingPacket& packet, const ShadowRays& shadows, PacketColours& colours,
               PacketColours* gains) const override;

private:
    void buildRocks(const Bounds& subject);
    void buildSeaweed(const Bounds& subject);
    void buildBubbles(const Bounds& subject);
    // shade() after the shadow rays, eight lanes at once (`visibility`: 0 in the sun's shadow).
    void shadePacket(const ShadingPacket& packet, const std::array<double, kPacket>& visibility,
                     PacketColours& colours, PacketColours* gains) const;
    void causticLight(const ShadingPacket& packet, float* light) const;

    UnderwaterSettings water_;
    ToneMapping toneMapping_;
    std::uint64_t seed_;
    SeafloorPatterns patterns_;
    TriangleMesh rocks_;
    std::vector<SeaweedStrand> seaweed_;
    std::vector<BubbleStream> bubbles_;
};

}  // namespace flypath
