#include "flypath/renderer/render_scene.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

#include "embree_handles.h"
#include "environment.h"
#include "fast_math.h"
#include "subject_hierarchy.h"
#include "texture_filter.h"

namespace flypath {

namespace {

constexpr int kPacket = 8;
// A packet is a 4x2 block of pixels: square blocks keep the eight rays of a packet close
// together through the BVH, which row packets of 8x1 do not.
constexpr int kPacketWidth = 4;
constexpr int kPacketHeight = 2;
constexpr int kTileWidth = 16;
constexpr int kTileHeight = 8;
constexpr float kInfinity = std::numeric_limits<float>::infinity();
// The built-in wreck's bounding radius: models brought with --model are scaled against it.
constexpr double kReferenceRadius = 13.0;
// From this many subject triangles on, the static scene's BVH is built for load time and
// memory rather than for the last percent of ray speed (measured in BENCHMARKS.md "Large
// models"); smaller scenes, the built-in one among them, keep the high-quality build.
constexpr std::size_t kLargeModelTriangles = 1'000'000;
constexpr RTCBuildQuality kLargeModelBuildQuality = RTC_BUILD_QUALITY_MEDIUM;
// Rays that estimate clearance: a Fibonacci sphere, a whole number of packets, reaching
// kClearanceRange times the environment's scale.
constexpr int kClearanceRays = 32;
constexpr double kClearanceRange = 1000.0;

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
void setRay(RayHitPacket& packet, int lane, const glm::dvec3& origin, const glm::dvec3& direction,
            float tfar) {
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

// A surface point ready to shade.
struct SurfaceHit {
    bool hit = false;
    float distance = kInfinity;
    ObjectId id = kIdNothing;
    std::uint8_t subject = 0;  // 1-based subject index on subject hits (the `subject` AOV)
    glm::dvec3 position{0.0};
    glm::dvec3 normal{0.0, 1.0, 0.0};         // surface normal (the AOV), world, not flipped
    glm::dvec3 shadingNormal{0.0, 1.0, 0.0};  // with ripples and other shading detail
    glm::dvec3 albedo{0.0};
    // The width of the ray's footprint on the surface (scene units; the geometric mean of the
    // footprint ellipse's axes): what the procedural patterns are filtered over.
    double footprint = 0.0;
    float slant = 1.0f;  // |n.d|, at least 1e-3: surfaces() divides the footprint by its root
    bool sand = false;   // albedo and shading normal still to come from the seafloor's sand
};

glm::dvec3 sunDirection(double elevationDeg, double azimuthDeg) {
    const double el = glm::radians(elevationDeg), az = glm::radians(azimuthDeg);
    return {std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az)};
}

// Sample offsets inside a pixel, in the order the samples are taken: the first pass's sample 0
// (which also fills the AOVs) is the pixel centre; adaptive sampling adds samples 1-3, then
// 4-11 (README "Sampling"). The first 1, 4, 6, 8, 10 or 12 samples, or any even number beyond,
// average to the pixel's centre (adaptive sampling stops at 1, 4 and its spp; other odd counts
// are a little off): a set whose mean is off the centre shifts every edge it measures (the R2
// sequence that was here, started at the centre, has its first 12 points' mean 0.1 pixel off,
// which cost refined edges more than their noise). Samples 1-3 are a ring around the centre, 4-11
// four pairs mirrored through it, both placed to minimise the error in the area a straight edge
// covers (each sample filtering its 1 / sqrt(n) share of the pixel): for 4 samples 0.031 of the
// pixel against R2's 0.110, for 12 samples 0.015 against 0.060 (BENCHMARKS.md "Final frames"). From
// 12 on the R2 sequence's points come in pairs mirrored through the centre.
glm::vec2 computeSampleOffset(int sample) {
    static constexpr float kFirst[12][2] = {
        {0.5000f, 0.5000f}, {0.7571f, 0.8064f}, {0.1061f, 0.5695f}, {0.6368f, 0.1241f},
        {0.7994f, 0.4979f}, {0.2006f, 0.5021f}, {0.1461f, 0.1540f}, {0.8539f, 0.8460f},
        {0.1500f, 0.8552f}, {0.8500f, 0.1448f}, {0.5095f, 0.7904f}, {0.4905f, 0.2096f}};
    if (sample < 12) return {kFirst[sample][0], kFirst[sample][1]};
    constexpr double g = 1.32471795724474602596;
    const double a1 = 1.0 / g, a2 = 1.0 / (g * g);
    const int j = (sample - 12) / 2 + 1;
    double x = 0.5 + a1 * j, y = 0.5 + a2 * j;
    x -= std::floor(x);
    y -= std::floor(y);
    if (sample % 2 == 1) {
        x = 1.0 - x;
        y = 1.0 - y;
    }
    return {float(x), float(y)};
}
constexpr int kOffsetTable = 1024;
const std::array<glm::vec2, kOffsetTable>& sampleOffsets() {
    static const std::array<glm::vec2, kOffsetTable> table = [] {
        std::array<glm::vec2, kOffsetTable> offsets{};
        for (int i = 0; i < kOffsetTable; ++i) offsets[std::size_t(i)] = computeSampleOffset(i);
        return offsets;
    }();
    return table;
}
}  // namespace

glm::vec2 pixelSampleOffset(int sample) {
    return sample >= 0 && sample < kOffsetTable ? sampleOffsets()[std::size_t(sample)]
                                                : computeSampleOffset(std::max(sample, 0));
}

namespace {

// How much the --model orbit (radius 1.9-2.3 bounding radii) must widen for the subject to fit
// whole in the frame: seen from the nearest point of the orbit's ellipse at its largest radius
// (z_scale x radius_max), its top on the upper thirds line and its bottom and sides inside the
// framing margin, at the final render's aspect. The subject's near side is taken half its
// footprint's diagonal closer than its centre; 1 when it already fits.
double orbitFitFactor(const Bounds& bounds, const SceneSettings& settings) {
    const glm::dvec3 extent = glm::dvec3(bounds.max) - glm::dvec3(bounds.min);
    const double radius = std::max(1e-30, double(bounds.radius()));
    const double near = 0.5 * std::sqrt(extent.x * extent.x + extent.z * extent.z);
    const double tanHalf =
        std::tan(glm::radians(std::clamp(settings.camera.fovDeg, 1.0, 179.0)) * 0.5);
    const double aspect = settings.render.height > 0
                              ? double(settings.render.width) / double(settings.render.height)
                              : 16.0 / 9.0;
    const double margin = std::clamp(settings.evaluation.framingMargin, 0.0, 0.2);
    const double below = 2.0 / 3.0 - margin;  // the thirds line to the bottom margin
    const double across = 1.0 - 2.0 * margin;
    const double vertical = near + extent.y / (2.0 * tanHalf * below);
    const double horizontal = near + 2.0 * near / (2.0 * tanHalf * aspect * across);
    const double nearest = std::max(1e-6, settings.orbit.zScale) * 2.3 * radius;
    return std::max(1.0, std::max(vertical, horizontal) / nearest);
}

void translateModel(Model& model, const glm::vec3& offset) {
    for (auto& mesh : model.meshes) {
        for (auto& p : mesh.positions) p += offset;
    }
}

}  // namespace

struct RenderScene::Impl {
    SceneSettings settings;
    Model subject;
    Bounds subjectBounds;
    std::vector<Bounds> subjectBoundsEach;  // by subject, in the scene's order
    // The subject's boxes, for the packets a subject-only render traces.
    SubjectHierarchy subjectTree;
    // The same without the triangles buried in the ground: what the framing term can see.
    SubjectHierarchy framingTree;
    Environment environment;
    TriangleMesh groundMesh;
    std::vector<std::string> warnings;
    double time = 0.0;

    embree::ErrorSink errors;
    embree::Device device;
    // Two levels, so re-posing the animated elements for a new time t rebuilds only their
    // small BVH: the static geometry (subject, ground, rocks) sits in a scene of its own,
    // committed once and instanced into the top scene, which holds the seaweed and bubbles.
    // Everything is triangles, so every ray meets one intersector and two BVHs: Embree curves
    // and points beside the instance cost a quarter of the built-in scene's ray-cast time.
    embree::Scene staticScene;
    embree::Scene scene;
    // What shadow rays trace: the same without the ground, which cannot shadow anything a
    // camera sees (the ground's slopes stay far below the sun's elevation; what lies under it
    // is hidden), so the rays from the ground that fill most frames leave the scene without
    // walking the ground's BVH. The subject and rocks are instanced in a static scene of their
    // own (Embree reads the subject's arrays, shared as in `staticScene`, so only a BVH is
    // added); the seaweed and bubbles are the same geometries as in `scene`. Large subjects
    // (kLargeModelTriangles) trace shadows in `scene`, so as not to hold a second BVH.
    embree::Scene shadowStatic;
    embree::Scene shadowScene;
    RTCScene shadowTarget() const { return shadowScene ? shadowScene.get() : scene.get(); }
    // Hits in the instanced static scene, and hits on the top scene's own (animated) geometry.
    std::array<std::vector<GeometryInfo>, 2> geometries;
    static constexpr unsigned kStaticInstance = 0, kAnimatedInstance = 1;
    unsigned seaweedGeometry = RTC_INVALID_GEOMETRY_ID;
    unsigned bubbleGeometry = RTC_INVALID_GEOMETRY_ID;
    TriangleMesh seaweedMesh;
    TriangleMesh bubbleMesh;

    glm::dvec3 sun{0.0, 1.0, 0.0};
    std::array<glm::dvec3, kClearanceRays> clearanceDirections{};

    Impl(SceneSettings s, Model m, double scale)
        : settings(std::move(s)), subject(std::move(m)), environment(settings, scale) {}

    Status buildEmbree(RayIsa isa);
    // `shared`: Embree reads the mesh's arrays, which must outlive the scene unchanged.
    RTCGeometry newTriangles(const TriangleMesh& mesh, bool shared);
    unsigned attachTriangles(RTCScene target, unsigned instance, const TriangleMesh& mesh,
                             ObjectId id, int material, bool shared = false);
    void attachInstance(RTCScene instanced, RTCScene target);
    // What a hit is: the instance id tells the static geometry from the animated.
    const GeometryInfo* geometryOf(unsigned instId, unsigned geomId) const {
        const auto& table =
            geometries[instId == RTC_INVALID_GEOMETRY_ID ? kAnimatedInstance : kStaticInstance];
        return geomId < table.size() ? &table[geomId] : nullptr;
    }
    Status poseAnimated();

