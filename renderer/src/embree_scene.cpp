#include "embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/constants.hpp>
#include <string>

namespace flypath {

namespace {

// From this many subject triangles (or points) on, the static BVH is built for load time and memory
// rather than for the last percent of ray speed (BENCHMARKS.md "Loading large models").
constexpr std::size_t kLargeModelTriangles = 1'000'000;
constexpr RTCBuildQuality kLargeModelBuildQuality = RTC_BUILD_QUALITY_MEDIUM;
// From this many on, a survey-sized scan, whose load is most of a run: a Morton build (scene and
// geometry of low quality) of triangles stored as indices (compact), which halves the build's
// time and memory for rays about a third slower.
constexpr std::size_t kHugeModelTriangles = 16'000'000;

// One of a geometry's buffers: Embree reads `items` in place when shared, else a copy of them.
template <class Item>
void setGeometryBuffer(RTCGeometry g, RTCBufferType type, RTCFormat format,
                       const std::vector<Item>& items, bool shared) {
    if (shared) {
        rtcSetSharedGeometryBuffer(g, type, 0, format, items.data(), 0, sizeof(Item), items.size());
        return;
    }
    void* copy = rtcSetNewGeometryBuffer(g, type, 0, format, sizeof(Item), items.size());
    if (copy && !items.empty()) std::memcpy(copy, items.data(), items.size() * sizeof(Item));
}

}  // namespace

std::size_t& hugeModelTriangles() {
    static std::size_t triangles = kHugeModelTriangles;
    return triangles;
}

const char* rayIsaName(RayIsa isa) {
    switch (isa) {
        case RayIsa::sse2:
            return "sse2";
        case RayIsa::sse42:
            return "sse4.2";
        case RayIsa::avx:
            return "avx";
        case RayIsa::avx2:
            return "avx2";
    }
    return "?";
}

std::optional<RayIsa> parseRayIsa(const std::string& name) {
    for (RayIsa isa : {RayIsa::sse2, RayIsa::sse42, RayIsa::avx, RayIsa::avx2}) {
        if (name == rayIsaName(isa)) return isa;
    }
    return std::nullopt;
}

bool cpuSupports(RayIsa isa) {
    // What Embree asks of each (its SSE42, AVX and AVX2 feature sets).
    __builtin_cpu_init();
    const bool sse42 = __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
    const bool avx = sse42 && __builtin_cpu_supports("avx");
    const bool avx2 = avx && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                      __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
    switch (isa) {
        case RayIsa::sse2:
            return __builtin_cpu_supports("sse2");
        case RayIsa::sse42:
            return sse42;
        case RayIsa::avx:
            return avx;
        case RayIsa::avx2:
            return avx2;
    }
    return false;
}

RayIsa widestRayIsa() {
    for (RayIsa isa : {RayIsa::avx2, RayIsa::avx, RayIsa::sse42}) {
        if (cpuSupports(isa)) return isa;
    }
    return RayIsa::sse2;
}

EmbreeScene::EmbreeScene() {
    const double golden = glm::pi<double>() * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kClearanceRays; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / kClearanceRays;
        const double radius = std::sqrt(1.0 - y * y);
        clearanceDirections_[i] = {radius * std::cos(golden * i), y, radius * std::sin(golden * i)};
    }
}

RTCGeometry EmbreeScene::newTriangles(const TriangleMesh& mesh, bool shared,
                                      const AlphaCoverage* alpha) {
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree loads a vertex with one 16-byte load, so a shared vertex array needs room for one
    // more float after the last vertex (buildStatic sees to it for the subject).
    setGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, mesh.positions,
                      shared && mesh.positions.capacity() > mesh.positions.size());
    setGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT3, mesh.triangles, shared);
    if (alpha) setAlphaFilter(g, *alpha);
    rtcCommitGeometry(g);
    return g;
}

