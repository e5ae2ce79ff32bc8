#pragma once
// Playback: a centripetal Catmull-Rom spline (alpha 0.5) through the keyframe positions and view
// directions, re-parameterized by arc length so the camera flies at constant speed, and the
// per-frame check (clearance, framing) with repair of paths that dip into geometry.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/expected.h"

namespace flypath {

class CameraSpline {
public:
    // Needs at least two keyframes (fewer gives a constant pose). Open curve: the phantom end
    // points are the reflections of the second and second-to-last keyframes. The arc-length
    // table holds samplesPerSegment samples per keyframe segment.
    explicit CameraSpline(std::vector<CameraPose> keyframes, int samplesPerSegment = 256);
    // With the point each keyframe aims at (a footprint track, docs/camera_track.md): the aim
    // points, pitches and yaws (the turns from the aims) are interpolated on the same knots as
    // the positions, and each pose looks from its position towards its aim, so the view turns
    // smoothly round the subject instead of swinging between keyframe directions.
    CameraSpline(std::vector<CameraPose> keyframes, std::vector<glm::dvec3> aims,
                 int samplesPerSegment = 256);

    double length() const { return length_; }
    // u in [0, 1] is the arc-length fraction: equal steps of u are equal distances flown.
    CameraPose poseAt(double u) const;
    // The u at which keyframe k is passed (exactly through its position and direction).
    double keyframeParameter(std::size_t k) const;
    std::size_t keyframeCount() const { return keyframes_.size(); }
    const std::vector<CameraPose>& keyframes() const { return keyframes_; }
    // The keyframe segment [k, k+1] that u falls in.
    std::size_t segmentAt(double u) const;
    bool hasAims() const { return !aims_.empty(); }
    // The interpolated aim at u (what the yaw is measured from); `fallback` without aims.
    glm::dvec3 aimAt(double u, const glm::dvec3& fallback) const;

private:
    CameraPose poseAtKnot(double t) const;  // t in the knot parameter (centripetal)
    double knotAt(double u) const;          // the knot parameter at arc-length fraction u
    std::size_t segmentOfKnot(double t) const;
    void build(int samplesPerSegment);

    std::vector<CameraPose> keyframes_;
    std::vector<glm::dvec3> positions_;   // phantom, keyframes..., phantom
    std::vector<glm::dvec3> directions_;  // same layout
    std::vector<glm::dvec3> aims_;        // same layout, or empty
    std::vector<glm::dvec3> angles_;      // with aims: (pitch, yaw, 0) in degrees, same layout
    std::vector<double> knots_;           // same layout
    std::vector<double> tableLength_;     // cumulative arc length at each table sample
    std::vector<double> tableKnot_;       // knot parameter at each table sample
    std::vector<double> keyframeLength_;  // arc length at each keyframe
    double length_ = 0.0;
};

// Frame f of a playback of `count` frames sits at u = f / (count - 1): first and last frames
// are the first and last keyframes. count = round(fps * seconds), at least 2.
long playbackFrameCount(double fps, double seconds);
double playbackFrameParameter(long frame, long count);
std::vector<CameraPose> playbackPoses(const CameraSpline& spline, double fps, double seconds);
// The aim of each of those frames: the spline's, or `centre` when it has none.
std::vector<glm::dvec3> playbackAims(const CameraSpline& spline, double fps, double seconds,
                                     const glm::dvec3& centre);

// Distance from a point to the nearest surface (ground included); must be thread-safe, it is
// called from the TBB pool.
using ClearanceQuery = std::function<double(const glm::dvec3& point)>;
// Thirds error of each frame pose, in order (optional: the framing part of the check).
using FrameThirdsScorer = std::function<std::vector<double>(const std::vector<CameraPose>&)>;
// The width in pixels, at the render's aspect, of the frames the framing check scores (and the
// report charts): small, since the check is a report over every played frame.
inline constexpr int kFramingCheckWidth = 160;

struct PlaybackSettings {
    double fps = 30.0;           // RenderSettings::fps
    double seconds = 15.0;       // RenderSettings::seconds
    double minClearance = 1.5;   // OrbitSettings::minClearance
    double maxHeight = 20.0;     // OrbitSettings::maxHeight: repair never raises above it
    int repairAttempts = 8;      // rounds of raise-and-recheck before the path is rejected
    double repairMargin = 0.25;  // extra height (scene units) on top of each frame's shortfall
    int samplesPerSegment = 256;
    // Motion limits (CameraSettings; 0: none), measured over the played frames. Yaw is the
    // view's turn from the direction to `centre` (the orbit centre), or to the frame's aim
    // point when the spline has aims.
    glm::dvec3 centre{0.0};
    double maxPitchRateDegS = 0.0;
    double maxYawRateDegS = 0.0;
    double maxHeightRate = 0.0;
    int easeAttempts = 12;  // rounds of easing the keyframes of too fast segments
};

// The fastest pitch, yaw and height changes between consecutive frames, per second, and the
// frame (the later of the two) where each happens.
struct MotionRates {
    double pitchDegS = 0.0;
    double yawDegS = 0.0;
    double height = 0.0;
    long pitchFrame = 0, yawFrame = 0, heightFrame = 0;
};
// Rates of every frame step (frame f >= 1 against f - 1), in scene units and degrees a second;
// `each`, when given, gets one {pitch, yaw, height} rate per frame (0 for frame 0).
MotionRates measureRates(const std::vector<CameraPose>& poses, const glm::dvec3& centre, double fps,
                         std::vector<std::array<double, 3>>* each = nullptr);
// The same with the yaw of frame f measured from aims[f] (one per pose).
MotionRates measureRates(const std::vector<CameraPose>& poses, const std::vector<glm::dvec3>& aims,
                         double fps, std::vector<std::array<double, 3>>* each = nullptr);

struct PlaybackReport {
    double minClearance = 0.0;
    long worstFrame = 0;
    long framesChecked = 0;
    bool framingChecked = false;
    double thirdsErrorMin = 0.0;
    double thirdsErrorMax = 0.0;
    MotionRates rates;
};

// Checks every frame of the playback (not just the keyframes).
PlaybackReport checkPlayback(const CameraSpline& spline, const PlaybackSettings& settings,
                             const ClearanceQuery& clearance, const FrameThirdsScorer& thirds = {});

struct RepairedPath {
    std::vector<CameraConfig> keyframes;  // heights possibly raised
    std::vector<int> raisedKeyframes;     // indices whose height changed, ascending
    std::vector<int> easedKeyframes;      // indices the motion limits eased, ascending
    int attempts = 0;                     // repair rounds used (0: the path was clear)
    PlaybackReport report;                // of the final spline
};

// Builds the spline through the keyframe poses (with their aim points on a footprint track),
// checks clearance at every frame and, while
// some frame is closer than minClearance, raises the two keyframes around each offending frame
// by its shortfall plus repairMargin (up to maxHeight) and checks again. Fails with
// Error::runtime, naming the frame and its clearance, if repairAttempts rounds do not clear it.
// Then, while a motion limit is exceeded on some frame step, the pitch (yaw, height) of the two
// keyframes around the fastest step move towards each other so that step slows to 90% of the
// limit, and everything is checked again; a limit that easeAttempts rounds do not meet is an
// Error::runtime naming the frame and the rate. The framing scorer runs once, on the final
// spline.
Expected<RepairedPath> repairForPlayback(std::vector<CameraConfig> keyframes,
                                         const OrbitSettings& orbit, double fovDeg,
                                         const PlaybackSettings& settings,
                                         const ClearanceQuery& clearance,
                                         const FrameThirdsScorer& thirds = {});

}  // namespace flypath