    // The camera set-up every packet of one render shares.
    struct View {
        glm::dvec3 origin{0.0};
        glm::dmat3 eyeFromWorld{1.0};
        // Primary directions in single precision, as Embree takes them: image point (px, py)
        // (pixels from the top left corner) looks along right * (px * sx - ax) +
        // up * (ay - py * sy) - back, normalized.
        glm::vec3 right{1, 0, 0}, up{0, 1, 0}, back{0, 0, 1};
        float sx = 0, sy = 0, ax = 0, ay = 0;
        // The angle one pixel spans at the image centre: a ray's footprint at distance t is
        // about t * pixelAngle wide (before the surface's slant).
        double pixelAngle = 0.0;
        float shadowBias = 0.0f;
    };
    View view(const CameraPose& pose, const RenderOptions& options) const;

    // A refinement sample's way to its pixel's centre: the step there (in pixels, x to the
    // right, y down) and the depth at which the first pass's centre sample hit.
    // `memo`: the pixel's texture colour read so far at its centre, and the mesh it was read
    // on; a pixel's later samples on that mesh reuse it (they would read the same box).
    struct TextureMemo {
        const TriangleMesh* mesh = nullptr;
        glm::dvec4 colour{1.0};
    };
    struct PixelCentre {
        glm::vec2 step{0.0f};
        float depth = 0.0f;
        ObjectId id = kIdNothing;  // what the centre ray saw
        TextureMemo* memo = nullptr;
    };
    // The surface seen by a lane; the material (albedo, shading normal) only when asked for,
    // with textures and patterns filtered over the footprint of a ray spreading `spread`
    // radians. With `toCentre`, textures are read as multisampling reads them: over the whole
    // pixel's footprint, centred where the pixel's centre falls on the sample's surface, so that
    // every sample of a pixel on one textured surface reads the same filtered colour and the
    // samples measure only which surfaces the pixel covers (where the centre ray saw another
    // surface, the sample's own share, around the sample).
    void surface(const View& camera, const RTCRayHit8& rh, int lane, bool withMaterial,
                 double spread, const PixelCentre* toCentre, SurfaceHit& out) const;
    // The same for every valid lane of a packet (toCentre: one step a lane, or none); the
    // seafloor's sand is shaded for all its lanes at once.
    void surfaces(const View& v, const RTCRayHit8& rh, const int* valid, bool withMaterial,
                  double spread, std::array<SurfaceHit, kPacket>& hits,
                  const PixelCentre* toCentre = nullptr) const;
    glm::dvec3 background(const glm::dvec3& direction) const;
    // The colour of one lane's sample in the studio (`visibility`: 0 in the sun's shadow, else
    // 1); shadeUnderwater shades a packet's lanes in the underwater environment.
    glm::dvec3 shadeStudio(const SurfaceHit& hit, const glm::dvec3& direction,
                           double visibility) const;
    // Primary rays through the image points (px[l], py[l]) of the valid lanes.
    void castPrimary(const View& v, const float* px, const float* py, const int* valid,
                     RTCIntersectContext& context, RayHitPacket& packet,
                     std::array<glm::dvec3, kPacket>& directions) const;
    // Shadow rays and shading of the valid lanes' hits.
    void shadeLanes(const View& v, const std::array<SurfaceHit, kPacket>& hits,
                    const std::array<glm::dvec3, kPacket>& directions, const int* valid,
                    RTCIntersectContext& context, std::array<glm::dvec3, kPacket>& colours) const;
    // The colours of a packet's valid lanes in the underwater environment, all at once: sun
    // light through the water with its caustics and the shadow's softening with depth, the
    // ambient light, the bubbles' rims, and the fog towards the background.
    void shadeUnderwater(const std::array<SurfaceHit, kPacket>& hits,
                         const std::array<glm::dvec3, kPacket>& directions, const int* valid,
                         const std::array<double, kPacket>& visibility,
                         std::array<glm::dvec3, kPacket>& colours) const;
    // Writes the depth, id and eye-space normal of a pixel's first sample.
    static void writeAovs(const View& v, const SurfaceHit& hit, std::size_t pixel,
                          ImageBuffers& out);
    // The ids, depths and normals of one tile without shading (one sample a pixel): all its
    // (marked) packets are traced first and their hits read after, so that the fetches of the
    // hit triangles' indices and normals, prefetched as each packet returns, overlap the tracing
    // of the packets after it instead of stalling one lane at a time. The same pixels as
    // renderTile would write. Returns the primary rays traced.
    std::uint64_t aovTile(const View& v, int width, int x0, int y0, int x1, int y1,
                          const PacketMask* mask, ImageBuffers& out) const;
    // The pixels [x0, x1) x [y0, y1) of one tile, options.spp samples each; with a mask, only
    // its marked packets. Returns the primary rays traced.
    std::uint64_t renderTile(const View& v, const RenderOptions& options, int x0, int y0, int x1,
                             int y1, const PacketMask* mask, ImageBuffers& out) const;
    // Adaptive sampling, after one sample a pixel: marks the pixels of rows [y0, y1) that
    // differ from a neighbour (object id, depth, colour).
    // `srgb`: the image as 8-bit sRGB, `inverseDepth`: 1 / depth (0 on open water).
    void markRefinement(const ImageBuffers& image, const AdaptiveSampling& rules,
                        const std::vector<std::uint8_t>& srgb,
                        const std::vector<float>& inverseDepth, std::vector<std::uint8_t>& marks,
                        int y0, int y1) const;
    // More samples in the marked pixels of one tile: a second stage for all of them, the rest
    // up to options.spp where the second stage's samples disagree. Returns the rays traced.
    std::uint64_t refineTile(const View& v, const RenderOptions& options,
                             const AdaptiveSampling& rules, int x0, int y0, int x1, int y1,
                             const std::vector<std::uint8_t>& marks, ImageBuffers& out) const;
    // The mip pyramids of the subject's textures (indexed as Model::textures).
    std::vector<MipTexture> mips;
};

namespace {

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

RTCGeometry RenderScene::Impl::newTriangles(const TriangleMesh& mesh, bool shared) {
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    // Shared, Embree reads the mesh's own arrays instead of copies (18 bytes a triangle fewer
    // on a closed mesh). It loads a vertex with one 16-byte load, so the vertex array needs
    // capacity for one more float after the last vertex (buildEmbree sees to it).
    setGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, mesh.positions,
                      shared && mesh.positions.capacity() > mesh.positions.size());
    setGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT3, mesh.triangles, shared);
    rtcCommitGeometry(g);
    return g;
}

unsigned RenderScene::Impl::attachTriangles(RTCScene target, unsigned instance,
                                            const TriangleMesh& mesh, ObjectId id, int material,
                                            bool shared) {
    RTCGeometry g = newTriangles(mesh, shared);
    const unsigned geomId = rtcAttachGeometry(target, g);
    rtcReleaseGeometry(g);  // the scene holds the reference now
    auto& table = geometries[instance];
    if (table.size() <= geomId) table.resize(geomId + 1);
    table[geomId] = {id, &mesh, material};
    return geomId;
}

void RenderScene::Impl::attachInstance(RTCScene instanced, RTCScene target) {
    RTCGeometry instance = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, instanced);
    const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
    rtcCommitGeometry(instance);
    rtcAttachGeometry(target, instance);
    rtcReleaseGeometry(instance);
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

