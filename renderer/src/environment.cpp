#include "environment.h"

#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/constants.hpp>

#include "fast_math.h"
#include "procedural.h"

namespace flypath {

namespace {

using procedural::Random;

// Salts that give each kind of element its own random stream from the one scene seed.
constexpr std::uint64_t kGroundSalt = 0x67726F756E64ull;
constexpr std::uint64_t kRockSalt = 0x726F636Bull;
constexpr std::uint64_t kSeaweedSalt = 0x7765656400ull;
constexpr std::uint64_t kBubbleSalt = 0x627562626C65ull;
constexpr std::uint64_t kSandSalt = 0x73616E64ull;
constexpr std::uint64_t kCausticSalt = 0x636175737469ull;

// The studio floor is one big flat quad.
constexpr double kStudioExtentInRadii = 60.0;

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

void computeVertexNormals(TriangleMesh& mesh, std::size_t firstVertex, std::size_t firstTriangle) {
    mesh.normals.resize(mesh.positions.size(), glm::vec3(0.0f));
    for (std::size_t i = firstTriangle; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                       mesh.positions[t.z] - mesh.positions[t.x]);
        mesh.normals[t.x] += n;
        mesh.normals[t.y] += n;
        mesh.normals[t.z] += n;
    }
    for (std::size_t i = firstVertex; i < mesh.normals.size(); ++i) {
        const float len = glm::length(mesh.normals[i]);
        mesh.normals[i] = len > 0.0f ? mesh.normals[i] / len : glm::vec3(0, 1, 0);
    }
}

// Distance in the ground plane from (x, z) to the subject's footprint (0 inside it).
double footprintDistance(const Bounds& subject, double x, double z) {
    if (subject.empty()) return 1e9;
    const double dx = std::max({double(subject.min.x) - x, 0.0, x - double(subject.max.x)});
    const double dz = std::max({double(subject.min.z) - z, 0.0, z - double(subject.max.z)});
    return std::sqrt(dx * dx + dz * dz);
}

}  // namespace

double Heightfield::heightAt(double x, double z) const {
    const double gx = std::clamp((x - originX) / spacing, 0.0, double(countX - 1) - 1e-9);
    const double gz = std::clamp((z - originZ) / spacing, 0.0, double(countZ - 1) - 1e-9);
    const int i = int(gx), j = int(gz);
    const double u = gx - i, w = gz - j;
    const double h00 = vertex(i, j), h10 = vertex(i + 1, j), h01 = vertex(i, j + 1),
                 h11 = vertex(i + 1, j + 1);
    // The same diagonal split as mesh(): (00, 11, 10) and (00, 01, 11).
    if (u >= w) return h00 + u * (h10 - h00) + w * (h11 - h10);
    return h00 + w * (h01 - h00) + u * (h11 - h01);
}

TriangleMesh Heightfield::mesh() const {
    TriangleMesh mesh;
    mesh.positions.reserve(heights.size());
    for (int j = 0; j < countZ; ++j) {
        for (int i = 0; i < countX; ++i) {
            mesh.positions.push_back(
                {float(originX + i * spacing), vertex(i, j), float(originZ + j * spacing)});
        }
    }
    for (int j = 0; j + 1 < countZ; ++j) {
        for (int i = 0; i + 1 < countX; ++i) {
            const unsigned v00 = unsigned(j * countX + i), v10 = v00 + 1,
                           v01 = v00 + unsigned(countX), v11 = v01 + 1;
            // Counter-clockwise seen from above (+y), so the normals point up.
            mesh.triangles.push_back({v00, v11, v10});
            mesh.triangles.push_back({v00, v01, v11});
        }
    }
    computeVertexNormals(mesh, 0, 0);
    return mesh;
}

