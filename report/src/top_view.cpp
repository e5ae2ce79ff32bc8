// The top view: its frame, the render from above, and each layer drawn over it.
#include "top_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/constants.hpp>
#include <sstream>
#include <vector>

#include "flypath/assets/image_io.h"
#include "flypath/core/camera_track.h"
#include "flypath/pipeline/playback.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/planner/spline.h"
#include "flypath/report/html.h"
#include "report_failure.h"

namespace flypath::report_page {

namespace {

struct TopViewFrame {
    double minX = 0, minZ = 0, spanX = 1, spanZ = 1;
    int width = 960, height = 720;
    double sx(double x) const { return (x - minX) / spanX * width; }
    double sy(double z) const { return (z - minZ) / spanZ * height; }
};

// Samples of a footprint track's loop (docs/camera_track.md) in the top view.
constexpr int kLoopSamples = 240;

TopViewFrame topViewFrame(const PathFile& path, const Bounds& subject) {
    const OrbitSettings& orbit = path.orbit;
    double minX = orbit.centre.x - orbit.radiusMax, maxX = orbit.centre.x + orbit.radiusMax;
    double minZ = orbit.centre.z - orbit.zScale * orbit.radiusMax;
    double maxZ = orbit.centre.z + orbit.zScale * orbit.radiusMax;
    if (orbit.shape == OrbitShape::Footprint) {
        const FootprintTrack track(orbit);
        minX = minZ = INFINITY;
        maxX = maxZ = -INFINITY;
        for (int i = 0; i < kLoopSamples; ++i) {
            const glm::dvec2 p = track.ground(double(i) / kLoopSamples, orbit.standoffMax);
            minX = std::min(minX, p.x), maxX = std::max(maxX, p.x);
            minZ = std::min(minZ, p.y), maxZ = std::max(maxZ, p.y);
        }
    }
    if (!subject.empty()) {
        minX = std::min(minX, double(subject.min.x));
        maxX = std::max(maxX, double(subject.max.x));
        minZ = std::min(minZ, double(subject.min.z));
        maxZ = std::max(maxZ, double(subject.max.z));
    }
    for (const PathKeyframe& key : path.keyframes) {
        minX = std::min(minX, key.pose.position.x);
        maxX = std::max(maxX, key.pose.position.x);
        minZ = std::min(minZ, key.pose.position.z);
        maxZ = std::max(maxZ, key.pose.position.z);
    }
    const double pad = 0.1 * std::max(maxX - minX, maxZ - minZ);
    TopViewFrame frame;
    frame.minX = minX - pad;
    frame.minZ = minZ - pad;
    frame.spanX = std::max(1e-6, maxX - minX + 2 * pad);
    frame.spanZ = std::max(1e-6, maxZ - minZ + 2 * pad);
    frame.width = 960;
    frame.height = std::clamp(int(std::lround(960 * frame.spanZ / frame.spanX)), 240, 1400);
    frame.spanZ = frame.spanX * frame.height / frame.width;  // square pixels
    frame.minZ = 0.5 * (minZ + maxZ) - 0.5 * frame.spanZ;
    return frame;
}

// The scene from straight above, without water haze or caustics (as the paper's Figure 1),
// framed so that the plane through the orbit centre maps exactly onto the SVG coordinates.
std::string topViewImage(const RenderScene& scene, const PathFile& path, const TopViewFrame& frame,
                         bool quiet) {
    SceneSettings clear = scene.settings();
    clear.underwater.fogDensity = 0.0;
    clear.underwater.causticsStrength = 0.0;
    clear.underwater.absorption = glm::dvec3(0.0);
    Expected<RenderScene> built = loadRenderScene(clear);
    if (!built) {
        if (!quiet)
            std::fprintf(stderr, "report: no top view image (%s)\n", built.error().message.c_str());
        return {};
    }
    constexpr double kFovDeg = 20.0;  // narrow: little parallax between seafloor and cameras
    const double halfZ = 0.5 * frame.spanZ;
    const double distance = halfZ / std::tan(glm::radians(0.5 * kFovDeg));
    CameraPose pose;
    pose.position = {frame.minX + 0.5 * frame.spanX, path.orbit.centre.y + distance,
                     frame.minZ + 0.5 * frame.spanZ};
    pose.direction = {0.0, -1.0, 0.0};
    pose.up = {0.0, 0.0, -1.0};  // image right = +x, image down = +z: the SVG's axes
    pose.fovDeg = kFovDeg;
    // Anti-aliased as a still is (docs/rendering.md "Sampling"), up to 8 samples where the
    // seafloor's rocks, the subject and the seaweed have edges.
    RenderSettings settings;
    settings.width = frame.width;
    settings.height = frame.height;
    settings.spp = 8;
    const RenderOptions options = frameRenderOptions(settings);
    ImageBuffers image;
    built->render(pose, options, image);
    return dataUri(image.width, image.height, toRgb8(image));
}

// The allowed band of the orbit: between radius_min and radius_max.
std::string ellipsePoints(const TopViewFrame& frame, const OrbitSettings& orbit, double radius,
                          bool reverse) {
    std::ostringstream points;
    const int steps = 180;
    for (int i = 0; i <= steps; ++i) {
        const int j = reverse ? steps - i : i;
        const double angle = glm::radians(orbit.arcDeg * j / steps);
        points << num(frame.sx(orbit.centre.x + radius * std::cos(angle))) << ","
               << num(frame.sy(orbit.centre.z + orbit.zScale * radius * std::sin(angle))) << " ";
    }
    return points.str();
}

// The band between a track's loops at distances `low` and `high` from it, filled, with both
// loops dashed; `points(distance, reverse)` gives a loop's SVG points.
template <class Points>
std::string dashedBand(const Points& points, double low, double high) {
    std::ostringstream svg;
    svg << "<polygon points=\"" << points(high, false) << points(low, true)
        << "\" fill=\"#ffffff\" fill-opacity=\"0.18\" fill-rule=\"evenodd\" stroke=\"none\"/>";
    for (double distance : {low, high})
        svg << "<polyline points=\"" << points(distance, false)
            << "\" fill=\"none\" stroke=\"#ffffff\" stroke-opacity=\"0.75\" stroke-width=\"1.2\" "
               "stroke-dasharray=\"6 5\"/>";
    return svg.str();
}

std::string orbitBand(const TopViewFrame& frame, const OrbitSettings& orbit) {
    return dashedBand(
        [&](double radius, bool reverse) { return ellipsePoints(frame, orbit, radius, reverse); },
        orbit.radiusMin, orbit.radiusMax);
}

// A footprint track's loop at `standoff` as SVG points, `reverse` to close a band with its other
// edge.
std::string loopPoints(const TopViewFrame& frame, const FootprintTrack& track, double standoff,
                       bool reverse) {
    std::ostringstream points;
    for (int i = 0; i <= kLoopSamples; ++i) {
        const int j = reverse ? kLoopSamples - i : i;
        const glm::dvec2 p = track.ground(double(j) / kLoopSamples, standoff);
        points << num(frame.sx(p.x)) << "," << num(frame.sy(p.y)) << " ";
    }
    return points.str();
}

// A footprint track's band between standoff_min and standoff_max, drawn as the ellipse's is,
// the footprint's outline and its long axis.
std::string footprintBand(const TopViewFrame& frame, const OrbitSettings& orbit) {
    const FootprintTrack track(orbit);
    std::ostringstream svg;
    svg << dashedBand(
        [&](double standoff, bool reverse) { return loopPoints(frame, track, standoff, reverse); },
        orbit.standoffMin, orbit.standoffMax);
    svg << "<polygon points=\"";
    for (const glm::dvec2& p : orbit.footprint)
        svg << num(frame.sx(p.x)) << "," << num(frame.sy(p.y)) << " ";
    svg << "\" fill=\"none\" stroke=\"#ffffff\" stroke-opacity=\"0.6\" stroke-width=\"1.2\"/>";
    if (orbit.axis.size() == 2) {
        svg << "<line x1=\"" << num(frame.sx(orbit.axis[0].x)) << "\" y1=\""
            << num(frame.sy(orbit.axis[0].y)) << "\" x2=\"" << num(frame.sx(orbit.axis[1].x))
            << "\" y2=\"" << num(frame.sy(orbit.axis[1].y))
            << "\" stroke=\"#ffd23f\" stroke-width=\"2.5\" stroke-linecap=\"round\"/>";
    }
    return svg.str();
}

// On a footprint track, a dashed line from each keyframe to the point it aims at, marked x.
std::string aimLines(const PathFile& path, const TopViewFrame& frame) {
    std::ostringstream svg;
    for (const PathKeyframe& key : path.keyframes) {
        if (!key.aim) continue;
        const double x = frame.sx(key.pose.position.x), y = frame.sy(key.pose.position.z);
        const double ax = frame.sx(key.aim->x), ay = frame.sy(key.aim->z);
        svg << "<line x1=\"" << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(ax)
            << "\" y2=\"" << num(ay)
            << "\" stroke=\"#ffd23f\" stroke-width=\"1.2\" stroke-opacity=\"0.8\" "
               "stroke-dasharray=\"4 3\"/>";
        svg << "<path d=\"M" << num(ax - 4) << " " << num(ay - 4) << "l8 8M" << num(ax - 4) << " "
            << num(ay + 4) << "l8 -8\" stroke=\"#ffd23f\" stroke-width=\"1.5\"/>";
    }
    return svg.str();
}

// The subject's bounding-box footprint; with several subjects each one's, named; the points of
// interest as labelled diamonds; and the orbit centre (the ellipse's: a footprint track aims
// at its axis).
std::string subjectsAndPoints(const RenderScene& scene, const PathFile& path,
                              const TopViewFrame& frame) {
    const Bounds& subject = scene.subjectBounds();
    std::ostringstream svg;
    if (!subject.empty()) {
        svg << "<rect x=\"" << num(frame.sx(subject.min.x)) << "\" y=\""
            << num(frame.sy(subject.min.z)) << "\" width=\""
            << num(frame.sx(subject.max.x) - frame.sx(subject.min.x)) << "\" height=\""
            << num(frame.sy(subject.max.z) - frame.sy(subject.min.z))
            << "\" fill=\"none\" stroke=\"#7CFC8A\" stroke-width=\"2\" stroke-dasharray=\"8 4\"/>";
    }
    const std::vector<Bounds>& each = scene.subjectBoundsEach();
    if (each.size() > 1) {
        for (std::size_t i = 0; i < each.size(); ++i) {
            if (each[i].empty()) continue;
            const std::string name = i < path.subjectNames.size() ? path.subjectNames[i] : "";
            svg << "<rect x=\"" << num(frame.sx(each[i].min.x)) << "\" y=\""
                << num(frame.sy(each[i].min.z)) << "\" width=\""
                << num(frame.sx(each[i].max.x) - frame.sx(each[i].min.x)) << "\" height=\""
                << num(frame.sy(each[i].max.z) - frame.sy(each[i].min.z))
                << "\" fill=\"#7CFC8A\" fill-opacity=\"0.12\" stroke=\"#7CFC8A\" "
                   "stroke-width=\"1.5\"/><text x=\""
                << num(frame.sx(each[i].min.x)) << "\" y=\"" << num(frame.sy(each[i].min.z) - 4)
                << "\" font-size=\"12\" fill=\"#ffffff\">" << htmlEscape(name) << "</text>";
        }
    }
    for (const PathPoint& point : path.points) {
        const double px = frame.sx(point.position.x), pz = frame.sy(point.position.z);
        svg << "<path d=\"M" << num(px) << " " << num(pz - 7) << "l7 7l-7 7l-7 -7z\" "
            << "fill=\"#ffd23f\" stroke=\"#1b1b1b\" stroke-width=\"1.2\"/><text x=\"" << num(px + 9)
            << "\" y=\"" << num(pz + 4) << "\" font-size=\"12\" fill=\"#ffd23f\">"
            << htmlEscape(point.name) << "</text>";
    }
    if (path.orbit.shape == OrbitShape::Ellipse) {
        const double cx = frame.sx(path.orbit.centre.x), cz = frame.sy(path.orbit.centre.z);
        svg << "<path d=\"M" << num(cx - 7) << " " << num(cz) << "h14M" << num(cx) << " "
            << num(cz - 7) << "v14\" stroke=\"#ffffff\" stroke-width=\"2\"/>";
    }
    return svg.str();
}

// The flown spline, sampled finely, and the direction of travel halfway between the first two
// keyframes.
std::string flownSpline(const PathFile& path, const TopViewFrame& frame) {
    std::ostringstream svg;
    const CameraSpline spline = splineFor(path);
    svg << "<polyline points=\"";
    const int samples = 600;
    for (int i = 0; i <= samples; ++i) {
        const glm::dvec3 p = spline.poseAt(double(i) / samples).position;
        svg << num(frame.sx(p.x)) << "," << num(frame.sy(p.z)) << " ";
    }
    svg << "\" fill=\"none\" stroke=\"#ff3d9a\" stroke-width=\"3\" stroke-linejoin=\"round\"/>";
    if (path.keyframes.size() >= 2) {
        const double u = 0.5 * (spline.keyframeParameter(0) + spline.keyframeParameter(1));
        const glm::dvec3 a = spline.poseAt(u).position;
        const glm::dvec3 b = spline.poseAt(std::min(1.0, u + 0.01)).position;
        const double angle =
            std::atan2(frame.sy(b.z) - frame.sy(a.z), frame.sx(b.x) - frame.sx(a.x));
        svg << "<g transform=\"translate(" << num(frame.sx(a.x)) << " " << num(frame.sy(a.z))
            << ") rotate(" << num(glm::degrees(angle))
            << ")\"><path d=\"M-9 -8 L9 0 L-9 8 Z\" fill=\"#ff3d9a\" stroke=\"#ffffff\" "
               "stroke-width=\"1.5\"/></g>";
    }
    return svg.str();
}

// Keyframes: where the camera is and which way it looks.
std::string keyframeMarks(const PathFile& path, const TopViewFrame& frame,
                          const QualityScale& scale) {
    std::ostringstream svg;
    for (const PathKeyframe& key : path.keyframes) {
        const glm::dvec3 p = key.pose.position;
        glm::dvec2 look{key.pose.direction.x, key.pose.direction.z};
        if (glm::length(look) > 1e-9) look = glm::normalize(look);
        const double x = frame.sx(p.x), y = frame.sy(p.z);
        svg << "<line x1=\"" << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x + 30 * look.x)
            << "\" y2=\"" << num(y + 30 * look.y)
            << "\" stroke=\"#ffffff\" stroke-width=\"2\" stroke-opacity=\"0.85\"/>";
        svg << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"11\" fill=\""
            << scale.colour(key.quality) << "\" stroke=\"#ffffff\" stroke-width=\"2\"/>";
        svg << "<text x=\"" << num(x) << "\" y=\"" << num(y + 4)
            << "\" font-size=\"11\" font-weight=\"700\" text-anchor=\"middle\" fill=\""
            << (scale.fraction(key.quality) > 0.55 ? "#111111" : "#ffffff") << "\">" << key.index
            << "</text>";
    }
    return svg.str();
}

// A scale bar of a round length near a fifth of the width, and the colour scale.
std::string legend(const TopViewFrame& frame, const QualityScale& scale) {
    std::ostringstream svg;
    const double barLength = tickStep(frame.spanX / 5, 1);
    const double barPixels = barLength / frame.spanX * frame.width;
    svg << "<g transform=\"translate(16 " << frame.height - 18 << ")\">"
        << "<rect x=\"-6\" y=\"-20\" width=\"" << num(barPixels + 80)
        << "\" height=\"30\" rx=\"4\" fill=\"#000000\" fill-opacity=\"0.45\"/>"
        << "<path d=\"M0 0h" << num(barPixels) << "\" stroke=\"#ffffff\" stroke-width=\"3\"/>"
        << "<text x=\"" << num(barPixels + 6) << "\" y=\"4\" font-size=\"12\" fill=\"#ffffff\">"
        << formatNumber(barLength, decimalsFor(barLength)) << " units</text></g>";
    svg << "<g transform=\"translate(" << frame.width - 190 << " 18)\">"
        << "<rect x=\"-10\" y=\"-14\" width=\"190\" height=\"50\" rx=\"4\" fill=\"#ffffff\" "
           "fill-opacity=\"0.85\"/>"
        << colourBar(scale, "topQuality", 5, 5) << "</g>";
    return svg.str();
}

}  // namespace

