#include "environment_underwater.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "embree_scene.h"
#include "fast_math.h"
#include "flypath/core/tone_mapping.h"
#include "procedural.h"

namespace flypath {

std::unique_ptr<Environment> makeUnderwaterEnvironment(const SceneSettings& settings,
                                                       double scale) {
    return std::make_unique<UnderwaterEnvironment>(settings, scale);
}

namespace {

using procedural::Random;

// Salts that give each kind of element its own random stream from the one scene seed.
constexpr std::uint64_t kGroundSalt = 0x67726F756E64ull;
constexpr std::uint64_t kRockSalt = 0x726F636Bull;
constexpr std::uint64_t kSeaweedSalt = 0x7765656400ull;
constexpr std::uint64_t kBubbleSalt = 0x627562626C65ull;

// Unit icosphere, subdivided: the base of every rock.
TriangleMesh icosphere(int subdivisions) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p = glm::normalize(p);
    std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::vector<glm::uvec3> next;
        next.reserve(f.size() * 4);
        // Midpoints keyed by the sorted edge; a sorted vector keeps this deterministic.
        std::vector<std::pair<std::uint64_t, unsigned>> midpoints;
        auto midpoint = [&](unsigned a, unsigned b) {
            const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
            for (const auto& [k, index] : midpoints) {
                if (k == key) return index;
            }
            v.push_back(glm::normalize(0.5f * (v[a] + v[b])));
            midpoints.emplace_back(key, unsigned(v.size() - 1));
            return unsigned(v.size() - 1);
        };
        for (const auto& tri : f) {
            const unsigned a = midpoint(tri.x, tri.y), b = midpoint(tri.y, tri.z),
                           c = midpoint(tri.z, tri.x);
            next.push_back({tri.x, a, c});
            next.push_back({tri.y, b, a});
            next.push_back({tri.z, c, b});
            next.push_back({a, b, c});
        }
        f = std::move(next);
    }
    TriangleMesh mesh;
    mesh.positions = v;
    mesh.triangles = f;
    return mesh;
}

// Distance in the ground plane from (x, z) to the subject's footprint (0 inside it).
double footprintDistance(const Bounds& subject, double x, double z) {
    if (subject.empty()) return 1e9;
    const double dx = std::max({double(subject.min.x) - x, 0.0, x - double(subject.max.x)});
    const double dz = std::max({double(subject.min.z) - z, 0.0, z - double(subject.max.z)});
    return std::sqrt(dx * dx + dz * dz);
}

}  // namespace

UnderwaterEnvironment::UnderwaterEnvironment(const SceneSettings& settings, double scale)
    : Environment(scale, sunDirection(settings.underwater.sunElevationDeg,
                                      settings.underwater.sunAzimuthDeg)),
      water_(settings.underwater),
      toneMapping_(settings.render.toneMapping),
      seed_(settings.seed),
      patterns_(settings.underwater, settings.seed, scale) {
    const double extent = water_.seafloorExtent * scale_;
    const double spacing = water_.seafloorResolution * scale_;
    const int count = std::max(2, int(std::ceil(2.0 * extent / spacing)) + 1);
    ground_.originX = -extent;
    ground_.originZ = -extent;
    ground_.spacing = spacing;
    ground_.countX = ground_.countZ = count;
    ground_.heights.resize(std::size_t(count) * count);
    const std::uint64_t seed = seed_ ^ kGroundSalt;
    for (int j = 0; j < count; ++j) {
        for (int i = 0; i < count; ++i) {
            const double x = ground_.originX + i * spacing, z = ground_.originZ + j * spacing;
            const double dunes =
                water_.duneAmplitude * scale_ *
                procedural::fbm2(seed, x / (18.0 * scale_), z / (18.0 * scale_), 4);
            ground_.heights[std::size_t(j) * count + i] =
                float(water_.slope.x * x + water_.slope.y * z + dunes);
        }
    }
}

void UnderwaterEnvironment::populate(const Bounds& subject) {
    buildRocks(subject);
    buildSeaweed(subject);
    buildBubbles(subject);
}

