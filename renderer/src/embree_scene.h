#pragma once
// The subject and the look's geometry on Embree, the ray packets traced through them, and the
// scene queries that trace single rays (visibility, clearance).
#include <embree3/rtcore.h>

#include <array>
#include <glm/glm.hpp>
#include <vector>

#include "alpha_coverage.h"
#include "embree_handles.h"
#include "environment.h"
#include "fast_math.h"
#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"
#include "flypath/renderer/render_scene.h"
#include "surface_hit.h"

namespace flypath {

// The subject size from which its BVH is built for a survey-sized scan (compact, Morton):
// 16M triangles; tests lower it to reach that build with a small model.
std::size_t& hugeModelTriangles();

// What a hit is: its object id, the mesh whose attributes shading reads, its material.
struct GeometryInfo {
    ObjectId id = kIdNothing;
    const TriangleMesh* mesh = nullptr;
    int material = -1;
};

struct alignas(32) RayHitPacket {
    RTCRayHit8 rh;
};
struct alignas(32) RayPacket {
    RTCRay8 r;
};

// One lane of a packet: a ray from origin along the unit direction, up to tfar, no hit yet.
inline void setRay(RayHitPacket& packet, int lane, const glm::dvec3& origin,
                   const glm::dvec3& direction, float tfar) {
    RTCRayHit8& rh = packet.rh;
    rh.ray.org_x[lane] = float(origin.x);
    rh.ray.org_y[lane] = float(origin.y);
    rh.ray.org_z[lane] = float(origin.z);
    rh.ray.dir_x[lane] = float(direction.x);
    rh.ray.dir_y[lane] = float(direction.y);
    rh.ray.dir_z[lane] = float(direction.z);
    rh.ray.tnear[lane] = 0.0f;
    rh.ray.tfar[lane] = tfar;
    rh.ray.time[lane] = 0.0f;
    rh.ray.mask[lane] = 0xFFFFFFFFu;
    rh.ray.id[lane] = unsigned(lane);
    rh.ray.flags[lane] = 0;
    rh.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
}

class EmbreeScene {
public:
    EmbreeScene();
    // Geometry records point into the scene's own meshes: it stays where it was built.
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // The subject's meshes (Embree reads their arrays, which must then stay unchanged) and the
    // look's geometry posed at time t, on the kernels of `isa`.
    Status build(RayIsa isa, Model& subject, const Environment& environment, double t);
    // Re-poses the look's animated elements for time t.
    Status pose(const Environment& environment, double t);

    RTCScene scene() const { return scene_.get(); }
    // What shadow rays trace (see shadowScene_).
    RTCScene shadowTarget() const { return shadowScene_ ? shadowScene_.get() : scene_.get(); }
    const GeometryInfo* geometryOf(unsigned instId, unsigned geomId) const {
        const auto& table =
            geometries_[instId == RTC_INVALID_GEOMETRY_ID ? kAnimatedInstance : kStaticInstance];
        return geomId < table.size() ? &table[geomId] : nullptr;
    }
    std::size_t groundTriangles() const { return groundMesh_.triangles.size(); }

    // Whether the ray from `eye` to the point meets nothing before it but the point's own subject.
    bool pointVisible(const glm::dvec3& eye, const PointOfInterest& point) const;
    // The distance from p to the nearest solid surface (not seaweed or bubbles) along rays in
    // fixed directions up to `range`, at most `aboveGround`; negative inside a closed object.
    double clearance(const glm::dvec3& p, double range, double aboveGround) const;

private:
    static constexpr unsigned kStaticInstance = 0, kAnimatedInstance = 1;
    static constexpr int kClearanceRays = 32;  // a Fibonacci sphere, a whole number of packets

    Status createDevice(RayIsa isa);
    void buildStatic(Model& subject, const Environment& environment, bool large);
    void buildShadows(const Model& subject, const Environment& environment);
    void attachAnimated(const Environment& environment, double t);
    // `shared`: Embree reads the mesh's arrays, which must outlive the scene unchanged.
    // `alpha`: the mesh's cut-outs or partial coverage, which rays pass where it lets them.
    RTCGeometry newTriangles(const TriangleMesh& mesh, bool shared,
                             const AlphaCoverage* alpha = nullptr);
    unsigned attachTriangles(RTCScene target, unsigned instance, const TriangleMesh& mesh,
                             ObjectId id, int material, bool shared = false,
                             const AlphaCoverage* alpha = nullptr);
    // The coverage of subject mesh `index`, or null for an opaque one.
    const AlphaCoverage* coverageOf(std::size_t index) const {
        return index < coverageOfMesh_.size() && coverageOfMesh_[index] >= 0
                   ? &coverage_[std::size_t(coverageOfMesh_[index])]
                   : nullptr;
    }
    void attachInstance(RTCScene instanced, RTCScene target);
    // A point cloud's discs (TriangleMesh::pointRadii), a subject's.
    RTCGeometry newDiscs(const TriangleMesh& mesh);
    unsigned attachDiscs(RTCScene target, const TriangleMesh& mesh);

    embree::ErrorSink errors_;
    embree::Device device_;
    // Two levels, so that re-posing the animated elements rebuilds only their small BVH: the
    // static geometry (subject, ground, solids) is a scene of its own, instanced into the top
    // scene beside the animated meshes. All of it is triangles (and a point cloud's discs).
    embree::Scene staticScene_;
    embree::Scene scene_;
    // The same without the ground, which shadows nothing a camera sees, so that shadow rays from
    // the ground leave without walking its BVH. Large subjects trace shadows in scene_ instead,
    // so as not to hold a second BVH.
    embree::Scene shadowStatic_;
    embree::Scene shadowScene_;
    // Hits in the instanced static scene, and on the top scene's own (animated) geometry.
    std::array<std::vector<GeometryInfo>, 2> geometries_;
    TriangleMesh groundMesh_;
    // One mesh an animated element (Environment::animatedIds), sized once: geometries_ points
    // into it.
    std::vector<TriangleMesh> animated_;
    std::vector<unsigned> animatedGeometry_;
    std::array<glm::dvec3, kClearanceRays> clearanceDirections_{};
    // The subject's meshes that are not opaque, and each mesh's index into it (-1: opaque).
    std::vector<AlphaCoverage> coverage_;
    std::vector<int> coverageOfMesh_;
};

// Eight rays for ShadowRays::unblocked: lanes with valid[lane] != 0 run from origin along the
// unit direction, from the shadow bias to tfar.
struct OcclusionRays {
    alignas(32) int valid[kPacket] = {};
    std::array<glm::vec3, kPacket> origin{};
    std::array<glm::vec3, kPacket> direction{};
    std::array<float, kPacket> tfar{};
};

// The shadow rays a look traces while it shades a packet.
class ShadowRays {
public:
    // `bias`: how far a shadow ray starts off its surface.
    ShadowRays(RTCScene target, float bias) : target_(target), bias_(bias) {
        rtcInitIntersectContext(&context_);
    }
    // Per lane, 1 where a hit sees the sun along `sun` (or faces away from it, or missed), 0
    // where something is in the way.
    std::array<double, kPacket> sunVisibility(const ShadingPacket& packet,
                                              const glm::dvec3& sun) const;
    // Per lane of `rays`, whether its ray reaches its tfar unblocked (false on invalid lanes).
    std::array<bool, kPacket> unblocked(const OcclusionRays& rays) const;

private:
    RTCScene target_;
    float bias_;
    mutable RTCIntersectContext context_;
};

}  // namespace flypath