RTCGeometry EmbreeScene::newDiscs(const TriangleMesh& mesh) {
    // Embree's discs take (x, y, z, radius) and a normal a point; both are copied, as the mesh
    // holds positions and radii apart.
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    const std::size_t n = mesh.positions.size();
    auto* points = static_cast<glm::vec4*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, sizeof(glm::vec4), n));
    auto* normals = static_cast<glm::vec3*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3, sizeof(glm::vec3), n));
    if (points && normals) {
        for (std::size_t i = 0; i < n; ++i) {
            points[i] = glm::vec4(mesh.positions[i], mesh.pointRadii[i]);
            normals[i] = mesh.normals[i];
        }
    }
    rtcCommitGeometry(g);
    return g;
}

unsigned EmbreeScene::attachDiscs(RTCScene target, const TriangleMesh& mesh) {
    RTCGeometry g = newDiscs(mesh);
    const unsigned geomId = rtcAttachGeometry(target, g);
    rtcReleaseGeometry(g);  // the scene holds the reference now
    auto& table = geometries_[kStaticInstance];
    if (table.size() <= geomId) table.resize(geomId + 1);
    table[geomId] = {kIdSubject, &mesh, mesh.material};
    return geomId;
}

unsigned EmbreeScene::attachTriangles(RTCScene target, unsigned instance, const TriangleMesh& mesh,
                                      ObjectId id, int material, bool shared,
                                      const AlphaCoverage* alpha) {
    RTCGeometry g = newTriangles(mesh, shared, alpha);
    const unsigned geomId = rtcAttachGeometry(target, g);
    rtcReleaseGeometry(g);  // the scene holds the reference now
    auto& table = geometries_[instance];
    if (table.size() <= geomId) table.resize(geomId + 1);
    table[geomId] = {id, &mesh, material};
    return geomId;
}

void EmbreeScene::attachInstance(RTCScene instanced, RTCScene target) {
    RTCGeometry instance = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, instanced);
    const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
    rtcCommitGeometry(instance);
    rtcAttachGeometry(target, instance);
    rtcReleaseGeometry(instance);
}