Status RenderScene::Impl::buildEmbree(RayIsa isa) {
    // One ISA per render: kernels of different widths disagree on a few edge pixels. AVX-512 is
    // never used, so machines with and without it agree (README "Mixed CPUs").
    if (!cpuSupports(isa)) {
        return Error::badInput(std::string("Embree: this CPU cannot run the ") + rayIsaName(isa) +
                               " kernels");
    }
    const std::string config = std::string("max_isa=") + rayIsaName(isa) + ",verbose=0";
    device = embree::Device(rtcNewDevice(config.c_str()));
    if (!device) {
        return Error::runtime("Embree: could not create a device (" +
                              std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    const bool wide = rtcGetDeviceProperty(device.get(), RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED);
    if (wide != (isa == RayIsa::avx || isa == RayIsa::avx2)) {
        return Error::runtime(std::string("Embree: did not select the ") + rayIsaName(isa) +
                              " kernels");
    }
    rtcSetDeviceErrorFunction(device.get(), embree::recordError, &errors);
    staticScene = embree::Scene(rtcNewScene(device.get()));
    // Large subjects get a quicker build without spatial splits (BENCHMARKS.md "Large
    // models"; RTC_SCENE_FLAG_COMPACT would save 50 bytes a triangle but slow the rays by a
    // third). Both builds give the same BVH on any thread count.
    const bool large = subject.triangleCount() >= kLargeModelTriangles;
    rtcSetSceneBuildQuality(staticScene.get(),
                            large ? kLargeModelBuildQuality : RTC_BUILD_QUALITY_HIGH);
    scene = embree::Scene(rtcNewScene(device.get()));

    for (TriangleMesh& mesh : subject.meshes) {
        if (!mesh.triangles.empty()) {
            // Room for Embree's 16-byte load of the last vertex (attachTriangles).
            if (mesh.positions.capacity() == mesh.positions.size()) {
                mesh.positions.reserve(mesh.positions.size() + 1);
            }
            attachTriangles(staticScene.get(), kStaticInstance, mesh, kIdSubject, mesh.material,
                            true);
        }
    }
    groundMesh = environment.ground().mesh();
    attachTriangles(staticScene.get(), kStaticInstance, groundMesh, kIdSeafloor, -1);
    if (!environment.rocks().triangles.empty()) {
        attachTriangles(staticScene.get(), kStaticInstance, environment.rocks(), kIdRocks, -1);
    }
    rtcCommitScene(staticScene.get());
    attachInstance(staticScene.get(), scene.get());
    if (!large) {
        shadowStatic = embree::Scene(rtcNewScene(device.get()));
        rtcSetSceneBuildQuality(shadowStatic.get(), RTC_BUILD_QUALITY_HIGH);
        shadowScene = embree::Scene(rtcNewScene(device.get()));
        for (const TriangleMesh& mesh : subject.meshes) {
            if (mesh.triangles.empty()) continue;
            RTCGeometry g = newTriangles(mesh, true);
            rtcAttachGeometry(shadowStatic.get(), g);
            rtcReleaseGeometry(g);
        }
        if (!environment.rocks().triangles.empty()) {
            RTCGeometry g = newTriangles(environment.rocks(), false);
            rtcAttachGeometry(shadowStatic.get(), g);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(shadowStatic.get());
        attachInstance(shadowStatic.get(), shadowScene.get());
    }

    // The top scene is rebuilt for every t: a fast build of some 20k triangles.
    environment.seaweedMesh(time, seaweedMesh);
    environment.bubbleMesh(time, bubbleMesh);
    if (!seaweedMesh.triangles.empty()) {
        seaweedGeometry =
            attachTriangles(scene.get(), kAnimatedInstance, seaweedMesh, kIdSeaweed, -1);
        if (shadowScene)
            rtcAttachGeometry(shadowScene.get(), rtcGetGeometry(scene.get(), seaweedGeometry));
    }
    if (!bubbleMesh.triangles.empty()) {
        bubbleGeometry =
            attachTriangles(scene.get(), kAnimatedInstance, bubbleMesh, kIdBubbles, -1);
        if (shadowScene)
            rtcAttachGeometry(shadowScene.get(), rtcGetGeometry(scene.get(), bubbleGeometry));
    }
    return poseAnimated();
}

Status RenderScene::Impl::poseAnimated() {
    const auto update = [&](unsigned geomId, const TriangleMesh& mesh) {
        if (geomId == RTC_INVALID_GEOMETRY_ID) return;
        RTCGeometry g = rtcGetGeometry(scene.get(), geomId);
        auto* dst = static_cast<glm::vec3*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
        std::copy(mesh.positions.begin(), mesh.positions.end(), dst);
        rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
        rtcCommitGeometry(g);
    };
    if (seaweedGeometry != RTC_INVALID_GEOMETRY_ID || bubbleGeometry != RTC_INVALID_GEOMETRY_ID) {
        environment.seaweedMesh(time, seaweedMesh);
        environment.bubbleMesh(time, bubbleMesh);
        update(seaweedGeometry, seaweedMesh);
        update(bubbleGeometry, bubbleMesh);
    }
    rtcCommitScene(scene.get());
    if (shadowScene) rtcCommitScene(shadowScene.get());
    // The error callback records the first failure (an allocation in the rebuild, say); it is
    // reported here rather than thrown through Embree.
    if (errors.code != RTC_ERROR_NONE) return Error::runtime("Embree: " + errors.message);
    return Status::success();
}

namespace {
// The sides of a primary ray's footprint on a surface's plane (unit normal `n`), at `distance`
// along `d`: where the rays through the neighbouring image points `spread` (a pixel's, or a
// sample's share of it) to the right and below meet the plane. A primary direction is
// (right ex + up ey - back) / |D|, whose derivative along the image is right (or up) times the
// pixel step / |D|, with 1 / |D| = -d.back; moving the ray's end along d onto the plane takes
// out its component along the normal.
inline std::pair<glm::dvec3, glm::dvec3> footprintSides(const RenderScene::Impl::View& v,
                                                        double spread, const glm::dvec3& d,
                                                        const glm::dvec3& n, double distance) {
    const double step = spread * -glm::dot(d, glm::dvec3(v.back));
    double nd = glm::dot(n, d);
    nd = nd < 0.0 ? std::min(nd, -1e-3) : std::max(nd, 1e-3);
    const double inverse = distance / nd;
    const auto onPlane = [&](const glm::dvec3& side) {
        return distance * side - d * (glm::dot(n, side) * inverse);
    };
    return {onPlane(glm::dvec3(v.right) * step), onPlane(glm::dvec3(v.up) * step)};
}
}  // namespace

void RenderScene::Impl::surface(const View& camera, const RTCRayHit8& rh, int lane,
                                bool withMaterial, double spread, const PixelCentre* toCentre,
                                SurfaceHit& s) const {
    // Every field a reader may look at is written here: `s` is reused from lane to lane, and
    // zeroing the whole struct for every sample cost more than the rest of this function.
    s.sand = false;
    const unsigned geomId = rh.hit.geomID[lane];
    const GeometryInfo* found = geometryOf(rh.hit.instID[0][lane], geomId);
    if (geomId == RTC_INVALID_GEOMETRY_ID || !found) {
        s.hit = false;
        s.distance = kInfinity;
        s.id = kIdNothing;
        s.subject = 0;
        return;
    }
    const GeometryInfo& info = *found;
    s.hit = true;
    s.distance = rh.ray.tfar[lane];
    s.id = info.id;
    s.subject = info.id == kIdSubject ? std::uint8_t(info.mesh->subject + 1) : std::uint8_t(0);
    const glm::dvec3 origin{rh.ray.org_x[lane], rh.ray.org_y[lane], rh.ray.org_z[lane]};
    const glm::dvec3 direction{rh.ray.dir_x[lane], rh.ray.dir_y[lane], rh.ray.dir_z[lane]};
    s.position = origin + double(s.distance) * direction;
    const unsigned prim = rh.hit.primID[lane];
    const float u = rh.hit.u[lane], v = rh.hit.v[lane];

    const TriangleMesh& mesh = *info.mesh;
    const glm::uvec3 tri = mesh.triangles[prim];
    const float w = 1.0f - u - v;
    // The corners are read only where they are needed (no normals, or a texture footprint): on
    // a model larger than the caches each array read is a miss of its own.
    const auto corners = [&] {
        return std::array<glm::vec3, 3>{mesh.positions[tri.x], mesh.positions[tri.y],
                                        mesh.positions[tri.z]};
    };
    glm::dvec3 n;
    if (mesh.normals.empty()) {
        const auto [p0, p1, p2] = corners();
        n = glm::dvec3(glm::cross(p1 - p0, p2 - p0));
    } else {
        n = glm::dvec3(w * mesh.normals[tri.x] + u * mesh.normals[tri.y] + v * mesh.normals[tri.z]);
    }
    const double len = glm::length(n);
    s.normal = len > 0.0 ? n * (1.0 / len) : glm::dvec3(0.0, 1.0, 0.0);
    s.shadingNormal = s.normal;
    if (!withMaterial) return;

    glm::dvec3 albedo{0.7};
    // The ray's width at the hit, across the ray; surfaces() widens it by the slant, eight
    // lanes at once.
    s.footprint = double(s.distance) * spread;
    s.slant = float(std::max(std::abs(glm::dot(s.normal, direction)), 1e-3));
    if (info.id == kIdSeafloor) {
        if (environment.underwater()) {
            s.sand = true;  // surfaces() shades the packet's sand together
        } else {
            albedo = settings.studio.groundColor;
        }
    } else {
        glm::dvec4 color{1.0};
        if (!mesh.colors.empty()) {
            color = glm::dvec4(w * mesh.colors[tri.x] + u * mesh.colors[tri.y] +
                               v * mesh.colors[tri.z]);
        }
        if (info.material >= 0 && info.material < int(subject.materials.size())) {
            const Material& material = subject.materials[info.material];
            color *= glm::dvec4(material.baseColorFactor);
            if (material.baseColorTexture >= 0 && material.baseColorTexture < int(mips.size()) &&
                !mesh.uvs.empty()) {
                const MipTexture& texture = mips[std::size_t(material.baseColorTexture)];
                const auto [p0, p1, p2] = corners();
                const glm::vec2 t0 = mesh.uvs[tri.x], t1 = mesh.uvs[tri.y], t2 = mesh.uvs[tri.z];
                // The footprint's sides on the triangle's plane, as barycentric steps along
                // its edges (least squares: the sides lie in the plane), then in uv.
                const glm::dvec3 e1 = glm::dvec3(p1 - p0), e2 = glm::dvec3(p2 - p0);
                const glm::dvec3 plane = glm::cross(e1, e2);
                const double planeLength = glm::length(plane);
                const auto [sideX, sideY] =
                    footprintSides(camera, toCentre ? camera.pixelAngle : spread, direction,
                                   planeLength > 0.0 ? plane / planeLength : s.normal, s.distance);
                const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
                const double det = g11 * g22 - g12 * g12;
                glm::vec2 uv = w * t0 + u * t1 + v * t2, uvX{0.0f}, uvY{0.0f};
                bool centred = false, memoised = false;
                if (det > 0.0) {
                    const glm::dvec2 d1 = t1 - t0, d2 = t2 - t0;
                    const auto barycentric = [&](const glm::dvec3& side) {
                        const double r1 = glm::dot(e1, side), r2 = glm::dot(e2, side);
                        return glm::dvec2((g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det);
                    };
                    const glm::dvec2 bx = barycentric(sideX), by = barycentric(sideY);
                    uvX = glm::vec2(bx.x * d1 + bx.y * d2);
                    uvY = glm::vec2(by.x * d1 + by.y * d2);
                    if (toCentre) {
                        // The pixel's centre on the triangle's plane (sideY points up the
                        // image, the step's y down), where the centre ray saw this surface (at
                        // the depth the first pass found there): a surface seen in part of the
                        // pixel only is read where the sample is, over its share.
                        const glm::dvec3 offCentre =
                            double(toCentre->step.x) * sideX - double(toCentre->step.y) * sideY;
                        const double centreDistance = glm::length(s.position + offCentre - origin);
                        const bool onCentre = toCentre->id == info.id &&
                                              std::abs(centreDistance - double(toCentre->depth)) <
                                                  0.02 * centreDistance;
                        // The centre in this triangle's barycentrics: outside it (by more than
                        // a little), on another triangle, whose uv may be another part of the
                        // texture (a seam).
                        const glm::dvec2 c = glm::dvec2(u, v) + double(toCentre->step.x) * bx -
                                             double(toCentre->step.y) * by;
                        constexpr double kSlack = 0.25;
                        const bool inside =
                            c.x > -kSlack && c.y > -kSlack && c.x + c.y < 1.0 + kSlack;
                        if (onCentre && toCentre->memo && toCentre->memo->mesh == &mesh) {
                            memoised = true;  // an earlier sample of the pixel read it
                        } else if (onCentre && inside) {
                            centred = true;
                            uv = glm::vec2(glm::dvec2(t0) + c.x * d1 + c.y * d2);
                        } else {
                            const double share = spread / camera.pixelAngle;
                            uvX *= float(share);
                            uvY *= float(share);
                        }
                    }
                }
                if (memoised) {
                    color *= toCentre->memo->colour;
                } else {
                    const glm::dvec4 texel(texture.sample(uv, uvX, uvY));
                    if (centred && toCentre->memo) *toCentre->memo = {&mesh, texel};
                    color *= texel;
                }
            }
        }
        albedo = glm::dvec3(color);
    }
    s.albedo = albedo;
}

FLYPATH_SIMD_CLONES void RenderScene::Impl::surfaces(const View& v, const RTCRayHit8& rh,
                                                     const int* valid, bool withMaterial,
                                                     double spread,
                                                     std::array<SurfaceHit, kPacket>& hits,
                                                     const PixelCentre* toCentre) const {
    for (int lane = 0; lane < kPacket; ++lane) {
        if (valid[lane]) {
            surface(v, rh, lane, withMaterial, spread, toCentre ? &toCentre[lane] : nullptr,
                    hits[lane]);
        }
    }
    if (!withMaterial) return;
    {
        // The footprint on the surface: wider by 1 / sqrt(|n.d|) at a slant.
        using namespace fastmath;
        alignas(32) float across[kPacket], slant[kPacket];
        for (int lane = 0; lane < kPacket; ++lane) {
            const bool used = valid[lane] && hits[lane].hit;
            across[lane] = used ? float(hits[lane].footprint) : 0.0f;
            slant[lane] = used ? hits[lane].slant : 1.0f;
        }
        const f8 footprint = load8(across) / fastmath::sqrt(load8(slant));
        for (int lane = 0; lane < kPacket; ++lane) {
            if (valid[lane] && hits[lane].hit) hits[lane].footprint = double(footprint[lane]);
        }
    }
    std::array<Environment::SandQuery, kPacket> queries;
    std::array<int, kPacket> lanes{};
    int count = 0;
    for (int lane = 0; lane < kPacket; ++lane) {
        if (!valid[lane]) continue;
        SurfaceHit& hit = hits[lane];
        if (!hit.sand) continue;
        const glm::dvec3 d{rh.ray.dir_x[lane], rh.ray.dir_y[lane], rh.ray.dir_z[lane]};
        const auto [sideX, sideY] = footprintSides(v, spread, d, hit.normal, hit.distance);
        queries[std::size_t(count)] = {hit.position.x, hit.position.z, hit.normal,
                                       sideX,          sideY,          hit.footprint};
        lanes[std::size_t(count++)] = lane;
    }
    if (count == 0) return;
    std::array<Environment::Sand, kPacket> sand;
    environment.sand(queries.data(), count, sand.data());
    for (int i = 0; i < count; ++i) {
        SurfaceHit& hit = hits[std::size_t(lanes[std::size_t(i)])];
        hit.albedo = sand[std::size_t(i)].albedo;
        hit.shadingNormal = sand[std::size_t(i)].normal;
        hit.sand = false;
    }
}

glm::dvec3 RenderScene::Impl::background(const glm::dvec3& direction) const {
    if (environment.underwater()) {
        const UnderwaterSettings& water = settings.underwater;
        // Brighter towards the surface, darker into the depths.
        const double up = std::clamp(direction.y, -1.0, 1.0);
        const double glow = up > 0.0 ? up * std::sqrt(up) : 0.0;
        return water.waterColor * (0.75 + 0.45 * up) + glow * glm::dvec3(0.10, 0.22, 0.22);
    }
    const StudioSettings& studio = settings.studio;
    const double t = std::clamp(direction.y, 0.0, 1.0);
    return glm::mix(glm::dvec3(0.92, 0.93, 0.95), studio.skyColor, std::sqrt(t));
}

glm::dvec3 RenderScene::Impl::shadeStudio(const SurfaceHit& hit, const glm::dvec3& direction,
                                          double visibility) const {
    if (!hit.hit) return background(direction);
    // Thin plates are seen from both sides: light the side of the surface that faces the
    // viewer (as shadeLanes and shadeUnderwater do).
    const glm::dvec3 n =
        glm::dot(hit.normal, direction) > 0.0 ? -hit.shadingNormal : hit.shadingNormal;
    const StudioSettings& studio = settings.studio;
    const glm::dvec3 ambient =
        studio.ambient * glm::mix(studio.groundColor, studio.skyColor, 0.5 + 0.5 * n.y);
    const double direct = studio.sunIntensity * std::max(0.0, glm::dot(n, sun)) * visibility;
    return hit.albedo * (ambient + glm::dvec3(direct));
}

RenderScene::Impl::View RenderScene::Impl::view(const CameraPose& pose,
                                                const RenderOptions& options) const {
    View v;
    v.origin = pose.position;
    v.eyeFromWorld = eyeFromWorld(pose);
    const glm::dmat3 worldFromEye = glm::transpose(v.eyeFromWorld);
    v.right = glm::vec3(worldFromEye[0]);
    v.up = glm::vec3(worldFromEye[1]);
    v.back = glm::vec3(worldFromEye[2]);
    const double tanHalf = std::tan(glm::radians(pose.fovDeg) * 0.5);
    const double aspect = double(options.width) / double(options.height);
    v.sx = float(2.0 * tanHalf * aspect / options.width);
    v.sy = float(2.0 * tanHalf / options.height);
    v.ax = float(tanHalf * aspect);
    v.ay = float(tanHalf);
    v.pixelAngle = 2.0 * tanHalf / options.height;
    v.shadowBias = float(1e-3 * environment.scale());
    return v;
}

void RenderScene::Impl::castPrimary(const View& v, const float* px, const float* py,
                                    const int* valid, RTCIntersectContext& context,
                                    RayHitPacket& packet,
                                    std::array<glm::dvec3, kPacket>& directions) const {
    for (int lane = 0; lane < kPacket; ++lane) {
        const float ex = px[lane] * v.sx - v.ax;
        const float ey = v.ay - py[lane] * v.sy;
        glm::vec3 d = v.right * ex + v.up * ey - v.back;
        d *= 1.0f / std::sqrt(glm::dot(d, d));
        directions[lane] = glm::dvec3(d);
        setRay(packet, lane, v.origin, directions[lane], kInfinity);
    }
    // valid is not const in Embree's signature but is only read.
    rtcIntersect8(const_cast<int*>(valid), scene.get(), &context, &packet.rh);
}

FLYPATH_SIMD_CLONES void RenderScene::Impl::shadeLanes(
    const View& v, const std::array<SurfaceHit, kPacket>& hits,
    const std::array<glm::dvec3, kPacket>& directions, const int* valid,
    RTCIntersectContext& context, std::array<glm::dvec3, kPacket>& colours) const {
    // Shadow rays toward the sun from every lit surface.
    alignas(32) int shadowValid[kPacket];
    RayPacket shadow;
    for (int lane = 0; lane < kPacket; ++lane) {
        // Unused lanes hold a finite, empty ray (tnear > tfar): without 8-wide kernels (SSE)
        // Embree traces the packet as a stream, which ignores the valid mask and skips only
        // such rays.
        shadowValid[lane] = 0;
        shadow.r.org_x[lane] = shadow.r.org_y[lane] = shadow.r.org_z[lane] = 0.0f;
        shadow.r.dir_x[lane] = shadow.r.dir_y[lane] = 0.0f;
        shadow.r.dir_z[lane] = 1.0f;
        shadow.r.tnear[lane] = 1.0f;
        shadow.r.tfar[lane] = 0.0f;
        shadow.r.time[lane] = 0.0f;
        shadow.r.mask[lane] = 0xFFFFFFFFu;
        shadow.r.id[lane] = unsigned(lane);
        shadow.r.flags[lane] = 0;
        if (!valid[lane] || !hits[lane].hit) continue;
        // The side the viewer sees is the surface's (as in shadeUnderwater).
        const glm::dvec3& sn = hits[lane].shadingNormal;
        const glm::dvec3 n = glm::dot(hits[lane].normal, directions[lane]) > 0.0 ? -sn : sn;
        if (glm::dot(n, sun) <= 0.0) continue;
        shadowValid[lane] = -1;
        const glm::dvec3 origin = hits[lane].position + double(v.shadowBias) * n;
        shadow.r.org_x[lane] = float(origin.x);
        shadow.r.org_y[lane] = float(origin.y);
        shadow.r.org_z[lane] = float(origin.z);
        shadow.r.dir_x[lane] = float(sun.x);
        shadow.r.dir_y[lane] = float(sun.y);
        shadow.r.dir_z[lane] = float(sun.z);
        shadow.r.tnear[lane] = v.shadowBias;
        shadow.r.tfar[lane] = kInfinity;
    }
    rtcOccluded8(shadowValid, shadowTarget(), &context, &shadow.r);
    std::array<double, kPacket> visibility{};
    for (int lane = 0; lane < kPacket; ++lane) {
        visibility[std::size_t(lane)] = shadowValid[lane] && shadow.r.tfar[lane] < 0.0f ? 0.0 : 1.0;
    }
    if (environment.underwater()) {
        shadeUnderwater(hits, directions, valid, visibility, colours);
        return;
    }
    for (int lane = 0; lane < kPacket; ++lane) {
        if (!valid[lane]) continue;
        colours[lane] = shadeStudio(hits[lane], directions[lane], visibility[std::size_t(lane)]);
    }
}

FLYPATH_SIMD_CLONES void RenderScene::Impl::shadeUnderwater(
    const std::array<SurfaceHit, kPacket>& hits, const std::array<glm::dvec3, kPacket>& directions,
    const int* valid, const std::array<double, kPacket>& visibility,
    std::array<glm::dvec3, kPacket>& colours) const {
    using namespace fastmath;
    // The caustics' light on every lane's hit, the packet at once.
    std::array<double, kPacket> x{}, z{}, footprint{};
    std::array<int, kPacket> lanes{};
    int count = 0;
    for (int lane = 0; lane < kPacket; ++lane) {
        if (!valid[lane] || !hits[lane].hit) continue;
        x[std::size_t(count)] = hits[lane].position.x;
        z[std::size_t(count)] = hits[lane].position.z;
        footprint[std::size_t(count)] = hits[lane].footprint;
        lanes[std::size_t(count++)] = lane;
    }
    std::array<double, kPacket> light{};
    if (count > 0) {
        environment.caustics(x.data(), z.data(), time, footprint.data(), count, light.data());
    }
    // Then the light and the water for eight lanes at once, in single precision.
    enum { kDx, kDy, kDz, kNx, kNy, kNz, kAr, kAg, kAb, kY, kDistance, kVisibility, kCaustic };
    alignas(32) float in[13][kPacket] = {};
    alignas(32) std::int32_t hitMask[kPacket] = {}, bubbleMask[kPacket] = {},
                             backMask[kPacket] = {};
    for (int lane = 0; lane < kPacket; ++lane) {
        const SurfaceHit& h = hits[lane];
        const glm::dvec3& d = directions[lane];
        in[kDx][lane] = float(d.x);
        in[kDy][lane] = float(d.y);
        in[kDz][lane] = float(d.z);
        if (!valid[lane] || !h.hit) continue;
        hitMask[lane] = -1;
        bubbleMask[lane] = h.id == kIdBubbles ? -1 : 0;
        backMask[lane] = glm::dot(h.normal, d) > 0.0 ? -1 : 0;
        in[kNx][lane] = float(h.shadingNormal.x);
        in[kNy][lane] = float(h.shadingNormal.y);
        in[kNz][lane] = float(h.shadingNormal.z);
        in[kAr][lane] = float(h.albedo.r);
        in[kAg][lane] = float(h.albedo.g);
        in[kAb][lane] = float(h.albedo.b);
        in[kY][lane] = float(h.position.y);
        in[kDistance][lane] = h.distance;
        in[kVisibility][lane] = float(visibility[std::size_t(lane)]);
    }
    for (int i = 0; i < count; ++i)
        in[kCaustic][lanes[std::size_t(i)]] = float(light[std::size_t(i)]);
    const UnderwaterSettings& water = settings.underwater;
    const f8 dx = load8(in[kDx]), dy = load8(in[kDy]), dz = load8(in[kDz]);
    // Thin plates are seen from both sides: light the side that faces the viewer. That side is
    // the surface's, not its shading normal's: a ripple's lee side, tilted away from a viewer
    // who looks along the seafloor, is still the seafloor's top, and lit as such (so that one
    // filtered sample there is lit as the pixel's many samples are on average).
    f8 nx = load8(in[kNx]), ny = load8(in[kNy]), nz = load8(in[kNz]);
    const i8 back = load8i(backMask);
    nx = select(back, -nx, nx);
    ny = select(back, -ny, ny);
    nz = select(back, -nz, nz);
    const f8 ndl = max(splat(0.0f), nx * splat(float(sun.x)) + ny * splat(float(sun.y)) +
                                        nz * splat(float(sun.z)));
    // Depth below the surface in reference units (README "Bring your own model"); light loses
    // red first on its way down, and shadows soften with depth as light scatters.
    const float inverseScale = float(1.0 / environment.scale());
    const f8 depth =
        max(splat(0.0f), splat(float(water.surfaceHeight)) - load8(in[kY]) * splat(inverseScale));
    const f8 shadowStrength = fastmath::exp(-depth * splat(float(1.0 / water.shadowFadeDepth)));
    const f8 shadow = splat(1.0f) - shadowStrength * (splat(1.0f) - load8(in[kVisibility]));
    const f8 direct = splat(float(water.sunIntensity)) * ndl * shadow * load8(in[kCaustic]);
    const f8 ambient = splat(float(water.ambient)) * (splat(0.55f) + splat(0.45f) * ny);
    const f8 rim = splat(1.0f) - fastmath::abs(nx * dx + ny * dy + nz * dz);
    const f8 distance = load8(in[kDistance]) * splat(inverseScale);
    // The background: brighter towards the surface, darker into the depths.
    const f8 up = min(max(dy, splat(-1.0f)), splat(1.0f));
    const f8 upper = max(up, splat(0.0f));
    const f8 glow = upper * fastmath::sqrt(upper);
    const double sunTint[3] = {1.0, 0.97, 0.90}, rimTint[3] = {0.5, 0.6, 0.6},
                 glowTint[3] = {0.10, 0.22, 0.22};
    f8 out[3];
    for (int c = 0; c < 3; ++c) {
        const f8 throughWater = fastmath::exp(-depth * splat(float(water.absorption[c])));
        f8 color = load8(in[kAr + c]) * (ambient * splat(float(water.waterColor[c] * 1.6 + 0.12)) +
                                         direct * throughWater * splat(float(sunTint[c])));
        color += f8(i8(splat(float(rimTint[c])) * rim * rim) & load8i(bubbleMask));
        const f8 transmittance =
            fastmath::exp(-distance * splat(float(water.fogDensity + water.absorption[c])));
        const f8 background =
            splat(float(water.waterColor[c])) * (splat(0.75f) + splat(0.45f) * up) +
            glow * splat(float(glowTint[c]));
        out[c] =
            select(load8i(hitMask),
                   color * transmittance + background * (splat(1.0f) - transmittance), background);
    }
    for (int lane = 0; lane < kPacket; ++lane) {
        if (valid[lane]) colours[lane] = {out[0][lane], out[1][lane], out[2][lane]};
    }
}

void RenderScene::Impl::writeAovs(const View& v, const SurfaceHit& hit, std::size_t pixel,
                                  ImageBuffers& out) {
    out.depth[pixel] = hit.hit ? hit.distance : kInfinity;
    out.id[pixel] = hit.id;
    out.subject[pixel] = hit.subject;
    const glm::dvec3 n = hit.hit ? v.eyeFromWorld * hit.normal : glm::dvec3(0.0);
    out.normal[3 * pixel + 0] = float(n.x);
    out.normal[3 * pixel + 1] = float(n.y);
    out.normal[3 * pixel + 2] = float(n.z);
}

std::uint64_t RenderScene::Impl::aovTile(const View& v, int width, int x0, int y0, int x1, int y1,
                                         const PacketMask* mask, ImageBuffers& out) const {
    static_assert(kTileWidth % kPacketWidth == 0 && kTileHeight % kPacketHeight == 0,
                  "a tile is a whole number of packets");
    constexpr int kTilePackets = (kTileWidth / kPacketWidth) * (kTileHeight / kPacketHeight);
    struct Traced {
        RayHitPacket packet;
        alignas(32) int valid[kPacket];
        int xs = 0, ys = 0;
    };
    std::array<Traced, kTilePackets> traced;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const glm::vec2 offset = pixelSampleOffset(0);
    std::uint64_t samples = 0;
    int count = 0;
    for (int ys = y0; ys < y1; ys += kPacketHeight) {
        for (int xs = x0; xs < x1; xs += kPacketWidth) {
            if (mask && !mask->traced(xs, ys)) continue;
            Traced& t = traced[std::size_t(count++)];
            t.xs = xs;
            t.ys = ys;
            float px[kPacket], py[kPacket];
            for (int lane = 0; lane < kPacket; ++lane) {
                const int x = xs + lane % kPacketWidth, y = ys + lane / kPacketWidth;
                const bool inside = x < x1 && y < y1;
                t.valid[lane] = inside ? -1 : 0;
                samples += inside ? 1 : 0;
                px[lane] = float(x) + offset.x;
                py[lane] = float(y) + offset.y;
            }
            std::array<glm::dvec3, kPacket> directions{};
            castPrimary(v, px, py, t.valid, context, t.packet, directions);
            const RTCRayHit8& rh = t.packet.rh;
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!t.valid[lane] || rh.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
                const GeometryInfo* info = geometryOf(rh.hit.instID[0][lane], rh.hit.geomID[lane]);
                if (info) __builtin_prefetch(&info->mesh->triangles[rh.hit.primID[lane]]);
            }
        }
    }
    // The hit triangles' indices are in cache (or on their way): fetch the vertex attributes
    // surface() reads.
    for (int i = 0; i < count; ++i) {
        const RTCRayHit8& rh = traced[std::size_t(i)].packet.rh;
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!traced[std::size_t(i)].valid[lane] ||
                rh.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) {
                continue;
            }
            const GeometryInfo* info = geometryOf(rh.hit.instID[0][lane], rh.hit.geomID[lane]);
            if (!info) continue;
            const TriangleMesh& mesh = *info->mesh;
            const glm::uvec3 tri = mesh.triangles[rh.hit.primID[lane]];
            const std::vector<glm::vec3>& attribute =
                mesh.normals.empty() ? mesh.positions : mesh.normals;
            for (unsigned vertex : {tri.x, tri.y, tri.z}) __builtin_prefetch(&attribute[vertex]);
        }
    }
    SurfaceHit hit;
    for (int i = 0; i < count; ++i) {
        const Traced& t = traced[std::size_t(i)];
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!t.valid[lane]) continue;
            const int x = t.xs + lane % kPacketWidth, y = t.ys + lane / kPacketWidth;
            surface(v, t.packet.rh, lane, false, v.pixelAngle, nullptr, hit);
            writeAovs(v, hit, std::size_t(y) * width + x, out);
        }
    }
    return samples;
}

