#include "flypath/core/camera_track.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "flypath/core/settings.h"

namespace flypath {

namespace {

double cross(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// `v` turned counter-clockwise by `angle` radians (seen with +x right and +z up).
glm::dvec2 rotated(const glm::dvec2& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {v.x * c - v.y * s, v.x * s + v.y * c};
}

}  // namespace

CameraPose CameraTrack::pose(const CameraConfig& config, double fovDeg) const {
    CameraPose pose;
    pose.position = position(config);
    pose.direction =
        viewDirection(pose.position, aim(pose.position), config.yawDeg, config.pitchDeg);
    pose.up = {0.0, 1.0, 0.0};
    pose.fovDeg = fovDeg;
    return pose;
}

// ---- The ellipse.

EllipseTrack::EllipseTrack(const OrbitSettings& orbit)
    : centre_(orbit.centre), zScale_(orbit.zScale) {}

glm::dvec3 EllipseTrack::position(const CameraConfig& config) const {
    const double angle = glm::radians(config.angleDeg);
    return {centre_.x + config.radius * std::cos(angle), config.height,
            centre_.z + zScale_ * config.radius * std::sin(angle)};
}

glm::dvec3 EllipseTrack::aim(const glm::dvec3&) const { return centre_; }

// ---- The footprint track.

FootprintTrack::FootprintTrack(const OrbitSettings& orbit)
    : FootprintTrack(
          orbit.footprint.empty() ? std::vector<glm::dvec2>{{orbit.centre.x, orbit.centre.z}}
                                  : orbit.footprint,
          orbit.axis.size() == 2 ? orbit.axis[0] : glm::dvec2(orbit.centre.x, orbit.centre.z),
          orbit.axis.size() == 2 ? orbit.axis[1] : glm::dvec2(orbit.centre.x, orbit.centre.z),
          orbit.aimHeight) {}

FootprintTrack::FootprintTrack(std::vector<glm::dvec2> hull, glm::dvec2 axisStart,
                               glm::dvec2 axisEnd, double aimHeight)
    : hull_(std::move(hull)), axisStart_(axisStart), axisEnd_(axisEnd), aimHeight_(aimHeight) {
    if (hull_.empty()) hull_.push_back(0.5 * (axisStart + axisEnd));
    const std::size_t n = hull_.size();
    // Across the long axis, to the side facing +x +z: where s = 0 is. The side changes only
    // for an axis along the diagonal, never for one near the x or z axis, as models often are.
    glm::dvec2 across{1.0, 0.0};
    const glm::dvec2 along = axisEnd_ - axisStart_;
    if (glm::length(along) > 1e-12) {
        const glm::dvec2 u = along / glm::length(along);
        across = {u.y, -u.x};
        if (across.x + across.y < 0.0) across = -across;
    }
    direction_.resize(n);
    normal_.resize(n);
    edgeLength_.resize(n);
    turn_.resize(n);
    if (n == 1) {
        // A point: the loop is a circle round it, starting across the axis.
        normal_[0] = across;
        direction_[0] = rotated(across, 0.5 * glm::pi<double>());
        edgeLength_[0] = 0.0;
        turn_[0] = glm::two_pi<double>();
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 edge = hull_[(i + 1) % n] - hull_[i];
        edgeLength_[i] = glm::length(edge);
        direction_[i] = edgeLength_[i] > 0.0 ? edge / edgeLength_[i] : glm::dvec2(1.0, 0.0);
        // Counter-clockwise: the outside is to the right of the direction of travel.
        normal_[i] = {direction_[i].y, -direction_[i].x};
        perimeter_ += edgeLength_[i];
    }
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 &a = normal_[i], &b = normal_[(i + 1) % n];
        double turn = std::atan2(cross(a, b), glm::dot(a, b));
        // A convex loop turns left at every corner; two opposite edges (a segment) by pi.
        if (turn <= 0.0) turn += glm::two_pi<double>();
        turn_[i] = turn;
    }
    if (n == 2) {
        startEdge_ = glm::dot(normal_[0], across) >= glm::dot(normal_[1], across) ? 0 : 1;
        startAlong_ = 0.5 * edgeLength_[std::size_t(startEdge_)];
        return;
    }
    // Where the ray from the centroid across the axis leaves the hull.
    const glm::dvec2 c = hullCentroid(hull_);
    double bestMatch = -INFINITY;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 edge = hull_[(i + 1) % n] - hull_[i];
        const double denominator = cross(across, edge);
        if (std::abs(denominator) > 1e-300) {
            const double lambda = cross(hull_[i] - c, edge) / denominator;
            const double t = cross(hull_[i] - c, across) / denominator;
            if (lambda > 0.0 && t >= 0.0 && t < 1.0) {
                startEdge_ = int(i);
                startAlong_ = t * edgeLength_[i];
                return;
            }
        }
        // Rounding kept the ray from meeting an edge: the edge facing that way most.
        const double match = glm::dot(normal_[i], across);
        if (match > bestMatch) {
            bestMatch = match;
            startEdge_ = int(i);
            startAlong_ = 0.5 * edgeLength_[i];
        }
    }
}