std::string topViewSvg(const RenderScene& scene, const PathFile& path, const QualityScale& scale,
                       bool image, bool quiet) {
    const TopViewFrame frame = topViewFrame(path, scene.subjectBounds());
    std::ostringstream svg;
    svg << "<svg viewBox=\"0 0 " << frame.width << " " << frame.height << "\" width=\""
        << frame.width << "\" height=\"" << frame.height
        << "\" role=\"img\" aria-label=\"Top view of the camera path\">";
    svg << "<rect width=\"" << frame.width << "\" height=\"" << frame.height
        << "\" fill=\"#2b4a52\"/>";
    if (image) {
        const std::string uri = topViewImage(scene, path, frame, quiet);
        if (!uri.empty())
            svg << "<image x=\"0\" y=\"0\" width=\"" << frame.width << "\" height=\""
                << frame.height << "\" href=\"" << uri << "\"/>";
    }
    const bool footprint = path.orbit.shape == OrbitShape::Footprint;
    svg << (footprint ? footprintBand(frame, path.orbit) : orbitBand(frame, path.orbit))
        << subjectsAndPoints(scene, path, frame) << flownSpline(path, frame)
        << (footprint ? aimLines(path, frame) : std::string()) << keyframeMarks(path, frame, scale)
        << legend(frame, scale);
    svg << "</svg>";
    return svg.str();
}

}  // namespace flypath::report_page