std::uint64_t RenderScene::Impl::renderTile(const View& v, const RenderOptions& options, int x0,
                                            int y0, int x1, int y1, const PacketMask* mask,
                                            ImageBuffers& out) const {
    const bool shadeColor = options.shade && !options.castOnly;
    if (!shadeColor && !options.castOnly) {
        return aovTile(v, options.width, x0, y0, x1, y1, mask, out);
    }
    const int spp = shadeColor ? std::max(1, options.spp) : 1;
    RTCIntersectContext primaryContext;
    rtcInitIntersectContext(&primaryContext);
    primaryContext.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCIntersectContext shadowContext;
    rtcInitIntersectContext(&shadowContext);
    std::uint64_t samples = 0;
    // Each of the spp samples filters textures over its share of the pixel, so that their
    // average is the pixel's box filter, as one sample's lookup over the whole pixel is.
    const double spread = v.pixelAngle / std::sqrt(double(spp));
    std::array<SurfaceHit, kPacket> hits;  // reused by every packet (surface() sets them)

    for (int ys = y0; ys < y1; ys += kPacketHeight) {
        for (int xs = x0; xs < x1; xs += kPacketWidth) {
            if (mask && !mask->traced(xs, ys)) continue;
            // Lane l is pixel (xs + l % 4, ys + l / 4); lanes outside the image stay invalid.
            std::array<std::size_t, kPacket> pixels{};
            alignas(32) int valid[kPacket];
            for (int lane = 0; lane < kPacket; ++lane) {
                const int x = xs + lane % kPacketWidth, y = ys + lane / kPacketWidth;
                const bool inside = x < x1 && y < y1;
                valid[lane] = inside ? -1 : 0;
                pixels[lane] = inside ? std::size_t(y) * options.width + x : 0;
                samples += inside ? std::uint64_t(spp) : 0;
            }
            std::array<glm::dvec3, kPacket> accumulated{};
            for (int sample = 0; sample < spp; ++sample) {
                const glm::vec2 offset = pixelSampleOffset(sample);
                float px[kPacket], py[kPacket];
                for (int lane = 0; lane < kPacket; ++lane) {
                    px[lane] = float(xs + lane % kPacketWidth) + offset.x;
                    py[lane] = float(ys + lane / kPacketWidth) + offset.y;
                }
                RayHitPacket packet;
                std::array<glm::dvec3, kPacket> directions{};
                castPrimary(v, px, py, valid, primaryContext, packet, directions);

                if (options.castOnly) {
                    for (int lane = 0; lane < kPacket; ++lane) {
                        if (!valid[lane]) continue;
                        const std::size_t pixel = pixels[lane];
                        const unsigned geomId = packet.rh.hit.geomID[lane];
                        const GeometryInfo* info =
                            geomId == RTC_INVALID_GEOMETRY_ID
                                ? nullptr
                                : geometryOf(packet.rh.hit.instID[0][lane], geomId);
                        out.depth[pixel] = info ? packet.rh.ray.tfar[lane] : kInfinity;
                        out.id[pixel] = info ? info->id : kIdNothing;
                        out.subject[pixel] = info && info->id == kIdSubject
                                                 ? std::uint8_t(info->mesh->subject + 1)
                                                 : std::uint8_t(0);
                    }
                    continue;
                }
                surfaces(v, packet.rh, valid, shadeColor, spread, hits);

                if (sample == 0) {
                    for (int lane = 0; lane < kPacket; ++lane) {
                        if (valid[lane]) writeAovs(v, hits[lane], pixels[lane], out);
                    }
                }
                if (!shadeColor) continue;
                std::array<glm::dvec3, kPacket> colours{};
                shadeLanes(v, hits, directions, valid, shadowContext, colours);
                for (int lane = 0; lane < kPacket; ++lane) accumulated[lane] += colours[lane];
            }
            if (!shadeColor) continue;
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!valid[lane]) continue;
                const std::size_t pixel = pixels[lane];
                const glm::dvec3 c = accumulated[lane] / double(spp);
                out.color[4 * pixel + 0] = float(c.r);
                out.color[4 * pixel + 1] = float(c.g);
                out.color[4 * pixel + 2] = float(c.b);
                out.color[4 * pixel + 3] = 1.0f;
            }
        }
    }
    return samples;
}