double FootprintTrack::length(double standoff) const {
    return perimeter_ + glm::two_pi<double>() * std::max(0.0, standoff);
}

double FootprintTrack::canonicalLength(int edge, double t, double standoff) const {
    double sum = 0.0;
    for (int i = 0; i < edge; ++i)
        sum += edgeLength_[std::size_t(i)] + standoff * turn_[std::size_t(i)];
    return sum + t;
}

glm::dvec2 FootprintTrack::ground(double s, double standoff, glm::dvec2* tangent) const {
    const double d = std::max(0.0, standoff);
    const double total = length(d);
    double at = canonicalLength(startEdge_, startAlong_, d) + (s - std::floor(s)) * total;
    if (total > 0.0) at = std::fmod(at, total);
    const std::size_t n = hull_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (at < edgeLength_[i]) {
            if (tangent) *tangent = direction_[i];
            return hull_[i] + at * direction_[i] + d * normal_[i];
        }
        at -= edgeLength_[i];
        const double arc = d * turn_[i];
        if (at < arc || i + 1 == n) {
            // Round the corner at the end of edge i, from its normal towards the next edge's.
            const double angle = d > 0.0 ? std::clamp(at / d, 0.0, turn_[i]) : 0.0;
            const glm::dvec2 out = rotated(normal_[i], angle);
            if (tangent) *tangent = {-out.y, out.x};
            return hull_[(i + 1) % n] + d * out;
        }
        at -= arc;
    }
    return hull_.front();
}

glm::dvec2 FootprintTrack::axisPoint(const glm::dvec2& p) const {
    const glm::dvec2 along = axisEnd_ - axisStart_;
    const double lengthSquared = glm::dot(along, along);
    if (!(lengthSquared > 0.0)) return axisStart_;
    const double t = std::clamp(glm::dot(p - axisStart_, along) / lengthSquared, 0.0, 1.0);
    return axisStart_ + t * along;
}

glm::dvec3 FootprintTrack::position(const CameraConfig& config) const {
    const glm::dvec2 p = ground(config.angleDeg / 360.0, config.radius);
    return {p.x, config.height, p.y};
}

glm::dvec3 FootprintTrack::aim(const glm::dvec3& position) const {
    const glm::dvec2 p = axisPoint({position.x, position.z});
    return {p.x, aimHeight_, p.y};
}

std::unique_ptr<CameraTrack> makeTrack(const OrbitSettings& orbit) {
    if (orbit.shape == OrbitShape::Footprint) return std::make_unique<FootprintTrack>(orbit);
    return std::make_unique<EllipseTrack>(orbit);
}

// ---- Footprints.

namespace {

// Eight extreme points of a point set (least and greatest x, z, x + z, x - z), in
// counter-clockwise order: every point strictly inside their polygon is inside the hull, so a
// large set shrinks to the few points near its outline before it is sorted.
struct Octagon {
    std::array<glm::dvec2, 8> corner;
    bool any = false;

    Octagon() { corner.fill(glm::dvec2(0.0)); }

    void add(const glm::dvec2& p) {
        if (!any) {
            corner.fill(p);
            any = true;
            return;
        }
        // Directions 180, 225, 270, 315, 0, 45, 90, 135 degrees: the extreme point of each.
        const auto score = [](const glm::dvec2& q, int k) {
            switch (k) {
                case 0:
                    return -q.x;
                case 1:
                    return -q.x - q.y;
                case 2:
                    return -q.y;
                case 3:
                    return q.x - q.y;
                case 4:
                    return q.x;
                case 5:
                    return q.x + q.y;
                case 6:
                    return q.y;
                default:
                    return q.y - q.x;
            }
        };
        for (int k = 0; k < 8; ++k)
            if (score(p, k) > score(corner[std::size_t(k)], k)) corner[std::size_t(k)] = p;
    }