Status EmbreeScene::createDevice(RayIsa isa) {
    // One ISA per render: kernels of different widths disagree on a few edge pixels. AVX-512 is
    // never used, so machines with and without it agree (docs/scale_out.md "Mixed CPUs").
    if (!cpuSupports(isa)) {
        return Error::badInput(std::string("Embree: this CPU cannot run the ") + rayIsaName(isa) +
                               " kernels");
    }
    const std::string config = std::string("max_isa=") + rayIsaName(isa) + ",verbose=0";
    device_ = embree::Device(rtcNewDevice(config.c_str()));
    if (!device_) {
        return Error::runtime("Embree: could not create a device (" +
                              std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    const bool wide =
        rtcGetDeviceProperty(device_.get(), RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED);
    if (wide != (isa == RayIsa::avx || isa == RayIsa::avx2)) {
        return Error::runtime(std::string("Embree: did not select the ") + rayIsaName(isa) +
                              " kernels");
    }
    rtcSetDeviceErrorFunction(device_.get(), embree::recordError, &errors_);
    return Status::success();
}

void EmbreeScene::buildStatic(Model& subject, const Environment& environment, bool large) {
    staticScene_ = embree::Scene(rtcNewScene(device_.get()));
    // Both builds give the same BVH on any thread count.
    const bool huge = subject.triangleCount() >= hugeModelTriangles();
    rtcSetSceneBuildQuality(staticScene_.get(), huge    ? RTC_BUILD_QUALITY_LOW
                                                : large ? kLargeModelBuildQuality
                                                        : RTC_BUILD_QUALITY_HIGH);
    if (huge) rtcSetSceneFlags(staticScene_.get(), RTC_SCENE_FLAG_COMPACT);
    for (std::size_t m = 0; m < subject.meshes.size(); ++m) {
        TriangleMesh& mesh = subject.meshes[m];
        if (mesh.isPointCloud()) {
            attachDiscs(staticScene_.get(), mesh);
            continue;
        }
        if (mesh.triangles.empty()) continue;
        // Room for Embree's 16-byte load of the last vertex (newTriangles).
        if (mesh.positions.capacity() == mesh.positions.size()) {
            mesh.positions.reserve(mesh.positions.size() + 1);
        }
        const unsigned geometry = attachTriangles(staticScene_.get(), kStaticInstance, mesh,
                                                  kIdSubject, mesh.material, true, coverageOf(m));
        if (huge) {
            RTCGeometry g = rtcGetGeometry(staticScene_.get(), geometry);
            rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_LOW);
            rtcCommitGeometry(g);
        }
    }
    groundMesh_ = environment.ground().mesh();
    attachTriangles(staticScene_.get(), kStaticInstance, groundMesh_, kIdSeafloor, -1);
    for (const GeneratedMesh& solid : environment.solids()) {
        if (solid.mesh->triangles.empty()) continue;
        attachTriangles(staticScene_.get(), kStaticInstance, *solid.mesh, solid.id, -1);
    }
    rtcCommitScene(staticScene_.get());
    attachInstance(staticScene_.get(), scene_.get());
}

void EmbreeScene::buildShadows(const Model& subject, const Environment& environment) {
    // The subject's arrays are shared as in staticScene_, so only a BVH is added.
    shadowStatic_ = embree::Scene(rtcNewScene(device_.get()));
    rtcSetSceneBuildQuality(shadowStatic_.get(), RTC_BUILD_QUALITY_HIGH);
    shadowScene_ = embree::Scene(rtcNewScene(device_.get()));
    for (std::size_t m = 0; m < subject.meshes.size(); ++m) {
        const TriangleMesh& mesh = subject.meshes[m];
        if (mesh.triangles.empty() && !mesh.isPointCloud()) continue;
        RTCGeometry g =
            mesh.isPointCloud() ? newDiscs(mesh) : newTriangles(mesh, true, coverageOf(m));
        rtcAttachGeometry(shadowStatic_.get(), g);
        rtcReleaseGeometry(g);
    }
    for (const GeneratedMesh& solid : environment.solids()) {
        if (solid.mesh->triangles.empty()) continue;
        RTCGeometry g = newTriangles(*solid.mesh, false);
        rtcAttachGeometry(shadowStatic_.get(), g);
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(shadowStatic_.get());
    attachInstance(shadowStatic_.get(), shadowScene_.get());
}

void EmbreeScene::attachAnimated(const Environment& environment, double t) {
    // The top scene is rebuilt for every t: a fast build of some 20k triangles.
    const std::vector<ObjectId> ids = environment.animatedIds();
    animated_.assign(ids.size(), TriangleMesh{});
    animatedGeometry_.assign(ids.size(), RTC_INVALID_GEOMETRY_ID);
    for (std::size_t k = 0; k < ids.size(); ++k) {
        environment.poseAnimated(k, t, animated_[k]);
        if (animated_[k].triangles.empty()) continue;
        animatedGeometry_[k] =
            attachTriangles(scene_.get(), kAnimatedInstance, animated_[k], ids[k], -1);
        if (shadowScene_) {
            rtcAttachGeometry(shadowScene_.get(),
                              rtcGetGeometry(scene_.get(), animatedGeometry_[k]));
        }
    }
}

Status EmbreeScene::build(RayIsa isa, Model& subject, const Environment& environment, double t) {
    if (Status status = createDevice(isa); !status) return status;
    scene_ = embree::Scene(rtcNewScene(device_.get()));
    // Large subjects get a quicker build without spatial splits (BENCHMARKS.md "Loading large
    // models").
    const bool large = subject.triangleCount() + subject.pointCount() >= kLargeModelTriangles;
    coverage_.clear();
    coverageOfMesh_.assign(subject.meshes.size(), -1);
    for (std::size_t m = 0; m < subject.meshes.size(); ++m) {
        if (auto coverage = AlphaCoverage::of(subject, subject.meshes[m])) {
            coverageOfMesh_[m] = int(coverage_.size());
            coverage_.push_back(*coverage);
        }
    }
    buildStatic(subject, environment, large);
    if (!large) buildShadows(subject, environment);
    attachAnimated(environment, t);
    return pose(environment, t);
}

Status EmbreeScene::pose(const Environment& environment, double t) {
    for (std::size_t k = 0; k < animated_.size(); ++k) {
        if (animatedGeometry_[k] == RTC_INVALID_GEOMETRY_ID) continue;
        environment.poseAnimated(k, t, animated_[k]);
        RTCGeometry g = rtcGetGeometry(scene_.get(), animatedGeometry_[k]);
        auto* dst = static_cast<glm::vec3*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
        std::copy(animated_[k].positions.begin(), animated_[k].positions.end(), dst);
        rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
        rtcCommitGeometry(g);
    }
    rtcCommitScene(scene_.get());
    if (shadowScene_) rtcCommitScene(shadowScene_.get());
    // The error callback records the first failure (an allocation in the rebuild, say); it is
    // reported here rather than thrown through Embree.
    if (errors_.code != RTC_ERROR_NONE) return Error::runtime("Embree: " + errors_.message);
    return Status::success();
}

bool EmbreeScene::pointVisible(const glm::dvec3& eye, const PointOfInterest& point) const {
    const glm::dvec3 toPoint = point.position - eye;
    const double distance = glm::length(toPoint);
    if (!(distance > 0.0)) return true;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    const glm::dvec3 d = toPoint / distance;
    rh.ray.org_x = float(eye.x);
    rh.ray.org_y = float(eye.y);
    rh.ray.org_z = float(eye.z);
    rh.ray.dir_x = float(d.x);
    rh.ray.dir_y = float(d.y);
    rh.ray.dir_z = float(d.z);
    rh.ray.tnear = 0.0f;
    // Short of the point by a thousandth, so a point on a surface does not hide itself.
    rh.ray.tfar = float(distance * (1.0 - 1e-3));
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_.get(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return true;
    // Its own subject in front of it is the point's own surface (a node inside a crate).
    const GeometryInfo* info = geometryOf(rh.hit.instID[0], rh.hit.geomID);
    return info && info->id == kIdSubject && point.subjectIndex >= 0 &&
           info->mesh->subject == point.subjectIndex;
}

double EmbreeScene::clearance(const glm::dvec3& p, double range, double aboveGround) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    double nearest = range;
    int backFaces = 0, hits = 0;
    for (int first = 0; first < kClearanceRays; first += kPacket) {
        alignas(32) int valid[kPacket];
        RayHitPacket packet;
        for (int lane = 0; lane < kPacket; ++lane) {
            valid[lane] = -1;
            setRay(packet, lane, p, clearanceDirections_[first + lane], float(range));
        }
        // Only solid things count: seaweed sways aside and bubbles burst around a camera.
        rtcIntersect8(valid, staticScene_.get(), &context, &packet.rh);
        for (int lane = 0; lane < kPacket; ++lane) {
            const unsigned geomId = packet.rh.hit.geomID[lane];
            if (geomId == RTC_INVALID_GEOMETRY_ID) continue;
            ++hits;
            nearest = std::min(nearest, double(packet.rh.ray.tfar[lane]));
            const auto& table = geometries_[kStaticInstance];
            if (geomId >= table.size()) continue;
            const GeometryInfo& info = table[geomId];
            if (info.id == kIdSeafloor) continue;
            const TriangleMesh& mesh = *info.mesh;
            const unsigned prim = packet.rh.hit.primID[lane];
            glm::dvec3 n;
            if (mesh.isPointCloud()) {
                n = glm::dvec3(mesh.normals[prim]);
            } else {
                const glm::uvec3 tri = mesh.triangles[prim];
                n = glm::cross(glm::dvec3(mesh.positions[tri.y] - mesh.positions[tri.x]),
                               glm::dvec3(mesh.positions[tri.z] - mesh.positions[tri.x]));
            }
            if (glm::dot(n, clearanceDirections_[first + lane]) > 0.0) ++backFaces;
        }
    }
    // Seen from inside a closed object, most directions meet the inside of its surface.
    if (hits > 0 && backFaces * 2 > kClearanceRays) return -nearest;
    return std::min(nearest, aboveGround);
}

FLYPATH_SIMD_CLONES std::array<double, kPacket> ShadowRays::sunVisibility(
    const ShadingPacket& packet, const glm::dvec3& sun) const {
    alignas(32) int shadowValid[kPacket];
    RayPacket shadow;
    // Unused lanes hold a finite, empty ray (tnear > tfar): without 8-wide kernels (SSE) Embree
    // traces the packet as a stream, which ignores the valid mask. A loop of its own: GCC 12's
    // -O3 loop distribution turns these stores into memsets and misplaces them after the live
    // lanes' stores of the same loop.
    for (int lane = 0; lane < kPacket; ++lane) {
        shadowValid[lane] = 0;
        shadow.r.org_x[lane] = 0.0f;
        shadow.r.org_y[lane] = 0.0f;
        shadow.r.org_z[lane] = 0.0f;
        shadow.r.dir_x[lane] = 0.0f;
        shadow.r.dir_y[lane] = 0.0f;
        shadow.r.dir_z[lane] = 1.0f;
        shadow.r.tnear[lane] = 1.0f;
        shadow.r.tfar[lane] = 0.0f;
        shadow.r.time[lane] = 0.0f;
        shadow.r.mask[lane] = 0xFFFFFFFFu;
        shadow.r.id[lane] = unsigned(lane);
        shadow.r.flags[lane] = 0;
    }
    for (int lane = 0; lane < kPacket; ++lane) {
        const SurfaceHit& hit = packet.hits[lane];
        if (!packet.valid[lane] || !hit.hit) continue;
        // From the side the viewer sees, as the looks shade it.
        const glm::dvec3& sn = hit.shadingNormal;
        const glm::dvec3 n = glm::dot(hit.normal, packet.directions[lane]) > 0.0 ? -sn : sn;
        if (glm::dot(n, sun) <= 0.0) continue;
        shadowValid[lane] = -1;
        const glm::dvec3 origin = hit.position + double(bias_) * n;
        shadow.r.org_x[lane] = float(origin.x);
        shadow.r.org_y[lane] = float(origin.y);
        shadow.r.org_z[lane] = float(origin.z);
        shadow.r.dir_x[lane] = float(sun.x);
        shadow.r.dir_y[lane] = float(sun.y);
        shadow.r.dir_z[lane] = float(sun.z);
        shadow.r.tnear[lane] = bias_;
        shadow.r.tfar[lane] = kInfinity;
    }
    rtcOccluded8(shadowValid, target_, &context_, &shadow.r);
    std::array<double, kPacket> visibility{};
    for (int lane = 0; lane < kPacket; ++lane) {
        visibility[std::size_t(lane)] = shadowValid[lane] && shadow.r.tfar[lane] < 0.0f ? 0.0 : 1.0;
    }
    return visibility;
}

std::array<bool, kPacket> ShadowRays::unblocked(const OcclusionRays& rays) const {
    RayPacket packet;
    alignas(32) int valid[kPacket];
    // Unused lanes hold a finite, empty ray, as in sunVisibility.
    for (int lane = 0; lane < kPacket; ++lane) {
        const bool used = rays.valid[lane] != 0;
        valid[lane] = used ? -1 : 0;
        const glm::vec3 o = used ? rays.origin[std::size_t(lane)] : glm::vec3(0.0f);
        const glm::vec3 d = used ? rays.direction[std::size_t(lane)] : glm::vec3(0.0f, 0.0f, 1.0f);
        packet.r.org_x[lane] = o.x;
        packet.r.org_y[lane] = o.y;
        packet.r.org_z[lane] = o.z;
        packet.r.dir_x[lane] = d.x;
        packet.r.dir_y[lane] = d.y;
        packet.r.dir_z[lane] = d.z;
        packet.r.tnear[lane] = used ? bias_ : 1.0f;
        packet.r.tfar[lane] = used ? rays.tfar[std::size_t(lane)] : 0.0f;
        packet.r.time[lane] = 0.0f;
        packet.r.mask[lane] = 0xFFFFFFFFu;
        packet.r.id[lane] = unsigned(lane);
        packet.r.flags[lane] = 0;
    }
    rtcOccluded8(valid, target_, &context_, &packet.r);
    std::array<bool, kPacket> open{};
    for (int lane = 0; lane < kPacket; ++lane) {
        open[std::size_t(lane)] = valid[lane] && packet.r.tfar[lane] >= 0.0f;
    }
    return open;
}

}  // namespace flypath