namespace {

// Pixels are compared as the 8-bit sRGB values they are written as.
struct Srgb8 {
    std::uint8_t c[3];
};
Srgb8 toSrgb8(float r, float g, float b) {
    return {{linearToSrgb8Fast(r), linearToSrgb8Fast(g), linearToSrgb8Fast(b)}};
}
// Adaptive sampling: an object or depth edge refines a pixel only where its two sides differ
// by more than this many 8-bit steps in a channel.
constexpr int kEdgeContrast = 2;

int difference(const Srgb8& a, const Srgb8& b) {
    return std::max({std::abs(int(a.c[0]) - int(b.c[0])), std::abs(int(a.c[1]) - int(b.c[1])),
                     std::abs(int(a.c[2]) - int(b.c[2]))});
}

}  // namespace

namespace {

// Whether a depth edge runs through pixel p between its neighbours a and b, in inverse depth
// (0 on open water; README "Sampling"): inverse depth is linear across the image on a plane,
// however slanted, so a plane seen at a grazing angle (the far seafloor, where depth grows
// fast from row to row) is no edge, and a step in depth is one. With both neighbours at a
// finite depth, inverse depth bends through p by more than `ratio` of its own; beside open
// water, a neighbour's depth differs from p's by more than `ratio` of the nearer one
// (|1/ia - 1/ip| > ratio min(1/ia, 1/ip), without a division). `sideA`/`sideB` say which
// neighbours count (their colour differs from p's); the candidate pass counts both.
inline bool depthEdge(float ip, float ia, float ib, float ratio, bool sideA, bool sideB) {
    const bool finiteA = ia > 0.0f, finiteB = ib > 0.0f;
    const bool bend = std::abs(2.0f * ip - ia - ib) > ratio * ip;
    const bool stepA = sideA & finiteA & (std::abs(ia - ip) > ratio * std::min(ip, ia));
    const bool stepB = sideB & finiteB & (std::abs(ib - ip) > ratio * std::min(ip, ib));
    return (ip > 0.0f) & (finiteA & finiteB ? (sideA | sideB) & bend : stepA | stepB);
}

}  // namespace

