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
    // A refinement sample's texture, not yet read (surface() with deferTexture): the albedo is
    // the colour without it, and the pixel reads it once for all its samples on this surface
    // (refineTile). `uv` where the sample hit, `uvX`/`uvY` the uv a step of one pixel to the
    // right / up the image moves on the surface's plane.
    const MipTexture* texture = nullptr;
    const TriangleMesh* mesh = nullptr;
    glm::vec2 uv{0.0f}, uvX{0.0f}, uvY{0.0f};
};

// On a textured model, the first pass tags each pixel with the surface its centre saw (0: none;
// kSurfaceBits: the geometry, wrapped, so that two neighbours on different meshes or materials
// almost always differ) and whether that surface's texture was read there (kTexturedBit).
constexpr std::uint8_t kSurfaceBits = 0x7f;
constexpr std::uint8_t kTexturedBit = 0x80;
std::uint8_t surfaceTag(unsigned geomId, unsigned instId, bool textured) {
    const unsigned surface = 1u + (geomId + 37u * instId) % 127u;
    return std::uint8_t(surface | (textured ? kTexturedBit : 0u));
}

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

    // The surface seen by a lane; the material (albedo, shading normal) only when asked for,
    // with textures and patterns filtered over the footprint of a ray spreading `spread`
    // radians. With deferTexture, a texture is not read but left in the hit (SurfaceHit::
    // texture) with its footprint over the whole pixel, for the caller to read (refineTile:
    // once for all of a pixel's samples on that surface); on a triangle without a footprint
    // (degenerate, or infinite at a grazing angle) it is read at once, as without.
    void surface(const View& camera, const RTCRayHit8& rh, int lane, bool withMaterial,
                 double spread, bool deferTexture, SurfaceHit& out) const;
    // The same for every valid lane of a packet; the seafloor's sand is shaded for all its
    // lanes at once.
    void surfaces(const View& v, const RTCRayHit8& rh, const int* valid, bool withMaterial,
                  double spread, std::array<SurfaceHit, kPacket>& hits,
                  bool deferTexture = false) const;
    glm::dvec3 background(const glm::dvec3& direction) const;
    // The colour of one lane's sample in the studio (`visibility`: 0 in the sun's shadow, else
    // 1); shadeUnderwater shades a packet's lanes in the underwater environment.
    // `gain`, when asked for: what the colour is of the albedo (colour = albedo * gain + the
    // rest; 0 off the surfaces), for a deferred texture's colour to be applied afterwards.
    glm::dvec3 shadeStudio(const SurfaceHit& hit, const glm::dvec3& direction, double visibility,
                           glm::dvec3* gain = nullptr) const;
    // Primary rays through the image points (px[l], py[l]) of the valid lanes.
    void castPrimary(const View& v, const float* px, const float* py, const int* valid,
                     RTCIntersectContext& context, RayHitPacket& packet,
                     std::array<glm::dvec3, kPacket>& directions) const;
    // Shadow rays and shading of the valid lanes' hits (`gains` as shadeStudio's).
    void shadeLanes(const View& v, const std::array<SurfaceHit, kPacket>& hits,
                    const std::array<glm::dvec3, kPacket>& directions, const int* valid,
                    RTCIntersectContext& context, std::array<glm::dvec3, kPacket>& colours,
                    std::array<glm::dvec3, kPacket>* gains = nullptr) const;
    // The colours of a packet's valid lanes in the underwater environment, all at once: sun
    // light through the water with its caustics and the shadow's softening with depth, the
    // ambient light, the bubbles' rims, and the fog towards the background.
    void shadeUnderwater(const std::array<SurfaceHit, kPacket>& hits,
                         const std::array<glm::dvec3, kPacket>& directions, const int* valid,
                         const std::array<double, kPacket>& visibility,
                         std::array<glm::dvec3, kPacket>& colours,
                         std::array<glm::dvec3, kPacket>* gains = nullptr) const;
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
    // its marked packets. Returns the primary rays traced. With `untextured` (one sample a
    // pixel: adaptive sampling's first pass on a textured model), also each pixel's colour
    // with its texture's average in place of the texture, as 8-bit sRGB (3 bytes a pixel, the
    // whole image's rows): what is left of the image's detail once the texture filter has
    // taken its own; and in `tags` (a byte a pixel) its surfaceTag.
    std::uint64_t renderTile(const View& v, const RenderOptions& options, int x0, int y0, int x1,
                             int y1, const PacketMask* mask, ImageBuffers& out,
                             std::uint8_t* untextured = nullptr,
                             std::uint8_t* tags = nullptr) const;
    // Adaptive sampling, after one sample a pixel: marks the pixels of rows [y0, y1) that
    // differ from a neighbour (object id, depth, colour): 1, or 2 where the colour bends so
    // far that the pixel takes all its samples (kStrongBend), else 0.
    // `srgb`: the image as 8-bit sRGB, `inverseDepth`: 1 / depth (0 on open water); `detail`:
    // the image whose colour must bend through a pixel to refine it (srgb, or on a textured
    // model renderTile's `untextured`: more samples in a pixel on one textured surface read
    // the same filtered texture, so the texture's own detail asks for none).
    void markRefinement(const ImageBuffers& image, const AdaptiveSampling& rules,
                        const std::vector<std::uint8_t>& srgb,
                        const std::vector<std::uint8_t>& detail, const std::uint8_t* tags,
                        const std::vector<float>& inverseDepth, std::vector<std::uint8_t>& marks,
                        int y0, int y1) const;
    // More samples in the marked pixels of one tile: a second stage for all of them, the rest
    // up to options.spp where the second stage's samples disagree or the mark is 2. `tags`:
    // renderTile's, on a textured model. Returns the rays traced.
    std::uint64_t refineTile(const View& v, const RenderOptions& options,
                             const AdaptiveSampling& rules, int x0, int y0, int x1, int y1,
                             const std::vector<std::uint8_t>& marks, const std::uint8_t* tags,
                             ImageBuffers& out) const;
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
                                bool withMaterial, double spread, bool deferTexture,
                                SurfaceHit& s) const {
    // Every field a reader may look at is written here: `s` is reused from lane to lane, and
    // zeroing the whole struct for every sample cost more than the rest of this function.
    s.sand = false;
    s.texture = nullptr;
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
                    footprintSides(camera, deferTexture ? camera.pixelAngle : spread, direction,
                                   planeLength > 0.0 ? plane / planeLength : s.normal, s.distance);
                const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
                const double det = g11 * g22 - g12 * g12;
                const glm::vec2 uv = w * t0 + u * t1 + v * t2;
                glm::vec2 uvX{0.0f}, uvY{0.0f};
                if (det > 0.0) {
                    const glm::dvec2 d1 = t1 - t0, d2 = t2 - t0;
                    const auto barycentric = [&](const glm::dvec3& side) {
                        const double r1 = glm::dot(e1, side), r2 = glm::dot(e2, side);
                        return glm::dvec2((g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det);
                    };
                    const glm::dvec2 bx = barycentric(sideX), by = barycentric(sideY);
                    uvX = glm::vec2(bx.x * d1 + bx.y * d2);
                    uvY = glm::vec2(by.x * d1 + by.y * d2);
                }
                const bool finite = std::isfinite(uvX.x) && std::isfinite(uvX.y) &&
                                    std::isfinite(uvY.x) && std::isfinite(uvY.y);
                if (deferTexture && det > 0.0 && finite) {
                    s.texture = &texture;
                    s.mesh = &mesh;
                    s.uv = uv;
                    s.uvX = uvX;
                    s.uvY = uvY;
                } else {
                    color *= glm::dvec4(texture.sample(uv, uvX, uvY));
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
                                                     bool deferTexture) const {
    for (int lane = 0; lane < kPacket; ++lane) {
        if (valid[lane]) surface(v, rh, lane, withMaterial, spread, deferTexture, hits[lane]);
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
                                          double visibility, glm::dvec3* gain) const {
    if (gain) *gain = glm::dvec3(0.0);
    if (!hit.hit) return background(direction);
    // Thin plates are seen from both sides: light the side of the surface that faces the
    // viewer (as shadeLanes and shadeUnderwater do).
    const glm::dvec3 n =
        glm::dot(hit.normal, direction) > 0.0 ? -hit.shadingNormal : hit.shadingNormal;
    const StudioSettings& studio = settings.studio;
    const glm::dvec3 ambient =
        studio.ambient * glm::mix(studio.groundColor, studio.skyColor, 0.5 + 0.5 * n.y);
    const double direct = studio.sunIntensity * std::max(0.0, glm::dot(n, sun)) * visibility;
    if (gain) *gain = ambient + glm::dvec3(direct);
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
    RTCIntersectContext& context, std::array<glm::dvec3, kPacket>& colours,
    std::array<glm::dvec3, kPacket>* gains) const {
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
        shadeUnderwater(hits, directions, valid, visibility, colours, gains);
        return;
    }
    for (int lane = 0; lane < kPacket; ++lane) {
        if (!valid[lane]) continue;
        colours[lane] = shadeStudio(hits[lane], directions[lane], visibility[std::size_t(lane)],
                                    gains ? &(*gains)[std::size_t(lane)] : nullptr);
    }
}

FLYPATH_SIMD_CLONES void RenderScene::Impl::shadeUnderwater(
    const std::array<SurfaceHit, kPacket>& hits, const std::array<glm::dvec3, kPacket>& directions,
    const int* valid, const std::array<double, kPacket>& visibility,
    std::array<glm::dvec3, kPacket>& colours, std::array<glm::dvec3, kPacket>* gains) const {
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
    f8 out[3], gain[3];
    for (int c = 0; c < 3; ++c) {
        const f8 throughWater = fastmath::exp(-depth * splat(float(water.absorption[c])));
        const f8 lit = ambient * splat(float(water.waterColor[c] * 1.6 + 0.12)) +
                       direct * throughWater * splat(float(sunTint[c]));
        f8 color = load8(in[kAr + c]) * lit;
        color += f8(i8(splat(float(rimTint[c])) * rim * rim) & load8i(bubbleMask));
        const f8 transmittance =
            fastmath::exp(-distance * splat(float(water.fogDensity + water.absorption[c])));
        const f8 background =
            splat(float(water.waterColor[c])) * (splat(0.75f) + splat(0.45f) * up) +
            glow * splat(float(glowTint[c]));
        out[c] =
            select(load8i(hitMask),
                   color * transmittance + background * (splat(1.0f) - transmittance), background);
        gain[c] = f8(i8(lit * transmittance) & load8i(hitMask));
    }
    for (int lane = 0; lane < kPacket; ++lane) {
        if (valid[lane]) colours[lane] = {out[0][lane], out[1][lane], out[2][lane]};
    }
    if (gains) {
        for (int lane = 0; lane < kPacket; ++lane) {
            if (valid[lane])
                (*gains)[std::size_t(lane)] = {gain[0][lane], gain[1][lane], gain[2][lane]};
        }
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
            surface(v, t.packet.rh, lane, false, v.pixelAngle, false, hit);
            writeAovs(v, hit, std::size_t(y) * width + x, out);
        }
    }
    return samples;
}

namespace {

// A pixel's samples on one textured surface (a refined pixel's, or a fixed render's of more
// than one sample a pixel; README "Sampling"): its texture is
// read once, after all of them, over the part of the pixel they cover (as a box with their
// centroid and spread), and multiplies what they summed of the albedo's gain. So a surface
// seen in part of a pixel (a silhouette, a floor's far edge) reads the texture where it is
// seen, not over the whole pixel, and every sample on it reads the same filtered colour.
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
constexpr int kTexturedParts = 4;

glm::dvec3 TexturedPart::resolve(int samples) const {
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

// A pixel's textured parts so far.
struct TexturedParts {
    int count = 0;
    TexturedPart part[kTexturedParts];  // set as they are found

    // Sample `h` of the pixel, on a textured surface whose texture it left unread, at `offset`
    // in the pixel, with the shading's `gain` and `colour`: returns what goes into the pixel's
    // sum now (what the texture does not multiply; the rest is the part's). With `judged`, also
    // the sample's colour as judged now (with the texture over the whole pixel around the
    // part's first sample). A surface whose uv does not continue from a part's (a seam,
    // another chart of the texture) is a part of its own; beyond kTexturedParts, a sample
    // reads the texture over its own share of the pixel (`share` of its side), at once.
    glm::dvec3 add(const SurfaceHit& h, glm::vec2 offset, const glm::dvec3& gain,
                   const glm::dvec3& colour, float share, glm::dvec3* judged);
    // The colour the parts add to a pixel of `samples` samples.
    glm::dvec3 resolve(int samples) const {
        glm::dvec3 sum(0.0);
        for (int k = 0; k < count; ++k) sum += part[k].resolve(samples);
        return sum;
    }
};

glm::dvec3 TexturedParts::add(const SurfaceHit& h, glm::vec2 offset, const glm::dvec3& gain,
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
    if (!found && count < kTexturedParts) {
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

}  // namespace

std::uint64_t RenderScene::Impl::renderTile(const View& v, const RenderOptions& options, int x0,
                                            int y0, int x1, int y1, const PacketMask* mask,
                                            ImageBuffers& out, std::uint8_t* untextured,
                                            std::uint8_t* tags) const {
    const bool shadeColor = options.shade && !options.castOnly;
    if (!shadeColor && !options.castOnly) {
        return aovTile(v, options.width, x0, y0, x1, y1, mask, out);
    }
    const int spp = shadeColor ? std::max(1, options.spp) : 1;
    // Several samples a pixel on a textured model: each textured surface read once a pixel,
    // over the part its samples cover (TexturedParts), unless the textures are supersampled.
    const bool inParts = shadeColor && spp > 1 && !mips.empty() && !options.supersampleTextures;
    std::array<TexturedParts, kPacket> parts;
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
            if (inParts) {
                for (TexturedParts& p : parts) p.count = 0;
            }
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
                surfaces(v, packet.rh, valid, shadeColor, spread, hits,
                         untextured != nullptr || inParts);

                if (sample == 0) {
                    for (int lane = 0; lane < kPacket; ++lane) {
                        if (valid[lane]) writeAovs(v, hits[lane], pixels[lane], out);
                    }
                }
                if (!shadeColor) continue;
                std::array<glm::dvec3, kPacket> colours{};
                std::array<glm::dvec3, kPacket> gains;  // written for the valid lanes, when asked
                shadeLanes(v, hits, directions, valid, shadowContext, colours,
                           untextured || inParts ? &gains : nullptr);
                if (inParts) {
                    const float share = float(1.0 / std::sqrt(double(spp)));
                    for (int lane = 0; lane < kPacket; ++lane) {
                        const SurfaceHit& h = hits[lane];
                        if (!valid[lane] || !h.hit || !h.texture) continue;
                        colours[lane] =
                            parts[lane].add(h, offset, gains[lane], colours[lane], share, nullptr);
                    }
                }
                if (untextured) {
                    // The textures left in the hits (one sample: over the whole pixel).
                    for (int lane = 0; lane < kPacket; ++lane) {
                        if (!valid[lane]) continue;
                        const SurfaceHit& h = hits[lane];
                        glm::dvec3 flat = colours[lane];
                        if (h.hit && h.texture) {
                            const glm::dvec3 weight = h.albedo * gains[lane];
                            const glm::dvec3 rest = colours[lane] - weight;
                            colours[lane] =
                                rest + weight * glm::dvec3(h.texture->sample(h.uv, h.uvX, h.uvY));
                            flat = rest + weight * glm::dvec3(h.texture->mean());
                        }
                        tags[pixels[lane]] =
                            h.hit ? surfaceTag(packet.rh.hit.geomID[lane],
                                               packet.rh.hit.instID[0][lane], h.texture != nullptr)
                                  : std::uint8_t(0);
                        std::uint8_t* f = &untextured[3 * pixels[lane]];
                        f[0] = linearToSrgb8Fast(float(flat.r));
                        f[1] = linearToSrgb8Fast(float(flat.g));
                        f[2] = linearToSrgb8Fast(float(flat.b));
                    }
                }
                for (int lane = 0; lane < kPacket; ++lane) accumulated[lane] += colours[lane];
            }
            if (!shadeColor) continue;
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!valid[lane]) continue;
                const std::size_t pixel = pixels[lane];
                if (inParts) accumulated[lane] += parts[lane].resolve(spp);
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
// A pixel whose colour bends by more than kStrongBend times the limit is marked 2: it takes
// all its samples whatever its second stage's say, for a strong edge near its centre that
// those few samples may all miss (a shadow's edge through a corner of the pixel). Measured
// (BENCHMARKS.md "Final frames"): 0.4-1.2 dB on the built-in scene's keyframes for 3% more
// rays, 0.7 dB on the textured test model; 3 gained 0.15 dB more, 6 0.2 dB less; a second
// rule for object and depth edges of more than 32 (or 16) steps changed nothing.
constexpr int kStrongBend = 4;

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

FLYPATH_SIMD_CLONES void RenderScene::Impl::markRefinement(
    const ImageBuffers& image, const AdaptiveSampling& rules, const std::vector<std::uint8_t>& srgb,
    const std::vector<std::uint8_t>& detail, const std::uint8_t* tags,
    const std::vector<float>& inverseDepth, std::vector<std::uint8_t>& marks, int y0,
    int y1) const {
    const int w = image.width, h = image.height;
    const auto* colours = reinterpret_cast<const Srgb8*>(srgb.data());
    const auto* details = reinterpret_cast<const Srgb8*>(detail.data());
    // The seafloor's patterns are filtered over each sample's footprint (README "Sampling"):
    // where they bend, the centre sample already reads the pixel's average.
    const auto curvatureLimit = [&](std::size_t p) {
        return 2 * (image.id[p] == kIdSeafloor ? rules.seafloorContrast : rules.neighbourContrast);
    };
    const float ratio = rules.depthRatio;
    // The whole test for pixel (x, y), its neighbours clamped at the image's border.
    const auto refine = [&](int x, int y) -> std::uint8_t {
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
        // detail): a smooth gradient, however steep, is sampled well by its centre. Where a
        // neighbour shows another surface of the model (another mesh or material: no edge
        // of object or depth), the textures' own colours count too.
        bool otherSurface = false;
        if (tags) {
            for (int k = 0; k < 4; ++k) {
                otherSurface |= ((tags[as[k]] ^ tags[p]) & kSurfaceBits) != 0;
                otherSurface |= ((tags[bs[k]] ^ tags[p]) & kSurfaceBits) != 0;
            }
        }
        const Srgb8* bent = otherSurface ? colours : details;
        const int limit = curvatureLimit(p);
        int bend = 0;
        for (int k = 0; k < 4; ++k) {
            const Srgb8 &cq = bent[p], &ca = bent[as[k]], &cb = bent[bs[k]];
            for (int c = 0; c < 3; ++c) {
                bend = std::max(bend, std::abs(2 * int(cq.c[c]) - int(ca.c[c]) - int(cb.c[c])));
            }
        }
        if (bend > limit) return bend > kStrongBend * limit ? 2 : 1;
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
                return 1;
            }
            if (depthEdge(ip, inverseDepth[a], inverseDepth[b], ratio, contrastA, contrastB)) {
                return 1;
            }
        }
        return 0;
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
            for (int x = 0; x < w; ++x) mark[x] = refine(x, y);
            continue;
        }
        const std::uint8_t* c = &detail[std::size_t(y) * w * 3];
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
            bool surfaces = false;
            if (tags) {
                const std::uint8_t* t = &tags[std::size_t(y) * w + x];
                const std::ptrdiff_t row = w;
                const std::ptrdiff_t around[8] = {-1,       1,        -row,    row,
                                                  -row - 1, -row + 1, row - 1, row + 1};
                const std::uint8_t tp = t[0] & kSurfaceBits;
                for (const std::ptrdiff_t o : around) surfaces |= (t[o] & kSurfaceBits) != tp;
            }
            candidates[std::size_t(x)] = objects | depths | surfaces;
        }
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

std::uint64_t RenderScene::Impl::refineTile(const View& v, const RenderOptions& options,
                                            const AdaptiveSampling& rules, int x0, int y0, int x1,
                                            int y1, const std::vector<std::uint8_t>& marks,
                                            const std::uint8_t* tags, ImageBuffers& out) const {
    constexpr int kTilePixels = kTileWidth * kTileHeight;
    struct PixelSamples {
        std::size_t pixel = 0;
        int x = 0, y = 0;
        glm::dvec3 sum{0.0};
        Srgb8 low{{255, 255, 255}}, high{};  // the range of the samples so far, as 8-bit sRGB
        unsigned ids = 0;                    // bit i: a sample saw object id i
        int count = 0;
        TexturedParts textured;
    };
    bool any = false;
    for (int y = y0; y < y1 && !any; ++y) {
        const std::uint8_t* row = &marks[std::size_t(y) * options.width];
        for (int x = x0; x < x1; ++x) any |= row[x] != 0;
    }
    if (!any) return 0;
    // A pixel whose centre read a texture (tags) has its centre traced again: the first pass
    // read the texture over the whole pixel, of which the surface may cover a part. Elsewhere
    // the first pass's sample is the first of the pixel's.
    std::array<PixelSamples, kTilePixels> pixels;
    std::array<int, kTilePixels> list{};
    int marked = 0, retraced = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const std::size_t p = std::size_t(y) * options.width + x;
            if (!marks[p]) continue;
            PixelSamples& s = pixels[std::size_t(marked)];
            s.pixel = p;
            s.x = x;
            s.y = y;
            if (tags && (tags[p] & kTexturedBit)) {
                list[std::size_t(retraced++)] = marked++;
                continue;
            }
            ++marked;
            const float* c = &out.color[4 * p];
            s.sum = glm::dvec3(c[0], c[1], c[2]);
            s.low = s.high = toSrgb8(c[0], c[1], c[2]);
            s.ids = 1u << (out.id[p] & 31u);
            s.count = 1;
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
    auto trace = [&](int listed, int first, int last, int ofSamples) {
        const int perPixel = last - first;
        const long items = long(listed) * perPixel;
        // Texture footprints as in renderTile, for a pixel of `ofSamples` samples.
        const double spread = v.pixelAngle / std::sqrt(double(ofSamples));
        const float share = float(1.0 / std::sqrt(double(ofSamples)));
        std::array<SurfaceHit, kPacket> hits;  // reused by every packet (surface() sets them)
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
                owner[lane] = list[std::size_t(used / perPixel)];
                PixelSamples& s = pixels[std::size_t(owner[lane])];
                offsets[lane] = pixelSampleOffset(first + int(used % perPixel));
                px[lane] = float(s.x) + offsets[lane].x;
                py[lane] = float(s.y) + offsets[lane].y;
            }
            RayHitPacket packet;
            std::array<glm::dvec3, kPacket> directions{};
            castPrimary(v, px, py, valid, primaryContext, packet, directions);
            surfaces(v, packet.rh, valid, true, spread, hits, true);
            std::array<glm::dvec3, kPacket> colours{}, gains{};
            shadeLanes(v, hits, directions, valid, shadowContext, colours, &gains);
            for (int lane = 0; lane < kPacket; ++lane) {
                if (!valid[lane]) continue;
                PixelSamples& s = pixels[std::size_t(owner[lane])];
                const SurfaceHit& h = hits[lane];
                glm::dvec3 judged = colours[lane];
                if (h.hit && h.texture) {
                    s.sum += s.textured.add(h, offsets[lane], gains[lane], colours[lane], share,
                                            &judged);
                } else {
                    s.sum += colours[lane];
                }
                const Srgb8 c = toSrgb8(float(judged.r), float(judged.g), float(judged.b));
                for (int k = 0; k < 3; ++k) {
                    s.low.c[k] = std::min(s.low.c[k], c.c[k]);
                    s.high.c[k] = std::max(s.high.c[k], c.c[k]);
                }
                s.ids |= 1u << (h.id & 31u);
                ++s.count;
                ++traced;
            }
        }
    };

    const int spp = std::max(1, options.spp);
    // Second stage: a few samples in every marked pixel (the centres to trace again first).
    const int second = std::clamp(rules.secondStageSamples, 1, spp);
    if (retraced > 0) trace(retraced, 0, 1, second);
    for (int i = 0; i < marked; ++i) list[std::size_t(i)] = i;
    if (second > 1) trace(marked, 1, second, second);
    // Third stage: the rest, where those samples disagree (an edge or detail inside the pixel).
    if (spp > second) {
        int listed = 0;
        for (int i = 0; i < marked; ++i) {
            const PixelSamples& s = pixels[std::size_t(i)];
            const bool mixed = (s.ids & (s.ids - 1)) != 0;
            const int spread = difference(s.high, s.low);
            const int limit =
                (s.ids & (1u << kIdSubject)) ? rules.subjectSpread : rules.sampleSpread;
            if ((mixed && spread > rules.mixedSpread) || spread > limit || marks[s.pixel] > 1) {
                list[std::size_t(listed++)] = i;
            }
        }
        if (listed > 0) trace(listed, second, spp, spp);
    }
    for (int i = 0; i < marked; ++i) {
        PixelSamples& s = pixels[std::size_t(i)];
        s.sum += s.textured.resolve(s.count);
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
    const auto firstPass = [&](std::uint8_t* untextured, std::uint8_t* tags) {
        forTiles([&](int x0, int y0, int x1, int y1) {
            return impl_->renderTile(v, first, x0, y0, x1, y1, masked ? &mask : nullptr, out,
                                     untextured, tags);
        });
    };
    if (!adaptive) firstPass(nullptr, nullptr);

    RenderStats stats;
    const auto adaptivePass = [&] {
        // Scratch kept from frame to frame on each calling thread (a video renders hundreds
        // of frames of one size): every byte of it is written below before it is read.
        // (References: the lambdas below run on other threads, whose own thread_local copies
        // these are not. The pass runs isolated, below, so that this thread, while it waits
        // for the pool, never takes up another render's task that would use them too.)
        thread_local std::vector<std::uint8_t> marksScratch, srgbScratch, untexturedScratch,
            tagsScratch;
        thread_local std::vector<float> inverseDepthScratch;
        std::vector<std::uint8_t>& marks = marksScratch;
        std::vector<std::uint8_t>& srgb = srgbScratch;
        std::vector<float>& inverseDepth = inverseDepthScratch;
        marks.resize(pixels);
        srgb.resize(pixels * 3);
        inverseDepth.resize(pixels);
        // On a textured model, the first pass also finds the image's detail without the
        // textures' own (markRefinement).
        const bool textured = !impl_->mips.empty();
        if (textured) {
            untexturedScratch.resize(pixels * 3);
            tagsScratch.resize(pixels);
        }
        firstPass(textured ? untexturedScratch.data() : nullptr,
                  textured ? tagsScratch.data() : nullptr);
        const std::vector<std::uint8_t>& detail = textured ? untexturedScratch : srgb;
        const std::uint8_t* tags = textured ? tagsScratch.data() : nullptr;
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
                                  impl_->markRefinement(out, rules, srgb, detail, tags,
                                                        inverseDepth, marks, r.begin(), r.end());
                              });
        } else {
            convert(0, options.height);
            impl_->markRefinement(out, rules, srgb, detail, tags, inverseDepth, marks, 0,
                                  options.height);
        }
        for (std::uint8_t m : marks) stats.refinedPixels += m != 0 ? 1 : 0;
        forTiles([&](int x0, int y0, int x1, int y1) {
            return impl_->refineTile(v, options, rules, x0, y0, x1, y1, marks, tags, out);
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