void UnderwaterEnvironment::buildRocks(const Bounds& subject) {
    const TriangleMesh base = icosphere(2);
    Random random(seed_ ^ kRockSalt);
    const double spread = 0.55 * water_.seafloorExtent * scale_;
    rocks_.positions.reserve(std::size_t(water_.rocks) * base.positions.size());
    for (int r = 0; r < water_.rocks; ++r) {
        // Small rocks are common and large ones rare: size ~ min + (max-min) u^2.
        const double u = random.uniform();
        const double size =
            scale_ * (water_.rockSizeMin + (water_.rockSizeMax - water_.rockSizeMin) * u * u);
        double x = 0.0, z = 0.0;
        for (int attempt = 0; attempt < 32; ++attempt) {
            const double angle = random.uniform(0.0, glm::two_pi<double>());
            const double dist = spread * std::sqrt(random.uniform(0.02, 1.0));
            x = subject.empty() ? 0.0 : subject.centre().x;
            z = subject.empty() ? 0.0 : subject.centre().z;
            x += dist * std::cos(angle);
            z += dist * std::sin(angle);
            if (footprintDistance(subject, x, z) > size + 0.5 * scale_) break;
        }
        const glm::dvec3 stretch{random.uniform(0.8, 1.4), random.uniform(0.45, 0.8),
                                 random.uniform(0.8, 1.3)};
        const double yaw = random.uniform(0.0, glm::two_pi<double>());
        const std::uint64_t shapeSeed = random.next();
        const double ground = ground_.heightAt(x, z);
        const auto firstVertex = std::uint32_t(rocks_.positions.size());
        const std::size_t firstTriangle = rocks_.triangles.size();
        const glm::dvec3 tint{random.uniform(0.30, 0.42), random.uniform(0.28, 0.36),
                              random.uniform(0.24, 0.30)};
        for (const glm::vec3& p : base.positions) {
            const glm::dvec3 dp(p);
            const double bump = 1.0 + 0.28 * procedural::fbm3(shapeSeed, dp * 1.7, 3);
            glm::dvec3 q = dp * bump * stretch * size;
            q = {q.x * std::cos(yaw) - q.z * std::sin(yaw), q.y,
                 q.x * std::sin(yaw) + q.z * std::cos(yaw)};
            // Sunk by a third of its height, so it sits in the sand rather than on it.
            q += glm::dvec3(x, ground - 0.3 * stretch.y * size, z);
            rocks_.positions.push_back(glm::vec3(q));
            // Lighter, greener tops where growth settles.
            const double growth = std::clamp(0.5 + 0.9 * dp.y, 0.0, 1.0) *
                                  (0.5 + 0.5 * procedural::fbm3(shapeSeed + 1, dp * 3.0, 2));
            const glm::dvec3 color = glm::mix(tint, glm::dvec3(0.22, 0.32, 0.16), 0.6 * growth);
            rocks_.colors.push_back(glm::vec4(glm::vec3(color), 1.0f));
        }
        for (const auto& t : base.triangles) rocks_.triangles.push_back(t + firstVertex);
        computeVertexNormals(rocks_, firstVertex, firstTriangle);
    }
}