FLYPATH_SIMD_CLONES void RenderScene::Impl::markRefinement(const ImageBuffers& image,
                                                           const AdaptiveSampling& rules,
                                                           const std::vector<std::uint8_t>& srgb,
                                                           const std::vector<float>& inverseDepth,
                                                           std::vector<std::uint8_t>& marks, int y0,
                                                           int y1) const {
    const int w = image.width, h = image.height;
    const auto* colours = reinterpret_cast<const Srgb8*>(srgb.data());
    // The seafloor's patterns are filtered over each sample's footprint (README "Sampling"):
    // where they bend, the centre sample already reads the pixel's average.
    const auto curvatureLimit = [&](std::size_t p) {
        return 2 * (image.id[p] == kIdSeafloor ? rules.seafloorContrast : rules.neighbourContrast);
    };
    const float ratio = rules.depthRatio;
    // The whole test for pixel (x, y), its neighbours clamped at the image's border.
    const auto refine = [&](int x, int y) {
        const std::size_t row = std::size_t(y) * w;
        const std::size_t up = std::size_t(std::max(y - 1, 0)) * w;
        const std::size_t down = std::size_t(std::min(y + 1, h - 1)) * w;
        const std::size_t left = std::size_t(std::max(x - 1, 0));
        const std::size_t right = std::size_t(std::min(x + 1, w - 1));
        const std::size_t p = row + x;
        // The neighbours in opposite pairs (a, b): left/right, up/down and the two diagonals.
        const std::size_t as[4] = {row + left, up + x, up + left, down + left};
        const std::size_t bs[4] = {row + right, down + x, down + right, up + right};
        const Srgb8& cp = colours[p];
        // Colour that does not change linearly through the pixel (an edge, a thin line,
        // detail): a smooth gradient, however steep, is sampled well by its centre.
        const int limit = curvatureLimit(p);
        for (int k = 0; k < 4; ++k) {
            const Srgb8 &ca = colours[as[k]], &cb = colours[bs[k]];
            for (int c = 0; c < 3; ++c) {
                if (std::abs(2 * int(cp.c[c]) - int(ca.c[c]) - int(cb.c[c])) > limit) {
                    return true;
                }
            }
        }
        const float ip = inverseDepth[p];
        const std::uint8_t idp = image.id[p];
        for (int k = 0; k < 4; ++k) {
            const std::size_t a = as[k], b = bs[k];
            // Edges of objects and in depth count only where the two sides differ in colour:
            // far away, fog makes them the water's colour, and more samples would change the
            // pixel by less than kEdgeContrast steps.
            const bool contrastA = difference(cp, colours[a]) > kEdgeContrast;
            const bool contrastB = difference(cp, colours[b]) > kEdgeContrast;
            if (!contrastA && !contrastB) continue;
            // Object edges: the subject's silhouette, seaweed, bubbles, rocks.
            if ((contrastA && image.id[a] != idp) || (contrastB && image.id[b] != idp)) {
                return true;
            }
            if (depthEdge(ip, inverseDepth[a], inverseDepth[b], ratio, contrastA, contrastB)) {
                return true;
            }
        }
        return false;
    };
    // Inside the border, two passes over a row that the compiler can vectorize find the
    // pixels whose colour bends (which are refined) and those that might be at an object or
    // depth edge whatever the colours (a superset of those that are); only the latter take
    // the whole test.
    std::vector<std::uint16_t> bends(std::size_t(3) * w);  // |2 c - a - b| at most, a channel
    std::vector<std::uint8_t> candidates(w);
    for (int y = y0; y < y1; ++y) {
        std::uint8_t* mark = &marks[std::size_t(y) * w];
        if (y == 0 || y == h - 1 || w < 3) {
            for (int x = 0; x < w; ++x) mark[x] = refine(x, y) ? 1 : 0;
            continue;
        }
        const std::uint8_t* c = &srgb[std::size_t(y) * w * 3];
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
        const std::uint8_t* id = &image.id[std::size_t(y) * w];
        const std::uint8_t* idu = id - w;
        const std::uint8_t* idd = id + w;
        const float* d = &inverseDepth[std::size_t(y) * w];
        const float* du = d - w;
        const float* dd = d + w;
        for (int x = 1; x < w - 1; ++x) {
            const std::uint8_t i = id[x];
            const bool objects = (id[x - 1] != i) | (id[x + 1] != i) | (idu[x] != i) |
                                 (idd[x] != i) | (idu[x - 1] != i) | (idd[x + 1] != i) |
                                 (idd[x - 1] != i) | (idu[x + 1] != i);
            const float ip = d[x];
            const bool depths = depthEdge(ip, d[x - 1], d[x + 1], ratio, true, true) |
                                depthEdge(ip, du[x], dd[x], ratio, true, true) |
                                depthEdge(ip, du[x - 1], dd[x + 1], ratio, true, true) |
                                depthEdge(ip, dd[x - 1], du[x + 1], ratio, true, true);
            candidates[std::size_t(x)] = objects | depths;
        }
        mark[0] = refine(0, y) ? 1 : 0;
        mark[w - 1] = refine(w - 1, y) ? 1 : 0;
        for (int x = 1; x < w - 1; ++x) {
            const std::size_t j = std::size_t(3) * x;
            const int bend = std::max(std::max(bends[j], bends[j + 1]), bends[j + 2]);
            if (bend > curvatureLimit(std::size_t(y) * w + x)) {
                mark[x] = 1;
            } else {
                mark[x] = candidates[std::size_t(x)] && refine(x, y) ? 1 : 0;
            }
        }
    }
}

