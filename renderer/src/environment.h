#pragma once
// The surroundings of the subject, one look per implementation (environment_underwater.cpp,
// environment_studio.cpp): the geometry it generates around the subject from the scene seed, its
// light, and how it shades a packet of hits. A new look is one file implementing Environment and
// one line in environment.cpp's table of looks.
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "flypath/core/mesh.h"
#include "flypath/core/settings.h"
#include "flypath/renderer/render_scene.h"
#include "surface_hit.h"

namespace flypath {

class ShadowRays;  // embree_scene.h

// The built-in wreck's bounding radius: models brought with --model, and the environment
// around them, are scaled against it.
constexpr double kReferenceRadius = 13.0;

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

// A point on the ground to give a material, with its pixel's footprint: `stepX` and `stepY` are
// the sides of the parallelogram a pixel's (or a sample's) square covers on it (0: a point),
// `footprint` its width, the square root of its area.
struct GroundPoint {
    double x = 0.0, z = 0.0;
    glm::dvec3 normal{0.0, 1.0, 0.0};
    glm::dvec3 stepX{0.0}, stepY{0.0};
    double footprint = 0.0;
};
struct GroundMaterial {
    glm::dvec3 albedo{0.0};
    glm::dvec3 normal{0.0, 1.0, 0.0};  // shading normal; shorter than unit where filtered
};

// A mesh the look generates and the object id its hits report.
struct GeneratedMesh {
    ObjectId id = kIdNothing;
    const TriangleMesh* mesh = nullptr;
};

class Environment {
public:
    virtual ~Environment() = default;

    // How much every length is stretched: 1 for the built-in scene; models brought with
    // --model are scaled to their size.
    double scale() const { return scale_; }
    // The ground (seafloor or studio plane): placement, clearance and framing read it too.
    const Heightfield& ground() const { return ground_; }
    // The unit direction towards the sun, which casts the shadows.
    const glm::dvec3& sun() const { return sun_; }

    // Called once the subject is placed: generated elements keep out of its footprint.
    virtual void populate(const Bounds& subject) = 0;
    // Static solids besides the ground (rocks): they cast shadows and count for clearance.
    virtual std::vector<GeneratedMesh> solids() const = 0;
    // The ids of the elements that move with time (seaweed, bubbles), one mesh each, and that
    // mesh posed at time t. A mesh keeps its triangles for every t; only vertices move.
    virtual std::vector<ObjectId> animatedIds() const = 0;
    virtual void poseAnimated(std::size_t index, double t, TriangleMesh& out) const = 0;
    // Fills the counts of generated elements (seaweed strands, bubbles) in `stats`.
    virtual void countElements(SceneStats& stats) const = 0;
    // How far a model placed on the ground sinks into it, for a subject of that radius.
    virtual double sink(double subjectRadius) const = 0;

    // The colour of a ray that meets nothing.
    virtual glm::dvec3 background(const glm::dvec3& direction) const = 0;
    // The ground's albedo and shading normal at up to kPacket points, filtered over their
    // footprints.
    virtual void groundMaterials(const GroundPoint* points, int count,
                                 GroundMaterial* out) const = 0;
    // The colours of a packet's valid lanes; `gains`, when asked for, what each colour is of
    // its albedo (colour = albedo * gain + the rest; 0 off the surfaces), so that a texture
    // left in a hit can be applied afterwards. `shadows` traces the packet's shadow rays.
    virtual void shade(const ShadingPacket& packet, const ShadowRays& shadows,
                       PacketColours& colours, PacketColours* gains) const = 0;

protected:
    Environment(double scale, const glm::dvec3& sun) : scale_(scale), sun_(sun) {}
    double scale_;
    glm::dvec3 sun_;
    Heightfield ground_;
};

// The look the scene's settings name, `scale` as Environment::scale.
std::unique_ptr<Environment> makeEnvironment(const SceneSettings& settings, double scale);

// The unit vector at an elevation above the horizon and an azimuth from +x towards +z.
glm::dvec3 sunDirection(double elevationDeg, double azimuthDeg);
// Smooth vertex normals of the triangles from `firstTriangle` on, for the vertices from
// `firstVertex` on.
void computeVertexNormals(TriangleMesh& mesh, std::size_t firstVertex, std::size_t firstTriangle);

}  // namespace flypath