void UnderwaterEnvironment::buildSeaweed(const Bounds& subject) {
    Random random(seed_ ^ kSeaweedSalt);
    const int perClump = 8;
    const int clumps = std::max(1, (water_.seaweed + perClump - 1) / perClump);
    const double spread = 0.4 * water_.seafloorExtent * scale_;
    for (int c = 0; c < clumps && int(seaweed_.size()) < water_.seaweed; ++c) {
        double cx = 0.0, cz = 0.0;
        // Half the clumps grow close to the wreck, where it shelters them.
        const bool nearSubject = !subject.empty() && (c % 2 == 0);
        for (int attempt = 0; attempt < 32; ++attempt) {
            const double angle = random.uniform(0.0, glm::two_pi<double>());
            const double dist = nearSubject ? subject.radius() * random.uniform(0.6, 1.3)
                                            : spread * std::sqrt(random.uniform(0.05, 1.0));
            cx = (subject.empty() ? 0.0 : subject.centre().x) + dist * std::cos(angle);
            cz = (subject.empty() ? 0.0 : subject.centre().z) + dist * std::sin(angle);
            if (footprintDistance(subject, cx, cz) > 0.4 * scale_) break;
        }
        for (int s = 0; s < perClump && int(seaweed_.size()) < water_.seaweed; ++s) {
            SeaweedStrand strand;
            const double x = cx + random.uniform(-1.2, 1.2) * scale_;
            const double z = cz + random.uniform(-1.2, 1.2) * scale_;
            strand.root =
                glm::vec3(float(x), float(ground_.heightAt(x, z) - 0.05 * scale_), float(z));
            strand.height =
                float(scale_ * random.uniform(water_.seaweedHeightMin, water_.seaweedHeightMax));
            strand.radius = float(scale_ * random.uniform(0.035, 0.07));
            strand.phase = float(random.uniform(0.0, glm::two_pi<double>()));
            const double swayAngle = random.uniform(-0.5, 0.5);
            strand.swayDirection = {float(std::cos(swayAngle)), float(std::sin(swayAngle))};
            strand.lean = {float(random.uniform(-0.25, 0.25)), float(random.uniform(-0.25, 0.25))};
            strand.color =
                glm::vec3(float(random.uniform(0.10, 0.22)), float(random.uniform(0.26, 0.40)),
                          float(random.uniform(0.06, 0.12)));
            seaweed_.push_back(strand);
        }
    }
}

void UnderwaterEnvironment::buildBubbles(const Bounds& subject) {
    Random random(seed_ ^ kBubbleSalt);
    const int streams = std::max(0, water_.bubbles / kBubblesPerStream);
    for (int s = 0; s < streams; ++s) {
        BubbleStream stream;
        double x, z, y;
        if (!subject.empty() && s % 2 == 0) {
            // Trapped air escaping from the wreck.
            x = random.uniform(subject.min.x, subject.max.x);
            z = random.uniform(subject.min.z, subject.max.z);
            y = subject.max.y - 0.2 * (subject.max.y - subject.min.y);
        } else {
            const double angle = random.uniform(0.0, glm::two_pi<double>());
            const double dist = scale_ * random.uniform(8.0, 45.0);
            x = (subject.empty() ? 0.0 : subject.centre().x) + dist * std::cos(angle);
            z = (subject.empty() ? 0.0 : subject.centre().z) + dist * std::sin(angle);
            y = ground_.heightAt(x, z);
        }
        stream.source = glm::vec3(float(x), float(y), float(z));
        stream.columnHeight = float(scale_ * random.uniform(8.0, 16.0));
        stream.radius = float(scale_ * water_.bubbleRadius * random.uniform(0.7, 1.4));
        stream.phase = float(random.uniform(0.0, 1.0));
        bubbles_.push_back(stream);
    }
}

void UnderwaterEnvironment::seaweedVertices(double t, std::vector<glm::vec4>& out) const {
    out.resize(seaweed_.size() * (kSeaweedSegments + 1));
    std::size_t k = 0;
    for (const SeaweedStrand& strand : seaweed_) {
        const double sway = water_.seaweedSway * scale_ * std::sin(1.3 * t + strand.phase);
        const double flutter =
            0.3 * water_.seaweedSway * scale_ * std::sin(3.1 * t + 2 * strand.phase);
        for (int i = 0; i <= kSeaweedSegments; ++i) {
            const double s = double(i) / kSeaweedSegments;
            const double bend = s * s;  // the root is anchored, the tip moves most
            const double offset = bend * sway + s * s * s * flutter;
            const glm::dvec3 p =
                glm::dvec3(strand.root) +
                glm::dvec3(
                    (strand.lean.x * bend) * strand.height + offset * strand.swayDirection.x,
                    s * strand.height,
                    (strand.lean.y * bend) * strand.height + offset * strand.swayDirection.y);
            const double radius = strand.radius * (1.0 - 0.6 * s);
            out[k++] = glm::vec4(glm::vec3(p), float(radius));
        }
    }
}