std::uint64_t RenderScene::Impl::refineTile(const View& v, const RenderOptions& options,
                                            const AdaptiveSampling& rules, int x0, int y0, int x1,
                                            int y1, const std::vector<std::uint8_t>& marks,
                                            ImageBuffers& out) const {
    constexpr int kTilePixels = kTileWidth * kTileHeight;
    struct PixelSamples {
        std::size_t pixel = 0;
        int x = 0, y = 0;
        glm::dvec3 sum{0.0};
        Srgb8 low{}, high{};  // the range of the samples so far, as 8-bit sRGB
        unsigned ids = 0;     // bit i: a sample saw object id i
        int count = 1;
        TextureMemo memo;
    };
    bool any = false;
    for (int y = y0; y < y1 && !any; ++y) {
        const std::uint8_t* row = &marks[std::size_t(y) * options.width];
        for (int x = x0; x < x1; ++x) any |= row[x] != 0;
    }
    if (!any) return 0;
    std::array<PixelSamples, kTilePixels> pixels;
    int marked = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const std::size_t p = std::size_t(y) * options.width + x;
            if (!marks[p]) continue;
            PixelSamples& s = pixels[std::size_t(marked++)];
            s.pixel = p;
            s.x = x;
            s.y = y;
            const float* c = &out.color[4 * p];
            s.sum = glm::dvec3(c[0], c[1], c[2]);
            s.low = s.high = toSrgb8(c[0], c[1], c[2]);
            s.ids = 1u << (out.id[p] & 31u);
        }
    }
    if (marked == 0) return 0;

    RTCIntersectContext primaryContext;
    rtcInitIntersectContext(&primaryContext);
    primaryContext.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCIntersectContext shadowContext;
    rtcInitIntersectContext(&shadowContext);
    std::uint64_t traced = 0;

    // Samples [first, last) of the listed pixels, eight (pixel, sample) pairs a packet, in
    // pixel order then sample order, so every pixel's sum adds its samples in the same order.
    std::array<int, kTilePixels> list{};
    auto trace = [&](int listed, int first, int last) {
        const int perPixel = last - first;
        const long items = long(listed) * perPixel;
        // Texture footprints as in renderTile, for a pixel of `last` samples.
        const double spread = v.pixelAngle / std::sqrt(double(last));
        std::array<SurfaceHit, kPacket> hits;  // reused by every packet (surface() sets them)
        for (long begin = 0; begin < items; begin += kPacket) {
            float px[kPacket], py[kPacket];
            alignas(32) int valid[kPacket];
            int owner[kPacket];
            PixelCentre toCentre[kPacket];
            for (int lane = 0; lane < kPacket; ++lane) {
                const long item = begin + lane;
                valid[lane] = item < items ? -1 : 0;
                // Unused lanes repeat the last item's ray, so the packet stays coherent.
                const long used = std::min(item, items - 1);
                owner[lane] = list[std::size_t(used / perPixel)];
                PixelSamples& s = pixels[std::size_t(owner[lane])];
                const glm::vec2 offset = pixelSampleOffset(first + int(used % perPixel));
                px[lane] = float(s.x) + offset.x;
                py[lane] = float(s.y) + offset.y;
                toCentre[lane] = {glm::vec2(0.5f) - offset, out.depth[s.pixel],
                                  ObjectId(out.id[s.pixel]), &s.memo};
            }
            RayHitPacket packet;
            std::array<glm::dvec3, kPacket> directions{};
            castPrimary(v, px, py, valid, primaryContext, packet, directions);
            surfaces(v, packet.rh, valid, true, spread, hits, toCentre);
            std::array<glm::dvec3, kPacket> colours{};
            shadeLanes(v, hits, directions, valid, shadowContext, colours);
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!valid[lane]) continue;
                PixelSamples& s = pixels[std::size_t(owner[lane])];
                s.sum += colours[lane];
                const Srgb8 c =
                    toSrgb8(float(colours[lane].r), float(colours[lane].g), float(colours[lane].b));
                for (int k = 0; k < 3; ++k) {
                    s.low.c[k] = std::min(s.low.c[k], c.c[k]);
                    s.high.c[k] = std::max(s.high.c[k], c.c[k]);
                }
                s.ids |= 1u << (hits[lane].id & 31u);
                ++s.count;
                ++traced;
            }
        }
    };

    const int spp = std::max(1, options.spp);
    // Second stage: a few samples in every marked pixel.
    const int second = std::min(spp, rules.secondStageSamples);
    for (int i = 0; i < marked; ++i) list[std::size_t(i)] = i;
    if (second > 1) trace(marked, 1, second);
    // Third stage: the rest, where those samples disagree (an edge or detail inside the pixel).
    if (spp > second) {
        int listed = 0;
        for (int i = 0; i < marked; ++i) {
            const PixelSamples& s = pixels[std::size_t(i)];
            const bool mixed = (s.ids & (s.ids - 1)) != 0;
            const int spread = difference(s.high, s.low);
            const int limit =
                (s.ids & (1u << kIdSubject)) ? rules.subjectSpread : rules.sampleSpread;
            if ((mixed && spread > rules.mixedSpread) || spread > limit) {
                list[std::size_t(listed++)] = i;
            }
        }
        if (listed > 0) trace(listed, second, spp);
    }
    for (int i = 0; i < marked; ++i) {
        const PixelSamples& s = pixels[std::size_t(i)];
        const glm::dvec3 c = s.sum / double(s.count);
        out.color[4 * s.pixel + 0] = float(c.r);
        out.color[4 * s.pixel + 1] = float(c.g);
        out.color[4 * s.pixel + 2] = float(c.b);
    }
    return traced;
}

RenderScene::RenderScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RenderScene::RenderScene(RenderScene&&) noexcept = default;
RenderScene& RenderScene::operator=(RenderScene&&) noexcept = default;
RenderScene::~RenderScene() = default;

Expected<RenderScene> RenderScene::fromModel(Model model, SceneSettings settings,
                                             std::optional<RayIsa> isa) {
    Bounds bounds = model.bounds();
    if (bounds.empty()) {
        return Error::badInput(settings.subjects.front().model.string() +
                               ": the model has no triangles");
    }
    resolveEvaluationSize(settings.evaluation, settings.render);
    double scale = 1.0;
    const bool placeOnGround = settings.subjects.size() == 1 && settings.subjects[0].placeOnGround;
    if (placeOnGround) {
        scale = std::max(1e-6, double(bounds.radius())) / kReferenceRadius;
    }
    auto impl = std::make_unique<Impl>(std::move(settings), std::move(model), scale);
    SceneSettings& s = impl->settings;
    if (placeOnGround) {
        // Centred on the origin, resting on the ground (a little sunk into sand).
        const double groundY = impl->environment.ground().heightAt(0.0, 0.0);
        const double sink = impl->environment.underwater() ? 0.03 * bounds.radius() : 0.0;
        const glm::vec3 offset{-bounds.centre().x, float(groundY - sink) - bounds.min.y,
                               -bounds.centre().z};
        translateModel(impl->subject, offset);
        for (PointOfInterest& point : s.pointsOfInterest)
            if (!point.node.empty()) point.position += glm::dvec3(offset);
        bounds = impl->subject.bounds();
        // Orbit and camera ranges in proportion to the model, as the built-in scene is to its
        // wreck (radius 25-30 around a wreck of radius 13), widened by `fit` when the subject
        // could not be seen whole from there.
        const double r = bounds.radius();
        const double cy = bounds.centre().y;
        const double fit = orbitFitFactor(bounds, s);
        s.orbit.radiusMin = 1.9 * r * fit;
        s.orbit.radiusMax = 2.3 * r * fit;
        s.orbit.radiusDelta = 0.077 * r * fit;
        s.orbit.minClearance = 0.11 * r;
        s.orbit.maxHeight = cy + 1.5 * r * fit;
        s.camera.heightMin = std::max(groundY + 2.0 * s.orbit.minClearance, cy + 0.2 * r * fit);
        s.camera.heightMax = cy + 0.8 * r * fit;
        s.camera.heightDelta = 0.19 * r * fit;
    }
    impl->subjectBounds = bounds;
    impl->subjectBoundsEach.assign(std::max<std::size_t>(1, s.subjects.size()), Bounds{});
    for (const TriangleMesh& mesh : impl->subject.meshes) {
        Bounds& each = impl->subjectBoundsEach[std::size_t(
            std::clamp(mesh.subject, 0, int(impl->subjectBoundsEach.size()) - 1))];
        for (const glm::vec3& p : mesh.positions) each.extend(p);
    }
    for (PointOfInterest& point : s.pointsOfInterest) {
        point.subjectIndex = -1;
        for (std::size_t i = 0; i < s.subjects.size(); ++i) {
            const Bounds& each = impl->subjectBoundsEach[i];
            const bool named = !point.node.empty() && s.subjects[i].name == point.subject;
            const glm::vec3 p(point.position);
            const bool inside = point.node.empty() && !each.empty() &&
                                glm::all(glm::greaterThanEqual(p, each.min)) &&
                                glm::all(glm::lessThanEqual(p, each.max));
            if (named || (inside && point.subjectIndex < 0)) point.subjectIndex = int(i);
        }
    }
    if (!s.orbit.centreGiven) s.orbit.centre = glm::dvec3(bounds.centre());
    impl->environment.populate(bounds);
    impl->warnings = impl->subject.warnings;

    const UnderwaterSettings& water = s.underwater;
    impl->sun = impl->environment.underwater()
                    ? sunDirection(water.sunElevationDeg, water.sunAzimuthDeg)
                    : sunDirection(s.studio.sunElevationDeg, s.studio.sunAzimuthDeg);
    const double golden = glm::pi<double>() * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kClearanceRays; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / kClearanceRays;
        const double radius = std::sqrt(1.0 - y * y);
        impl->clearanceDirections[i] = {radius * std::cos(golden * i), y,
                                        radius * std::sin(golden * i)};
    }
    impl->subjectTree = SubjectHierarchy(impl->subject.meshes);
    {
        // Buried parts (the built-in wreck's keel, a scan's base sunk into the sand) do not
        // frame the subject: triangles wholly more than 2% of the subject's radius below the
        // ground are left out of the framing boxes.
        const Heightfield& ground = impl->environment.ground();
        const float margin = 0.02f * bounds.radius();
        const auto buried = [&ground, margin](const glm::vec3& p) {
            return p.y < float(ground.heightAt(p.x, p.z)) - margin;
        };
        impl->framingTree =
            SubjectHierarchy(impl->subject.meshes,
                             [&buried](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
                                 return !(buried(a) && buried(b) && buried(c));
                             });
        if (impl->framingTree.empty()) impl->framingTree = impl->subjectTree;
    }
    // Each pyramid on its own: the same levels for any thread count.
    const std::vector<Texture>& textures = impl->subject.textures;
    impl->mips.resize(textures.size());
    tbb::parallel_for(std::size_t{0}, textures.size(),
                      [&](std::size_t i) { impl->mips[i] = MipTexture(textures[i]); });
    if (Status status = impl->buildEmbree(isa.value_or(widestRayIsa())); !status) {
        return status.error();
    }
    return RenderScene(std::move(impl));
}