    bool strictlyInside(const glm::dvec2& q) const {
        int edges = 0;
        for (std::size_t k = 0; k < 8; ++k) {
            const glm::dvec2 &a = corner[k], &b = corner[(k + 1) % 8];
            if (a == b) continue;
            ++edges;
            if (!(cross(b - a, q - a) > 0.0)) return false;
        }
        return edges >= 3;
    }
};

template <class Visit>
void eachFootprintPoint(const std::vector<TriangleMesh>& meshes, Visit&& visit) {
    for (const TriangleMesh& mesh : meshes)
        for (const glm::vec3& p : mesh.positions)
            if (std::isfinite(p.x) && std::isfinite(p.z)) visit(glm::dvec2(p.x, p.z));
}

// Andrew's monotone chain over points sorted by x, then z, without repeats.
std::vector<glm::dvec2> monotoneChain(std::vector<glm::dvec2> points) {
    std::sort(points.begin(), points.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    std::vector<glm::dvec2> hull(2 * points.size());
    std::size_t k = 0;
    for (const glm::dvec2& p : points) {  // lower chain
        while (k >= 2 && cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0.0) --k;
        hull[k++] = p;
    }
    const std::size_t lower = k + 1;
    for (std::size_t i = points.size() - 1; i-- > 0;) {  // upper chain
        const glm::dvec2& p = points[i];
        while (k >= lower && cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0.0) --k;
        hull[k++] = p;
    }
    hull.resize(k - 1);  // the last point is the first
    return hull;
}

}  // namespace

std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> points) {
    points.erase(std::remove_if(points.begin(), points.end(),
                                [](const glm::dvec2& p) {
                                    return !std::isfinite(p.x) || !std::isfinite(p.y);
                                }),
                 points.end());
    Octagon octagon;
    for (const glm::dvec2& p : points) octagon.add(p);
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const glm::dvec2& p) { return octagon.strictlyInside(p); }),
                 points.end());
    return monotoneChain(std::move(points));
}

glm::dvec2 hullCentroid(std::span<const glm::dvec2> hull) {
    if (hull.empty()) return glm::dvec2(0.0);
    glm::dvec2 mean(0.0);
    for (const glm::dvec2& p : hull) mean += p / double(hull.size());
    double area = 0.0;
    glm::dvec2 sum(0.0);
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const glm::dvec2 a = hull[i] - mean, b = hull[(i + 1) % hull.size()] - mean;
        const double w = cross(a, b);
        area += w;
        sum += w * (a + b);
    }
    if (!(std::abs(area) > 1e-300)) return mean;
    return mean + sum / (3.0 * area);
}

LongAxis longAxis(std::span<const glm::dvec2> hull) {
    LongAxis axis;
    if (hull.empty()) return axis;
    if (hull.size() == 1) {
        axis.start = axis.end = hull[0];
        return axis;
    }
    double bestArea = INFINITY;
    glm::dvec2 centre(0.0);
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const glm::dvec2 edge = hull[(i + 1) % hull.size()] - hull[i];
        if (!(glm::length(edge) > 0.0)) continue;
        const glm::dvec2 u = edge / glm::length(edge), v{-u.y, u.x};
        double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
        for (const glm::dvec2& p : hull) {
            a0 = std::min(a0, glm::dot(p, u));
            a1 = std::max(a1, glm::dot(p, u));
            b0 = std::min(b0, glm::dot(p, v));
            b1 = std::max(b1, glm::dot(p, v));
        }
        const double area = (a1 - a0) * (b1 - b0);
        if (!(area < bestArea)) continue;
        bestArea = area;
        centre = 0.5 * (a0 + a1) * u + 0.5 * (b0 + b1) * v;
        const bool alongU = a1 - a0 >= b1 - b0;
        axis.direction = alongU ? u : v;
        axis.length = alongU ? a1 - a0 : b1 - b0;
        axis.width = alongU ? b1 - b0 : a1 - a0;
    }
    // One sense for the same axis whichever edge found it: towards +x, or +z across x.
    if (axis.direction.x < -1e-9 || (std::abs(axis.direction.x) <= 1e-9 && axis.direction.y < 0))
        axis.direction = -axis.direction;
    const double half = 0.5 * std::max(0.0, axis.length - axis.width);
    axis.start = centre - half * axis.direction;
    axis.end = centre + half * axis.direction;
    return axis;
}