void UnderwaterEnvironment::bubbleSpheres(double t, std::vector<glm::vec4>& out) const {
    out.resize(bubbles_.size() * kBubblesPerStream);
    std::size_t k = 0;
    for (std::size_t s = 0; s < bubbles_.size(); ++s) {
        const BubbleStream& stream = bubbles_[s];
        for (int b = 0; b < kBubblesPerStream; ++b) {
            const double offset = double(b) / kBubblesPerStream + stream.phase;
            double rise = water_.bubbleRiseSpeed * scale_ * t / stream.columnHeight + offset;
            rise -= std::floor(rise);
            const double y = stream.source.y + rise * stream.columnHeight;
            const double wobble = 0.15 * scale_ * (0.3 + rise);
            const double phase = 6.0 * t + 2.4 * b + 7.0 * stream.phase;
            // Bubbles grow a little as they rise into lower pressure.
            const double radius =
                stream.radius * (0.8 + 0.5 * rise) * (1.0 + 0.25 * std::sin(1.7 * double(b)));
            out[k++] =
                glm::vec4(float(stream.source.x + wobble * std::sin(phase)), float(y),
                          float(stream.source.z + wobble * std::cos(0.8 * phase)), float(radius));
        }
    }
}

void UnderwaterEnvironment::seaweedMesh(double t, TriangleMesh& out) const {
    constexpr int rings = kSeaweedSegments + 1;
    constexpr int sides = kSeaweedSides;
    constexpr std::size_t perStrand = std::size_t(rings) * sides + 1;  // the rings and a tip
    std::vector<glm::vec4> centre;
    seaweedVertices(t, centre);
    const std::size_t strands = seaweed_.size();
    if (out.positions.size() != strands * perStrand) {
        out = TriangleMesh{};
        out.positions.resize(strands * perStrand);
        out.normals.resize(strands * perStrand);
        out.colors.resize(strands * perStrand);
        out.triangles.reserve(strands * (2 * (rings - 1) + 1) * sides);
        for (std::size_t s = 0; s < strands; ++s) {
            const auto first = unsigned(s * perStrand);
            const unsigned tip = first + unsigned(rings * sides);
            for (int i = 0; i < rings; ++i) {
                // Darker at the root, where the strands shade each other.
                const float shade = 0.6f + 0.4f * float(i) / float(kSeaweedSegments);
                for (int k = 0; k < sides; ++k) {
                    out.colors[first + i * sides + k] = glm::vec4(seaweed_[s].color * shade, 1.0f);
                }
            }
            out.colors[tip] = glm::vec4(seaweed_[s].color, 1.0f);
            for (int i = 0; i + 1 < rings; ++i) {
                for (int k = 0; k < sides; ++k) {
                    const unsigned a = first + unsigned(i * sides + k);
                    const unsigned b = first + unsigned(i * sides + (k + 1) % sides);
                    out.triangles.push_back({a, b, a + sides});
                    out.triangles.push_back({b, b + sides, a + sides});
                }
            }
            for (int k = 0; k < sides; ++k) {
                const unsigned last = first + unsigned((rings - 1) * sides);
                out.triangles.push_back({last + k, last + (k + 1) % sides, tip});
            }
        }
    }
    for (std::size_t s = 0; s < strands; ++s) {
        const glm::vec4* c = &centre[s * rings];
        const std::size_t first = s * perStrand;
        glm::vec3 tangent{0.0f, 1.0f, 0.0f};
        for (int i = 0; i < rings; ++i) {
            const glm::vec3 ahead = glm::vec3(c[std::min(i + 1, rings - 1)]);
            const glm::vec3 behind = glm::vec3(c[std::max(i - 1, 0)]);
            const glm::vec3 d = ahead - behind;
            if (glm::dot(d, d) > 0.0f) tangent = glm::normalize(d);
            // A frame around the tangent from a fixed reference axis: strands stand roughly
            // upright, so the frame turns smoothly along them.
            const glm::vec3 reference =
                std::abs(tangent.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
            const glm::vec3 a = glm::normalize(reference - glm::dot(reference, tangent) * tangent);
            const glm::vec3 b = glm::cross(tangent, a);
            for (int k = 0; k < sides; ++k) {
                const float angle = glm::two_pi<float>() * float(k) / float(sides);
                const glm::vec3 radial = std::cos(angle) * a + std::sin(angle) * b;
                out.positions[first + i * sides + k] = glm::vec3(c[i]) + c[i].w * radial;
                out.normals[first + i * sides + k] = radial;
            }
        }
        const glm::vec4 end = c[rings - 1];
        out.positions[first + rings * sides] = glm::vec3(end) + end.w * tangent;
        out.normals[first + rings * sides] = tangent;
    }
}

void UnderwaterEnvironment::bubbleMesh(double t, TriangleMesh& out) const {
    static const TriangleMesh unit = icosphere(kBubbleSubdivisions);
    std::vector<glm::vec4> spheres;
    bubbleSpheres(t, spheres);
    const std::size_t perBubble = unit.positions.size();
    if (out.positions.size() != spheres.size() * perBubble) {
        out = TriangleMesh{};
        out.positions.resize(spheres.size() * perBubble);
        out.normals.resize(spheres.size() * perBubble);
        out.colors.assign(spheres.size() * perBubble, glm::vec4(0.70f, 0.82f, 0.86f, 1.0f));
        out.triangles.reserve(spheres.size() * unit.triangles.size());
        for (std::size_t b = 0; b < spheres.size(); ++b) {
            const auto first = unsigned(b * perBubble);
            for (const glm::uvec3& tri : unit.triangles) out.triangles.push_back(tri + first);
        }
    }
    for (std::size_t b = 0; b < spheres.size(); ++b) {
        for (std::size_t v = 0; v < perBubble; ++v) {
            out.positions[b * perBubble + v] =
                glm::vec3(spheres[b]) + spheres[b].w * unit.positions[v];
            out.normals[b * perBubble + v] = unit.positions[v];
        }
    }
}

std::vector<GeneratedMesh> UnderwaterEnvironment::solids() const { return {{kIdRocks, &rocks_}}; }

std::vector<ObjectId> UnderwaterEnvironment::animatedIds() const {
    return {kIdSeaweed, kIdBubbles};
}

void UnderwaterEnvironment::poseAnimated(std::size_t index, double t, TriangleMesh& out) const {
    if (index == 0) {
        seaweedMesh(t, out);
    } else {
        bubbleMesh(t, out);
    }
}

void UnderwaterEnvironment::countElements(SceneStats& stats) const {
    stats.seaweedStrands = seaweed_.size();
    stats.bubbles = bubbles_.size() * kBubblesPerStream;
}

// A model placed on the seafloor sits a little sunk into the sand.
double UnderwaterEnvironment::sink(double subjectRadius) const { return 0.03 * subjectRadius; }

glm::dvec3 UnderwaterEnvironment::background(const glm::dvec3& direction) const {
    // Brighter towards the surface, darker into the depths.
    const double up = std::clamp(direction.y, -1.0, 1.0);
    const double glow = up > 0.0 ? up * std::sqrt(up) : 0.0;
    return water_.waterColor * (0.75 + 0.45 * up) + glow * glm::dvec3(0.10, 0.22, 0.22);
}

void UnderwaterEnvironment::groundMaterials(const GroundPoint* points, int count,
                                            GroundMaterial* out) const {
    patterns_.sand(points, count, out);
}

void UnderwaterEnvironment::shade(const ShadingPacket& packet, const ShadowRays& shadows,
                                  PacketColours& colours, PacketColours* gains) const {
    shadePacket(packet, shadows.sunVisibility(packet, sun_), colours, gains);
    // Emission is added after the light, through the same fog as the lit colour.
    for (int lane = 0; lane < kPacket; ++lane) {
        const SurfaceHit& h = packet.hits[std::size_t(lane)];
        if (!packet.valid[lane] || !h.hit || h.emission == glm::dvec3(0.0)) continue;
        const double distance = double(h.distance) / scale_;
        for (int c = 0; c < 3; ++c) {
            colours[std::size_t(lane)][c] +=
                h.emission[c] * std::exp(-distance * (water_.fogDensity + water_.absorption[c]));
        }
    }
}

namespace {

// A packet's hits as rows of eight floats (and masks) for the eight-lane shading below.
struct UnderwaterLanes {
    enum { kDx, kDy, kDz, kNx, kNy, kNz, kAr, kAg, kAb, kY, kDistance, kVisibility, kCaustic };
    alignas(32) float in[13][kPacket] = {};
    alignas(32) std::int32_t hitMask[kPacket] = {}, bubbleMask[kPacket] = {},
                             backMask[kPacket] = {}, unlitMask[kPacket] = {};
};

__attribute__((always_inline)) inline void packLanes(const ShadingPacket& packet,
                                                     const std::array<double, kPacket>& visibility,
                                                     ToneMapping toneMapping,
                                                     UnderwaterLanes& lanes) {
    auto& in = lanes.in;
    using L = UnderwaterLanes;
    for (int lane = 0; lane < kPacket; ++lane) {
        const SurfaceHit& h = packet.hits[lane];
        const glm::dvec3& d = packet.directions[lane];
        in[L::kDx][lane] = float(d.x);
        in[L::kDy][lane] = float(d.y);
        in[L::kDz][lane] = float(d.z);
        if (!packet.valid[lane] || !h.hit) continue;
        lanes.hitMask[lane] = -1;
        lanes.bubbleMask[lane] = h.id == kIdBubbles ? -1 : 0;
        lanes.backMask[lane] = glm::dot(h.normal, d) > 0.0 ? -1 : 0;
        lanes.unlitMask[lane] = h.unlit ? -1 : 0;
        in[L::kNx][lane] = float(h.shadingNormal.x);
        in[L::kNy][lane] = float(h.shadingNormal.y);
        in[L::kNz][lane] = float(h.shadingNormal.z);
        // An unlit surface sends the light the tone mapper shows as its colour (before the fog).
        const glm::vec3 albedo =
            h.unlit ? inverseToneMap(toneMapping, glm::vec3(h.albedo)) : glm::vec3(h.albedo);
        in[L::kAr][lane] = albedo.r;
        in[L::kAg][lane] = albedo.g;
        in[L::kAb][lane] = albedo.b;
        in[L::kY][lane] = float(h.position.y);
        in[L::kDistance][lane] = h.distance;
        in[L::kVisibility][lane] = float(visibility[std::size_t(lane)]);
    }
}

}  // namespace

// The caustics' light on every hit lane, the packet's hits at once (0 elsewhere).
__attribute__((always_inline)) inline void UnderwaterEnvironment::causticLight(
    const ShadingPacket& packet, float* light) const {
    std::array<double, kPacket> x{}, z{}, footprint{};
    std::array<int, kPacket> lanes{};
    int count = 0;
    for (int lane = 0; lane < kPacket; ++lane) {
        const SurfaceHit& h = packet.hits[lane];
        if (!packet.valid[lane] || !h.hit) continue;
        x[std::size_t(count)] = h.position.x;
        z[std::size_t(count)] = h.position.z;
        footprint[std::size_t(count)] = h.footprint;
        lanes[std::size_t(count++)] = lane;
    }
    if (count == 0) return;
    std::array<double, kPacket> values{};
    patterns_.caustics(x.data(), z.data(), packet.time, footprint.data(), count, values.data());
    for (int i = 0; i < count; ++i) light[lanes[std::size_t(i)]] = float(values[std::size_t(i)]);
}

FLYPATH_SIMD_CLONES void UnderwaterEnvironment::shadePacket(
    const ShadingPacket& packet, const std::array<double, kPacket>& visibility,
    PacketColours& colours, PacketColours* gains) const {
    using namespace fastmath;
    using L = UnderwaterLanes;
    UnderwaterLanes lanes;
    packLanes(packet, visibility, toneMapping_, lanes);
    causticLight(packet, lanes.in[L::kCaustic]);
    const auto& in = lanes.in;
    const UnderwaterSettings& water = water_;
    const f8 dx = load8(in[L::kDx]), dy = load8(in[L::kDy]), dz = load8(in[L::kDz]);
    // Light the side that faces the viewer (thin plates are seen from both): the surface's side,
    // not its shading normal's, so that a ripple's lee side is lit as the seafloor's top is.
    f8 nx = load8(in[L::kNx]), ny = load8(in[L::kNy]), nz = load8(in[L::kNz]);
    const i8 back = load8i(lanes.backMask);
    nx = select(back, -nx, nx);
    ny = select(back, -ny, ny);
    nz = select(back, -nz, nz);
    const f8 ndl = max(splat(0.0f), nx * splat(float(sun_.x)) + ny * splat(float(sun_.y)) +
                                        nz * splat(float(sun_.z)));
    // Depth below the surface in reference units (docs/own_model.md "Scale-free surroundings"):
    // light loses red first on its way down, and shadows soften with depth as light scatters.
    const float inverseScale = float(1.0 / scale_);
    const f8 depth = max(
        splat(0.0f), splat(float(water.surfaceHeight)) - load8(in[L::kY]) * splat(inverseScale));
    const f8 shadowStrength = fastmath::exp(-depth * splat(float(1.0 / water.shadowFadeDepth)));
    const f8 shadow = splat(1.0f) - shadowStrength * (splat(1.0f) - load8(in[L::kVisibility]));
    const f8 direct = splat(float(water.sunIntensity)) * ndl * shadow * load8(in[L::kCaustic]);
    const f8 ambient = splat(float(water.ambient)) * (splat(0.55f) + splat(0.45f) * ny);
    const f8 rim = splat(1.0f) - fastmath::abs(nx * dx + ny * dy + nz * dz);
    const f8 distance = load8(in[L::kDistance]) * splat(inverseScale);
    // The background as background() has it.
    const f8 up = min(max(dy, splat(-1.0f)), splat(1.0f));
    const f8 upper = max(up, splat(0.0f));
    const f8 glow = upper * fastmath::sqrt(upper);
    const double sunTint[3] = {1.0, 0.97, 0.90}, rimTint[3] = {0.5, 0.6, 0.6},
                 glowTint[3] = {0.10, 0.22, 0.22};
    const i8 hitMask = load8i(lanes.hitMask), unlit = load8i(lanes.unlitMask);
    f8 out[3], gain[3];
    for (int c = 0; c < 3; ++c) {
        const f8 throughWater = fastmath::exp(-depth * splat(float(water.absorption[c])));
        // An unlit surface shows its albedo as it is, before the water's fog.
        const f8 lit = select(unlit, splat(1.0f),
                              ambient * splat(float(water.waterColor[c] * 1.6 + 0.12)) +
                                  direct * throughWater * splat(float(sunTint[c])));
        f8 color = load8(in[L::kAr + c]) * lit;
        color += f8(i8(splat(float(rimTint[c])) * rim * rim) & load8i(lanes.bubbleMask));
        const f8 transmittance =
            fastmath::exp(-distance * splat(float(water.fogDensity + water.absorption[c])));
        const f8 background =
            splat(float(water.waterColor[c])) * (splat(0.75f) + splat(0.45f) * up) +
            glow * splat(float(glowTint[c]));
        out[c] = select(hitMask, color * transmittance + background * (splat(1.0f) - transmittance),
                        background);
        gain[c] = f8(i8(lit * transmittance) & hitMask);
    }
    for (int lane = 0; lane < kPacket; ++lane) {
        if (!packet.valid[lane]) continue;
        colours[lane] = {out[0][lane], out[1][lane], out[2][lane]};
        if (gains) (*gains)[std::size_t(lane)] = {gain[0][lane], gain[1][lane], gain[2][lane]};
    }
}

}  // namespace flypath