const SceneSettings& RenderScene::settings() const { return impl_->settings; }
const Bounds& RenderScene::subjectBounds() const { return impl_->subjectBounds; }
const std::vector<Bounds>& RenderScene::subjectBoundsEach() const {
    return impl_->subjectBoundsEach;
}

bool RenderScene::pointVisible(const glm::dvec3& eye, const PointOfInterest& point) const {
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
    rtcIntersect1(impl_->scene.get(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return true;
    // Its own subject in front of it is the point's own surface (a node inside a crate).
    const GeometryInfo* info = impl_->geometryOf(rh.hit.instID[0], rh.hit.geomID);
    return info && info->id == kIdSubject && point.subjectIndex >= 0 &&
           info->mesh->subject == point.subjectIndex;
}
const Model& RenderScene::subject() const { return impl_->subject; }
const std::vector<std::string>& RenderScene::warnings() const { return impl_->warnings; }

SceneStats RenderScene::stats() const {
    SceneStats stats;
    stats.subjectTriangles = impl_->subject.triangleCount();
    stats.subjectBoxes = impl_->subjectTree.leafCount();
    stats.environmentTriangles =
        impl_->groundMesh.triangles.size() + impl_->environment.rocks().triangles.size();
    stats.seaweedStrands = impl_->environment.seaweed().size();
    stats.bubbles = impl_->environment.bubbleStreams().size() * Environment::kBubblesPerStream;
    return stats;
}

Status RenderScene::setTime(double seconds) {
    if (seconds == impl_->time) return Status::success();
    impl_->time = seconds;
    return impl_->poseAnimated();
}

double RenderScene::time() const { return impl_->time; }

ScreenRect RenderScene::subjectScreenRect(const CameraPose& pose, int width, int height) const {
    return impl_->framingTree.screenRect(pose, width, height);
}

double RenderScene::environmentScale() const { return impl_->environment.scale(); }

double RenderScene::groundHeight(double x, double z) const {
    return impl_->environment.ground().heightAt(x, z);
}

double RenderScene::clearance(const glm::dvec3& p) const {
    const double aboveGround = p.y - groundHeight(p.x, p.z);
    if (aboveGround < 0.0) return aboveGround;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const double range = kClearanceRange * impl_->environment.scale();
    double nearest = range;
    int backFaces = 0, hits = 0;
    for (int first = 0; first < kClearanceRays; first += kPacket) {
        alignas(32) int valid[kPacket];
        RayHitPacket packet;
        for (int lane = 0; lane < kPacket; ++lane) {
            valid[lane] = -1;
            const glm::dvec3& d = impl_->clearanceDirections[first + lane];
            setRay(packet, lane, p, d, float(range));
        }
        // Only solid things count: seaweed sways aside and bubbles burst around a camera.
        rtcIntersect8(valid, impl_->staticScene.get(), &context, &packet.rh);
        for (int lane = 0; lane < kPacket; ++lane) {
            const unsigned geomId = packet.rh.hit.geomID[lane];
            if (geomId == RTC_INVALID_GEOMETRY_ID) continue;
            ++hits;
            nearest = std::min(nearest, double(packet.rh.ray.tfar[lane]));
            const auto& table = impl_->geometries[Impl::kStaticInstance];
            if (geomId >= table.size()) continue;
            const GeometryInfo* found = &table[geomId];
            const GeometryInfo& info = *found;
            if (info.id == kIdSeafloor) continue;
            const TriangleMesh& mesh = *info.mesh;
            const glm::uvec3 tri = mesh.triangles[packet.rh.hit.primID[lane]];
            const glm::dvec3 n =
                glm::cross(glm::dvec3(mesh.positions[tri.y] - mesh.positions[tri.x]),
                           glm::dvec3(mesh.positions[tri.z] - mesh.positions[tri.x]));
            if (glm::dot(n, impl_->clearanceDirections[first + lane]) > 0.0) ++backFaces;
        }
    }
    // Seen from inside a closed object, most directions meet the inside of its surface.
    if (hits > 0 && backFaces * 2 > kClearanceRays) return -nearest;
    return std::min(nearest, aboveGround);
}

RenderOptions frameRenderOptions(const RenderSettings& settings) {
    RenderOptions options;
    options.width = settings.width;
    options.height = settings.height;
    options.spp = settings.spp;
    options.adaptive.enabled = settings.sampling == Sampling::Adaptive;
    return options;
}

const char* samplePattern(const RenderSettings& settings) {
    return settings.sampling == Sampling::Adaptive ? kAdaptiveSamplePattern : kSamplePattern;
}

RenderStats RenderScene::render(const CameraPose& pose, const RenderOptions& options,
                                ImageBuffers& out) const {
    out.width = options.width;
    out.height = options.height;
    const std::size_t pixels = out.pixelCount();
    const bool shade = options.shade && !options.castOnly;
    if (shade) {
        out.color.resize(pixels * 4);
    } else {
        out.color.clear();
    }
    if (options.castOnly) {
        out.normal.clear();
    } else {
        out.normal.resize(pixels * 3);
    }
    out.depth.resize(pixels);
    out.id.resize(pixels);
    out.subject.resize(pixels);
    PacketMask mask;
    bool masked = false;
    if (options.subjectOnly) {
        mask.packetWidth = kPacketWidth;
        mask.packetHeight = kPacketHeight;
        masked = impl_->subjectTree.markPackets(pose, options.width, options.height, mask);
        // Untraced pixels read as open water.
        std::fill(out.normal.begin(), out.normal.end(), 0.0f);
        std::fill(out.depth.begin(), out.depth.end(), kInfinity);
        std::fill(out.id.begin(), out.id.end(), std::uint8_t(kIdNothing));
        std::fill(out.subject.begin(), out.subject.end(), std::uint8_t(0));
        std::fill(out.color.begin(), out.color.end(), 0.0f);
    }
    // Adaptive: one sample a pixel first, then more where the image needs them. Every
    // decision reads only the first pass's finished image or a pixel's own samples, so the
    // result does not depend on the order in which tiles run.
    const bool adaptive = options.adaptive.enabled && shade && !masked && options.spp > 1;
    RenderOptions first = options;
    if (adaptive) first.spp = 1;
    const Impl::View v = impl_->view(pose, options);
    const int tilesX = (options.width + kTileWidth - 1) / kTileWidth;
    const int tilesY = (options.height + kTileHeight - 1) / kTileHeight;
    std::atomic<std::uint64_t> samples{0};
    auto forTiles = [&](auto&& work) {
        auto run = [&](int begin, int end) {
            std::uint64_t traced = 0;
            for (int tile = begin; tile < end; ++tile) {
                const int x = (tile % tilesX) * kTileWidth, y = (tile / tilesX) * kTileHeight;
                traced += work(x, y, std::min(x + kTileWidth, options.width),
                               std::min(y + kTileHeight, options.height));
            }
            samples += traced;
        };
        if (options.parallel) {
            tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY),
                              [&](const tbb::blocked_range<int>& r) { run(r.begin(), r.end()); });
        } else {
            run(0, tilesX * tilesY);
        }
    };
    forTiles([&](int x0, int y0, int x1, int y1) {
        return impl_->renderTile(v, first, x0, y0, x1, y1, masked ? &mask : nullptr, out);
    });

    RenderStats stats;
    const auto adaptivePass = [&] {
        // Scratch kept from frame to frame on each calling thread (a video renders hundreds
        // of frames of one size): every byte of it is written below before it is read.
        // (References: the lambdas below run on other threads, whose own thread_local copies
        // these are not. The pass runs isolated, below, so that this thread, while it waits
        // for the pool, never takes up another render's task that would use them too.)
        thread_local std::vector<std::uint8_t> marksScratch, srgbScratch;
        thread_local std::vector<float> inverseDepthScratch;
        std::vector<std::uint8_t>& marks = marksScratch;
        std::vector<std::uint8_t>& srgb = srgbScratch;
        std::vector<float>& inverseDepth = inverseDepthScratch;
        marks.resize(pixels);
        srgb.resize(pixels * 3);
        inverseDepth.resize(pixels);
        const AdaptiveSampling& rules = options.adaptive;
        auto convert = [&](int y0, int y1) {
            toRgb8Rows(out, y0, y1, &srgb[std::size_t(y0) * options.width * 3]);
            for (std::size_t p = std::size_t(y0) * options.width;
                 p < std::size_t(y1) * options.width; ++p) {
                inverseDepth[p] = 1.0f / out.depth[p];  // 0 on open water
            }
        };
        if (options.parallel) {
            tbb::parallel_for(
                tbb::blocked_range<int>(0, options.height),
                [&](const tbb::blocked_range<int>& r) { convert(r.begin(), r.end()); });
            tbb::parallel_for(tbb::blocked_range<int>(0, options.height),
                              [&](const tbb::blocked_range<int>& r) {
                                  impl_->markRefinement(out, rules, srgb, inverseDepth, marks,
                                                        r.begin(), r.end());
                              });
        } else {
            convert(0, options.height);
            impl_->markRefinement(out, rules, srgb, inverseDepth, marks, 0, options.height);
        }
        for (std::uint8_t m : marks) stats.refinedPixels += m;
        forTiles([&](int x0, int y0, int x1, int y1) {
            return impl_->refineTile(v, options, rules, x0, y0, x1, y1, marks, out);
        });
    };
    if (adaptive && options.parallel) {
        tbb::this_task_arena::isolate(adaptivePass);
    } else if (adaptive) {
        adaptivePass();
    }
    stats.samples = samples.load();
    return stats;
}

}  // namespace flypath