namespace {

// The nearest standoff from the cross-section: `height` between the upper thirds line and the
// bottom framing margin, and `width` (the footprint seen end-on) between the side margins, each
// seen level from that far.
double crossSectionStandoff(double height, double width, const SceneSettings& settings) {
    const double tanHalf =
        std::tan(glm::radians(std::clamp(settings.camera.fovDeg, 1.0, 179.0)) * 0.5);
    const RenderSettings& render = settings.render;
    const double aspect =
        render.height > 0 ? double(render.width) / double(render.height) : 16.0 / 9.0;
    const double margin = std::clamp(settings.evaluation.framingMargin, 0.0, 0.2);
    const double below = 2.0 / 3.0 - margin;
    const double across = 1.0 - 2.0 * margin;
    return std::max(height / (2.0 * tanHalf * below), width / (2.0 * tanHalf * aspect * across));
}

// The fitted ranges in proportion to the nearest standoff, as the built-in scene's are to its
// wreck (docs/own_model.md): its orbit passes 0.9-1.3 wreck radii outside the
// wreck's bounding sphere, so that radius is the standoff / 0.9 here.
constexpr double kStandoffMax = 1.3 / 0.9;
constexpr double kStandoffDelta = 0.077 / 0.9;

// The convex hull of the meshes' vertices on x-z, the octagon filter first: a large model
// shrinks to the points near its outline before anything is sorted.
std::vector<glm::dvec2> meshFootprint(const std::vector<TriangleMesh>& meshes) {
    Octagon octagon;
    eachFootprintPoint(meshes, [&](const glm::dvec2& p) { octagon.add(p); });
    std::vector<glm::dvec2> outline;
    eachFootprintPoint(meshes, [&](const glm::dvec2& p) {
        if (!octagon.strictlyInside(p)) outline.push_back(p);
    });
    return monotoneChain(std::move(outline));
}

double nearestStandoff(const Bounds& subject, const LongAxis& axis, const SceneSettings& settings) {
    const double height = subject.empty() ? 0.0 : double(subject.max.y - subject.min.y);
    const double floor = 1e-6 * std::max(1e-30, subject.empty() ? 1.0 : double(subject.radius()));
    return std::max(crossSectionStandoff(height, axis.width, settings), floor);
}

}  // namespace

double fitFootprintSurroundings(SceneSettings& settings, const std::vector<TriangleMesh>& meshes,
                                const Bounds& subject, double referenceRadius) {
    const std::vector<glm::dvec2> hull = meshFootprint(meshes);
    const LongAxis axis = longAxis(hull);
    const double scale = nearestStandoff(subject, axis, settings) / 0.9 / referenceRadius;
    UnderwaterSettings& water = settings.underwater;
    const double halfLength = 0.5 * axis.length / scale;  // in the reference scene's units
    // At most the extent of 8192 cells a side that scene files may ask for (docs/scene_schema.md).
    water.seafloorExtent = std::min(
        std::max(water.seafloorExtent, halfLength + (water.seafloorExtent - referenceRadius)),
        4096.0 * water.seafloorResolution);
    // A long subject widens the seafloor, not the count of its heights (at most 1025 a side, so
    // a needle-thin model does not build 67M): coarser where it reaches further, as its ripples
    // are shaded, not meshed.
    water.seafloorResolution = std::max(water.seafloorResolution, water.seafloorExtent / 512.0);
    if (halfLength > referenceRadius) water.slope *= referenceRadius / halfLength;
    return scale;
}

void resolveFootprintTrack(SceneSettings& settings, const std::vector<TriangleMesh>& meshes,
                           const Bounds& subject, bool fitToSubject, double groundHeight) {
    OrbitSettings& orbit = settings.orbit;
    if (orbit.shape != OrbitShape::Footprint) return;
    orbit.footprint =
        orbit.footprint.empty() ? meshFootprint(meshes) : convexHull(std::move(orbit.footprint));
    if (orbit.footprint.empty()) orbit.footprint.push_back({orbit.centre.x, orbit.centre.z});
    const LongAxis axis = longAxis(orbit.footprint);
    if (orbit.axis.size() != 2) orbit.axis = {axis.start, axis.end};
    if (!orbit.aimHeightGiven && !subject.empty()) orbit.aimHeight = subject.centre().y;

    const double nearest = nearestStandoff(subject, axis, settings);
    if (fitToSubject) {
        const double r = nearest / 0.9;
        const double cy = subject.empty() ? orbit.aimHeight : double(subject.centre().y);
        orbit.standoffMin = nearest;
        orbit.standoffMax = kStandoffMax * nearest;
        orbit.standoffDelta = kStandoffDelta * nearest;
        orbit.minClearance = 0.11 * r;
        orbit.maxHeight = cy + 1.5 * r;
        CameraSettings& camera = settings.camera;
        camera.heightMin = std::max(groundHeight + 2.0 * orbit.minClearance, cy + 0.2 * r);
        camera.heightMax = cy + 0.8 * r;
        camera.heightDelta = 0.19 * r;
        return;
    }
    // A scene file: what it gives stands, the rest in proportion to it or to the cross-section.
    const double base = orbit.standoffMinGiven   ? orbit.standoffMin
                        : orbit.standoffMaxGiven ? orbit.standoffMax / kStandoffMax
                                                 : nearest;
    if (!orbit.standoffMinGiven) orbit.standoffMin = base;
    if (!orbit.standoffMaxGiven)
        orbit.standoffMax = std::max(orbit.standoffMin, kStandoffMax * base);
    if (!orbit.standoffDeltaGiven) orbit.standoffDelta = kStandoffDelta * base;
}

}  // namespace flypath
