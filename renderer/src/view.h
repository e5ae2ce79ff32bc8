#pragma once
// The camera set-up every packet of one render shares.
#include <cmath>
#include <glm/glm.hpp>

#include "flypath/core/camera.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {

struct View {
    glm::dvec3 origin{0.0};
    glm::dmat3 eyeFromWorld{1.0};
    // Primary directions in single precision, as Embree takes them: image point (px, py)
    // (pixels from the top left corner) looks along right * (px * sx - ax) +
    // up * (ay - py * sy) - back, normalized.
    glm::vec3 right{1, 0, 0}, up{0, 1, 0}, back{0, 0, 1};
    float sx = 0, sy = 0, ax = 0, ay = 0;
    // The angle one pixel spans at the image centre: a ray's footprint at distance t is about
    // t * pixelAngle wide (before the surface's slant).
    double pixelAngle = 0.0;
    float shadowBias = 0.0f;  // how far shadow rays start off their surface
};

// The view from `pose` of an image of options' size, in a scene of `scale` (Environment::scale).
inline View makeView(const CameraPose& pose, const RenderOptions& options, double scale) {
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
    v.shadowBias = float(1e-3 * scale);
    return v;
}

}  // namespace flypath