Environment::Environment(const SceneSettings& settings, double scale)
    : water_(settings.underwater),
      seed_(settings.seed),
      underwater_(settings.environment == EnvironmentType::Underwater),
      scale_(scale) {
    if (!underwater_) {
        const double extent = kStudioExtentInRadii * 13.0 * scale_;
        ground_.originX = -extent;
        ground_.originZ = -extent;
        ground_.spacing = 2.0 * extent;
        ground_.countX = ground_.countZ = 2;
        ground_.heights.assign(4, 0.0f);
        return;
    }
    bakeTiles();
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

void Environment::populate(const Bounds& subject) {
    if (!underwater_) return;
    buildRocks(subject);
    buildSeaweed(subject);
    buildBubbles(subject);
}

void Environment::buildRocks(const Bounds& subject) {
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

void Environment::buildSeaweed(const Bounds& subject) {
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

void Environment::buildBubbles(const Bounds& subject) {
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

void Environment::seaweedVertices(double t, std::vector<glm::vec4>& out) const {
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

void Environment::bubbleSpheres(double t, std::vector<glm::vec4>& out) const {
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

void Environment::seaweedMesh(double t, TriangleMesh& out) const {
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

void Environment::bubbleMesh(double t, TriangleMesh& out) const {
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

namespace {
constexpr int kCausticTileSize = 256;  // tile sizes must be powers of two
constexpr int kCausticCellsPerTile = 6;
constexpr int kSandTileSize = 256;
constexpr double kSandTileWorldSize = 64.0;  // scene units per sand tile (times scale)
constexpr double kRippleAngle = 0.4;         // radians from +x: the ripples run across it
}  // namespace

void Environment::Tile::build(int tileSize, std::vector<glm::vec2> texels) {
    size = tileSize;
    std::vector<std::vector<glm::vec2>> levels;
    levels.push_back(std::move(texels));
    // Each level averages 2x2 texels of the one below: an exact box filter, periodic as the
    // tile is.
    for (int side = tileSize / 2; side >= 1; side /= 2) {
        const std::vector<glm::vec2>& below = levels.back();
        const int from = side * 2;
        std::vector<glm::vec2> level(std::size_t(side) * side);
        for (int y = 0; y < side; ++y) {
            for (int x = 0; x < side; ++x) {
                const std::size_t a = std::size_t(2 * y) * from + 2 * x, b = a + from;
                level[std::size_t(y) * side + x] =
                    0.25f * ((below[a] + below[a + 1]) + (below[b] + below[b + 1]));
            }
        }
        levels.push_back(std::move(level));
    }
    padded.clear();
    for (std::size_t l = 0; l < levels.size(); ++l) {
        const int side = tileSize >> l, stride = side + 1;
        std::vector<glm::vec2> rows(std::size_t(stride) * stride);
        for (int y = 0; y < stride; ++y) {
            for (int x = 0; x < stride; ++x) {
                rows[std::size_t(y) * stride + x] =
                    levels[l][std::size_t(y % side) * side + std::size_t(x % side)];
            }
        }
        padded.push_back(std::move(rows));
    }
}

FLYPATH_INLINE_LANES void Environment::Tile::bilinear(fastmath::i8 level, fastmath::f8 u,
                                                      fastmath::f8 v, fastmath::f8& outX,
                                                      fastmath::f8& outY) const {
    using namespace fastmath;
    // Sizes are powers of two, so wrapping is a mask.
    const i8 side = splati(size) >> level;
    const f8 sideF = toFloat(side);
    const f8 x = u * sideF - splat(0.5f), y = v * sideF - splat(0.5f);
    const i8 ix = floorToInt(x), iy = floorToInt(y);
    const f8 tx = x - toFloat(ix), ty = y - toFloat(iy);
    const i8 mask = side - 1;
    // Texel (x0, y0) and its right neighbour, and the two below them, in the padded level.
    const i8 stride = side + 1;
    alignas(32) std::int32_t first[kLanes], rowStep[kLanes], levelOf[kLanes];
    const i8 index = (iy & mask) * stride + (ix & mask);
    std::memcpy(first, &index, sizeof first);
    std::memcpy(rowStep, &stride, sizeof rowStep);
    std::memcpy(levelOf, &level, sizeof levelOf);
    __m128 corners[8][2];  // [4 row + component][lane group]
    __m128 rows[2][kLanes];
    for (int lane = 0; lane < kLanes; ++lane) {
        const float* top =
            reinterpret_cast<const float*>(padded[std::size_t(levelOf[lane])].data() + first[lane]);
        rows[0][lane] = _mm_loadu_ps(top);
        rows[1][lane] = _mm_loadu_ps(top + 2 * rowStep[lane]);
    }
    // Lanes to components: after the transpose, corners[4 r + k][g] holds component k
    // (c0.x, c0.y, c1.x, c1.y) of row r for lanes 4 g .. 4 g + 3.
    for (int r = 0; r < 2; ++r) {
        for (int g = 0; g < 2; ++g) {
            __m128 a = rows[r][4 * g], b = rows[r][4 * g + 1], c = rows[r][4 * g + 2],
                   d = rows[r][4 * g + 3];
            _MM_TRANSPOSE4_PS(a, b, c, d);
            corners[4 * r + 0][g] = a;
            corners[4 * r + 1][g] = b;
            corners[4 * r + 2][g] = c;
            corners[4 * r + 3][g] = d;
        }
    }
    const auto component = [&](int k) FLYPATH_INLINE_LAMBDA {
        f8 lanes;
        std::memcpy(&lanes, corners[k], sizeof lanes);
        return lanes;
    };
    const auto lerp = [](f8 a, f8 b, f8 t) FLYPATH_INLINE_LAMBDA { return a + (b - a) * t; };
    outX = lerp(lerp(component(0), component(2), tx), lerp(component(4), component(6), tx), ty);
    outY = lerp(lerp(component(1), component(3), tx), lerp(component(5), component(7), tx), ty);
}

FLYPATH_INLINE_LANES void Environment::Tile::sample(fastmath::f8 u, fastmath::f8 v,
                                                    fastmath::f8 lod, fastmath::f8& outX,
                                                    fastmath::f8& outY) const {
    using namespace fastmath;
    const int top = int(padded.size()) - 1;
    // Level 0 up to one texel (NaN included), trilinear between the two levels around lod
    // above it, the coarsest level beyond.
    lod = min(max(lod, splat(0.0f)), splat(float(top)));
    const i8 lower = __builtin_convertvector(lod, i8);
    const f8 t = lod - toFloat(lower);
    bilinear(lower, u, v, outX, outY);
    bool blend = false;
    for (int lane = 0; lane < kLanes; ++lane) blend |= t[lane] > 0.0f;
    if (!blend) return;
    const i8 upper = lower - (lower < splati(top));  // true is -1; the top level stays
    f8 x, y;
    bilinear(upper, u, v, x, y);
    outX += (x - outX) * t;
    outY += (y - outY) * t;
}

void Environment::bakeTiles() {
    // Caustics: bright thin lines along the edges of a periodic Voronoi diagram (F2 - F1 small).
    std::vector<glm::vec2> caustic(std::size_t(kCausticTileSize) * kCausticTileSize);
    const int cells = kCausticCellsPerTile;
    std::vector<glm::dvec2> points(std::size_t(cells) * cells);
    for (int j = 0; j < cells; ++j) {
        for (int i = 0; i < cells; ++i) {
            const std::uint64_t h = procedural::hash(seed_ ^ kCausticSalt, i, j);
            points[std::size_t(j) * cells + i] = {
                i + 0.15 + 0.7 * procedural::unit(h),
                j + 0.15 + 0.7 * procedural::unit(procedural::mix64(h))};
        }
    }
    for (int y = 0; y < kCausticTileSize; ++y) {
        for (int x = 0; x < kCausticTileSize; ++x) {
            const glm::dvec2 p{(x + 0.5) * cells / kCausticTileSize,
                               (y + 0.5) * cells / kCausticTileSize};
            double f1 = 1e9, f2 = 1e9;
            const int ci = int(p.x), cj = int(p.y);
            for (int dj = -1; dj <= 1; ++dj) {
                for (int di = -1; di <= 1; ++di) {
                    const int i = ci + di, j = cj + dj;
                    const int wi = (i + cells) % cells, wj = (j + cells) % cells;
                    const glm::dvec2 q =
                        points[std::size_t(wj) * cells + wi] + glm::dvec2(i - wi, j - wj);
                    const double d = glm::length(p - q);
                    if (d < f1) {
                        f2 = f1;
                        f1 = d;
                    } else if (d < f2) {
                        f2 = d;
                    }
                }
            }
            const double edge = f2 - f1;
            // The line's brightness and its square root: the caustics multiply the roots of
            // two layers, and the mean of a product of independent layers is the product of
            // their means, so both filter as averages.
            const double value = std::exp(-edge * edge * 60.0);
            caustic[std::size_t(y) * kCausticTileSize + x] =
                glm::vec2(float(value), float(std::sqrt(value)));
        }
    }
    causticTile_.build(kCausticTileSize, std::move(caustic));
    // Sand: soft patches, periodic so the tile repeats without a seam.
    std::vector<glm::vec2> sand(std::size_t(kSandTileSize) * kSandTileSize);
    const std::uint64_t sandSeed = seed_ ^ kSandSalt;
    for (int y = 0; y < kSandTileSize; ++y) {
        for (int x = 0; x < kSandTileSize; ++x) {
            const double u = double(x) / kSandTileSize, v = double(y) / kSandTileSize;
            // Blend of the noise and its wrapped copies makes it periodic.
            auto n = [&](double a, double b) {
                return procedural::fbm2(sandSeed, a * 16, b * 16, 3);
            };
            const double value = (1 - u) * (1 - v) * n(u, v) + u * (1 - v) * n(u - 1, v) +
                                 (1 - u) * v * n(u, v - 1) + u * v * n(u - 1, v - 1);
            sand[std::size_t(y) * kSandTileSize + x].x = float(value);
        }
    }
    constexpr int half = kSandTileSize / 2;
    for (int y = 0; y < kSandTileSize; ++y) {
        for (int x = 0; x < kSandTileSize; ++x) {
            const int sx = (x + half) % kSandTileSize, sy = (y + half) % kSandTileSize;
            sand[std::size_t(y) * kSandTileSize + x].y =
                sand[std::size_t(sy) * kSandTileSize + sx].x;
        }
    }
    sandTile_.build(kSandTileSize, std::move(sand));
    rippleCos_ = std::cos(kRippleAngle);
    rippleSin_ = std::sin(kRippleAngle);
}

double Environment::caustics(double x, double z, double t, double footprint) const {
    double out = 0.0;
    caustics(&x, &z, t, &footprint, 1, &out);
    return out;
}

Environment::Sand Environment::sand(double x, double z, const glm::dvec3& normal,
                                    const glm::dvec3& stepX, const glm::dvec3& stepY,
                                    double footprint) const {
    const SandQuery query{x, z, normal, stepX, stepY, footprint};
    Sand out;
    sand(&query, 1, &out);
    return out;
}

namespace {
// A footprint of `texels` level-0 texels as a level of detail (0 up to one texel).
FLYPATH_INLINE_LANES fastmath::f8 levelOfDetail(fastmath::f8 texels) {
    using namespace fastmath;
    return select(texels > splat(1.0f), fastmath::log2(texels), splat(0.0f));
}
}  // namespace

FLYPATH_SIMD_CLONES void Environment::caustics(const double* x, const double* z, double t,
                                               const double* footprint, int count,
                                               double* out) const {
    using namespace fastmath;
    alignas(32) float xs[kLanes] = {}, zs[kLanes] = {}, fs[kLanes] = {};
    for (int lane = 0; lane < count; ++lane) {
        xs[lane] = float(x[lane]);
        zs[lane] = float(z[lane]);
        fs[lane] = float(footprint[lane]);
    }
    const f8 X = load8(xs), Z = load8(zs);
    const double scale = water_.causticsScale * scale_ * kCausticCellsPerTile;
    const float inverse = float(1.0 / scale), across = float(1.0 / (1.37 * scale));
    const double speed = water_.causticsSpeed * 0.05;
    // The second layer is 1.37 times larger: its footprint is log2(1.37) levels finer.
    const f8 lod = levelOfDetail(load8(fs) * splat(inverse * kCausticTileSize));
    constexpr float kLog2Of137 = 0.45417589f;
    // Two layers drifting across each other: their product flickers like real caustics.
    f8 ax, ay, bx, by;
    causticTile_.sample(X * splat(inverse) + splat(float(speed * t)),
                        Z * splat(inverse) + splat(float(0.6 * speed * t)), lod, ax, ay);
    causticTile_.sample(Z * splat(-across) + splat(float(0.8 * speed * t)),
                        X * splat(across) - splat(float(speed * t)), lod - splat(kLog2Of137), bx,
                        by);
    const f8 network = ay * by + splat(0.25f) * (ax + bx);
    const f8 light = splat(1.0f) +
                     splat(float(water_.causticsStrength)) * (splat(1.6f) * network - splat(0.45f));
    for (int lane = 0; lane < count; ++lane) out[lane] = double(light[lane]);
}

FLYPATH_SIMD_CLONES void Environment::sand(const SandQuery* queries, int count, Sand* out) const {
    using namespace fastmath;
    alignas(32) float q[10][kLanes] = {};
    for (int lane = 0; lane < count; ++lane) {
        const SandQuery& s = queries[lane];
        const double values[10] = {s.x,       s.z,       s.normal.x, s.normal.y, s.normal.z,
                                   s.stepX.x, s.stepX.z, s.stepY.x,  s.stepY.z,  s.footprint};
        for (int k = 0; k < 10; ++k) q[k][lane] = float(values[k]);
    }
    const f8 X = load8(q[0]), Z = load8(q[1]);
    const f8 nx = load8(q[2]), ny = load8(q[3]), nz = load8(q[4]);
    const f8 footprint = load8(q[9]);

    const float inverseWorld = float(1.0 / (kSandTileWorldSize * scale_));
    f8 patchX, patchY;
    sandTile_.sample(X * splat(inverseWorld), Z * splat(inverseWorld),
                     levelOfDetail(footprint * splat(inverseWorld * kSandTileSize)), patchX,
                     patchY);
    // Grains: one hash per small cell, no interpolation. Their mean is 0: under a footprint of
    // many cells the grain fades out (the weight that minimises the expected error of one
    // cell's value against the footprint's average is about the share of the footprint one
    // cell covers).
    const float inverseCell = float(1.0 / (0.3 * scale_));
    const f8 cells = footprint * splat(inverseCell);
    const f8 grain = splat(1.0f) / (splat(1.0f) + cells * cells);
    const i8 cellX = floorToInt(X * splat(inverseCell)), cellZ = floorToInt(Z * splat(inverseCell));
    alignas(32) float speckles[kLanes] = {};
    for (int lane = 0; lane < count; ++lane) {
        speckles[lane] = float(
            procedural::unit(procedural::hash(seed_ ^ kSandSalt, cellX[lane], cellZ[lane])) - 0.5);
    }
    const f8 mixing =
        min(max(splat(0.55f) + splat(0.6f) * patchX + splat(0.08f) * grain * load8(speckles),
                splat(0.0f)),
            splat(1.0f));
    constexpr float light[3] = {0.56f, 0.50f, 0.39f}, dark[3] = {0.36f, 0.33f, 0.27f};
    f8 albedo[3];
    for (int c = 0; c < 3; ++c) albedo[c] = splat(dark[c]) + splat(light[c] - dark[c]) * mixing;

    const float k = float(glm::two_pi<double>() / (water_.rippleWavelength * scale_));
    const f8 rc = splat(float(rippleCos_)), rs = splat(float(rippleSin_));
    // Ripples run across the current; the large sand patches bend their crests a little.
    const f8 phase = splat(k) * (X * rc + Z * rs) + splat(3.0f) * patchY;
    // Asymmetric ripples (steep lee side) read as sand rather than a sine wave: the slope
    // goes as c (1 + c / 2) = c + 1/4 + cos(2 phase) / 4 with c = cos(phase).
    const f8 c = fastmath::cos(phase);
    // Averaged over the footprint's parallelogram, in which the phase grows by 2 halfA and
    // 2 halfB along its two sides, a wave cos(phase) keeps sinc(halfA) sinc(halfB) of itself
    // (the pixel's box, for a plane). Here a rational stand-in that agrees with it to second
    // order (in the phase's variance over the box, (halfA^2 + halfB^2) / 3) and, unlike the
    // sinc, has no lobes to alias; the second harmonic has four times the variance. A point
    // keeps the ripples whole. (The sinc itself gave the same PSNR against 64 samples, at the
    // price of two sines and cosines.)
    // (Clamped where the wave is long gone, so that the squares below stay finite.)
    const auto half = [&](f8 x, f8 z) FLYPATH_INLINE_LAMBDA {
        return min(max(splat(0.5f * k) * (rc * x + rs * z), splat(-4096.0f)), splat(4096.0f));
    };
    const f8 halfA = half(load8(q[5]), load8(q[6])), halfB = half(load8(q[7]), load8(q[8]));
    const f8 q6 = (halfA * halfA + halfB * halfB) * splat(1.0f / 6.0f);
    const f8 g1 = splat(1.0f) / (splat(1.0f) + q6 * (splat(1.0f) + splat(0.5f) * q6));
    const f8 g1sq = g1 * g1;
    const f8 g2 = g1sq * g1sq;
    const f8 cos2 = splat(2.0f) * c * c - splat(1.0f);
    const f8 shape = g1 * c + splat(0.25f) + splat(0.25f) * g2 * cos2;
    const float amplitude = float(water_.rippleAmplitude * scale_) * k;  // the largest slope
    const f8 slope = splat(amplitude) * shape;
    // The slopes the filter took out vary over the footprint by about (their variance, the
    // second harmonic's averaged over its phase) amplitude^2 ((1 - g1^2 + cos2 (g2 - g1^2)) / 2
    // + (1 - g2^2) / 32). Lighting goes as n.l / |n| with n = (n0 - slope w), so on average as
    // n.l / sqrt(|n|^2 + variance): the filtered normal is divided by that length.
    const f8 variance = splat(amplitude * amplitude) *
                        (splat(0.5f) * (splat(1.0f) - g1 * g1 + cos2 * (g2 - g1 * g1)) +
                         splat(1.0f / 32.0f) * (splat(1.0f) - g2 * g2));
    const f8 bx = nx - slope * rc, by = ny, bz = nz - slope * rs;
    const f8 inverseLength =
        splat(1.0f) / fastmath::sqrt(bx * bx + by * by + bz * bz + max(variance, splat(0.0f)));
    for (int lane = 0; lane < count; ++lane) {
        out[lane].albedo = {albedo[0][lane], albedo[1][lane], albedo[2][lane]};
        out[lane].normal = {bx[lane] * inverseLength[lane], by[lane] * inverseLength[lane],
                            bz[lane] * inverseLength[lane]};
    }
}

}  // namespace flypath
