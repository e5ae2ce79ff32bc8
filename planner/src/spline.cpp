#include "flypath/planner/spline.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace flypath {
namespace {

// Barry-Goldman pyramid for one Catmull-Rom segment between p[1] and p[2], t in [t[1], t[2]].
glm::dvec3 catmullRom(const glm::dvec3* p, const double* t, double u) {
    const auto lerp = [](const glm::dvec3& a, const glm::dvec3& b, double ta, double tb, double x) {
        return (tb - x) / (tb - ta) * a + (x - ta) / (tb - ta) * b;
    };
    const glm::dvec3 a1 = lerp(p[0], p[1], t[0], t[1], u);
    const glm::dvec3 a2 = lerp(p[1], p[2], t[1], t[2], u);
    const glm::dvec3 a3 = lerp(p[2], p[3], t[2], t[3], u);
    const glm::dvec3 b1 = lerp(a1, a2, t[0], t[2], u);
    const glm::dvec3 b2 = lerp(a2, a3, t[1], t[3], u);
    return lerp(b1, b2, t[1], t[2], u);
}

// Centripetal spacing; coincident keyframes get a tiny step so the pyramid never divides by 0.
double knotStep(const glm::dvec3& a, const glm::dvec3& b) {
    return std::max(std::sqrt(glm::length(b - a)), 1e-9);
}

}  // namespace

CameraSpline::CameraSpline(std::vector<CameraPose> keyframes, int samplesPerSegment)
    : keyframes_(std::move(keyframes)) {
    build(samplesPerSegment);
}

CameraSpline::CameraSpline(std::vector<CameraPose> keyframes, std::vector<glm::dvec3> aims,
                           int samplesPerSegment)
    : keyframes_(std::move(keyframes)) {
    const std::size_t n = keyframes_.size();
    if (n >= 2 && aims.size() == n) {
        // The view of each keyframe as a pitch and a turn from its aim; consecutive yaws kept
        // within half a turn of each other so the interpolation takes the short way round.
        std::vector<glm::dvec3> angles;
        for (std::size_t k = 0; k < n; ++k) {
            double yaw = poseYawFromCentreDeg(keyframes_[k], aims[k]);
            if (k > 0) yaw = angles.back().y + std::remainder(yaw - angles.back().y, 360.0);
            angles.push_back({posePitchDeg(keyframes_[k]), yaw, 0.0});
        }
        aims_.push_back(2.0 * aims[0] - aims[1]);
        angles_.push_back(2.0 * angles[0] - angles[1]);
        for (std::size_t k = 0; k < n; ++k) {
            aims_.push_back(aims[k]);
            angles_.push_back(angles[k]);
        }
        aims_.push_back(2.0 * aims[n - 1] - aims[n - 2]);
        angles_.push_back(2.0 * angles[n - 1] - angles[n - 2]);
    }
    build(samplesPerSegment);
}

void CameraSpline::build(int samplesPerSegment) {
    const std::size_t n = keyframes_.size();
    if (n < 2) return;
    positions_.push_back(2.0 * keyframes_[0].position - keyframes_[1].position);
    directions_.push_back(2.0 * keyframes_[0].direction - keyframes_[1].direction);
    for (const CameraPose& key : keyframes_) {
        positions_.push_back(key.position);
        directions_.push_back(key.direction);
    }
    positions_.push_back(2.0 * keyframes_[n - 1].position - keyframes_[n - 2].position);
    directions_.push_back(2.0 * keyframes_[n - 1].direction - keyframes_[n - 2].direction);
    knots_.resize(positions_.size());
    knots_[1] = 0.0;
    knots_[0] = -knotStep(positions_[0], positions_[1]);
    for (std::size_t i = 2; i < positions_.size(); ++i)
        knots_[i] = knots_[i - 1] + knotStep(positions_[i - 1], positions_[i]);

    // Arc length by dense chords; poseAt inverts this monotone table.
    const int samples = std::max(samplesPerSegment, 1);
    tableLength_.push_back(0.0);
    tableKnot_.push_back(knots_[1]);
    keyframeLength_.push_back(0.0);
    glm::dvec3 previous = keyframes_[0].position;
    for (std::size_t segment = 0; segment + 1 < n; ++segment) {
        const double t0 = knots_[segment + 1];
        const double t1 = knots_[segment + 2];
        for (int j = 1; j <= samples; ++j) {
            const double t = j == samples ? t1 : t0 + (t1 - t0) * j / samples;
            const glm::dvec3 point = poseAtKnot(t).position;
            tableLength_.push_back(tableLength_.back() + glm::length(point - previous));
            tableKnot_.push_back(t);
            previous = point;
        }
        keyframeLength_.push_back(tableLength_.back());
    }
    length_ = tableLength_.back();
}

std::size_t CameraSpline::segmentOfKnot(double t) const {
    // Segment s spans knots_[s + 1] .. knots_[s + 2] (keyframes s and s + 1).
    const std::size_t segments = keyframes_.size() - 1;
    const auto ends = knots_.begin() + 2;  // ends[s] is the end knot of segment s
    return static_cast<std::size_t>(
        std::lower_bound(ends, ends + static_cast<std::ptrdiff_t>(segments - 1), t) - ends);
}

CameraPose CameraSpline::poseAtKnot(double t) const {
    const std::size_t segment = segmentOfKnot(t);
    CameraPose pose = keyframes_[segment];
    pose.position = catmullRom(&positions_[segment], &knots_[segment], t);
    if (!aims_.empty()) {
        const glm::dvec3 aim = catmullRom(&aims_[segment], &knots_[segment], t);
        const glm::dvec3 angles = catmullRom(&angles_[segment], &knots_[segment], t);
        pose.direction = viewDirection(pose.position, aim, angles.y, angles.x);
        return pose;
    }
    const glm::dvec3 direction = catmullRom(&directions_[segment], &knots_[segment], t);
    const double directionLength = glm::length(direction);
    pose.direction =
        directionLength > 1e-12 ? direction / directionLength : keyframes_[segment].direction;
    return pose;
}

double CameraSpline::knotAt(double u) const {
    const double s = std::clamp(u, 0.0, 1.0) * length_;
    auto upper = std::upper_bound(tableLength_.begin(), tableLength_.end(), s);
    if (upper == tableLength_.end()) return tableKnot_.back();
    const std::size_t j = static_cast<std::size_t>(upper - tableLength_.begin());
    const double s0 = tableLength_[j - 1];
    const double s1 = tableLength_[j];
    const double fraction = s1 > s0 ? (s - s0) / (s1 - s0) : 0.0;
    return tableKnot_[j - 1] + fraction * (tableKnot_[j] - tableKnot_[j - 1]);
}

glm::dvec3 CameraSpline::aimAt(double u, const glm::dvec3& fallback) const {
    if (aims_.empty()) return fallback;
    if (length_ <= 0.0) return aims_[1];
    const double t = knotAt(u);
    const std::size_t segment = segmentOfKnot(t);
    return catmullRom(&aims_[segment], &knots_[segment], t);
}

CameraPose CameraSpline::poseAt(double u) const {
    if (keyframes_.empty()) return {};
    if (keyframes_.size() < 2 || length_ <= 0.0) return keyframes_.front();
    return poseAtKnot(knotAt(u));
}

double CameraSpline::keyframeParameter(std::size_t k) const {
    if (length_ <= 0.0 || k >= keyframeLength_.size()) return k == 0 ? 0.0 : 1.0;
    return keyframeLength_[k] / length_;
}

std::size_t CameraSpline::segmentAt(double u) const {
    if (keyframeLength_.size() < 2) return 0;
    const double s = std::clamp(u, 0.0, 1.0) * length_;
    auto upper = std::upper_bound(keyframeLength_.begin(), keyframeLength_.end(), s);
    const auto k = static_cast<std::size_t>(upper - keyframeLength_.begin());
    return std::min(k == 0 ? 0 : k - 1, keyframeLength_.size() - 2);
}

long playbackFrameCount(double fps, double seconds) {
    const double frames = std::round(fps * seconds);
    if (!std::isfinite(frames) || frames < 2.0) return 2;
    // Callers limit frame counts far below this; the clamp keeps the cast defined.
    return static_cast<long>(std::min(frames, 1e15));
}

double playbackFrameParameter(long frame, long count) {
    return count < 2 ? 0.0 : static_cast<double>(frame) / static_cast<double>(count - 1);
}

std::vector<CameraPose> playbackPoses(const CameraSpline& spline, double fps, double seconds) {
    const long count = playbackFrameCount(fps, seconds);
    std::vector<CameraPose> poses(static_cast<std::size_t>(count));
    for (long f = 0; f < count; ++f)
        poses[static_cast<std::size_t>(f)] = spline.poseAt(playbackFrameParameter(f, count));
    return poses;
}

std::vector<glm::dvec3> playbackAims(const CameraSpline& spline, double fps, double seconds,
                                     const glm::dvec3& centre) {
    const long count = playbackFrameCount(fps, seconds);
    std::vector<glm::dvec3> aims(static_cast<std::size_t>(count));
    for (long f = 0; f < count; ++f)
        aims[static_cast<std::size_t>(f)] = spline.aimAt(playbackFrameParameter(f, count), centre);
    return aims;
}

namespace {

std::vector<double> frameClearances(const std::vector<CameraPose>& poses,
                                    const ClearanceQuery& clearance) {
    std::vector<double> result(poses.size());
    // One value per index: the pool's scheduling cannot change the result.
    tbb::parallel_for(std::size_t{0}, poses.size(),
                      [&](std::size_t f) { result[f] = clearance(poses[f].position); });
    return result;
}

PlaybackReport summarize(const std::vector<double>& clearances) {
    PlaybackReport report;
    report.framesChecked = static_cast<long>(clearances.size());
    report.minClearance = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < clearances.size(); ++f) {
        if (clearances[f] < report.minClearance) {
            report.minClearance = clearances[f];
            report.worstFrame = static_cast<long>(f);
        }
    }
    return report;
}

void addFraming(PlaybackReport& report, const std::vector<CameraPose>& poses,
                const FrameThirdsScorer& thirds) {
    if (!thirds) return;
    const std::vector<double> errors = thirds(poses);
    if (errors.empty()) return;
    report.framingChecked = true;
    report.thirdsErrorMin = *std::min_element(errors.begin(), errors.end());
    report.thirdsErrorMax = *std::max_element(errors.begin(), errors.end());
}

// The spline through the keyframes' poses, with their aim points on a footprint track.
CameraSpline keySpline(const std::vector<CameraConfig>& keyframes, const OrbitSettings& orbit,
                       double fovDeg, int samplesPerSegment) {
    std::vector<CameraPose> poses;
    for (const CameraConfig& config : keyframes)
        poses.push_back(poseFromConfig(config, orbit, fovDeg));
    if (orbit.shape == OrbitShape::Ellipse)
        return CameraSpline(std::move(poses), samplesPerSegment);
    std::vector<glm::dvec3> aims;
    for (const CameraConfig& config : keyframes) aims.push_back(aimPoint(config, orbit));
    return CameraSpline(std::move(poses), std::move(aims), samplesPerSegment);
}

}  // namespace

MotionRates measureRates(const std::vector<CameraPose>& poses, const glm::dvec3& centre, double fps,
                         std::vector<std::array<double, 3>>* each) {
    return measureRates(poses, std::vector<glm::dvec3>(poses.size(), centre), fps, each);
}

MotionRates measureRates(const std::vector<CameraPose>& poses, const std::vector<glm::dvec3>& aims,
                         double fps, std::vector<std::array<double, 3>>* each) {
    MotionRates rates;
    if (each) each->assign(poses.size(), {0.0, 0.0, 0.0});
    for (std::size_t f = 1; f < poses.size() && f < aims.size(); ++f) {
        const double pitch = std::abs(posePitchDeg(poses[f]) - posePitchDeg(poses[f - 1])) * fps;
        double turn = poseYawFromCentreDeg(poses[f], aims[f]) -
                      poseYawFromCentreDeg(poses[f - 1], aims[f - 1]);
        turn = std::remainder(turn, 360.0);
        const double yaw = std::abs(turn) * fps;
        const double height = std::abs(poses[f].position.y - poses[f - 1].position.y) * fps;
        if (each) (*each)[f] = {pitch, yaw, height};
        const long frame = static_cast<long>(f);
        if (pitch > rates.pitchDegS) rates.pitchDegS = pitch, rates.pitchFrame = frame;
        if (yaw > rates.yawDegS) rates.yawDegS = yaw, rates.yawFrame = frame;
        if (height > rates.height) rates.height = height, rates.heightFrame = frame;
    }
    return rates;
}

namespace {

// One motion limit: which config value it eases and how its rate is read.
struct MotionLimit {
    const char* name;
    const char* unit;
    double limit;
    double MotionRates::*rate;
    long MotionRates::*frame;
    double CameraConfig::*value;
};

// Eases the keyframes around the fastest frame step of each exceeded limit; false when no
// limit is exceeded.
bool easeMotion(std::vector<CameraConfig>& keyframes, const MotionRates& rates,
                const std::vector<std::size_t>& segments, const PlaybackSettings& settings,
                std::set<int>& eased, std::string& exceeded) {
    const MotionLimit limits[] = {
        {"max_pitch_rate_deg_s", "deg/s", settings.maxPitchRateDegS, &MotionRates::pitchDegS,
         &MotionRates::pitchFrame, &CameraConfig::pitchDeg},
        {"max_yaw_rate_deg_s", "deg/s", settings.maxYawRateDegS, &MotionRates::yawDegS,
         &MotionRates::yawFrame, &CameraConfig::yawDeg},
        {"max_height_rate", "units/s", settings.maxHeightRate, &MotionRates::height,
         &MotionRates::heightFrame, &CameraConfig::height},
    };
    bool any = false;
    for (const MotionLimit& limit : limits) {
        const double rate = rates.*limit.rate;
        if (!(limit.limit > 0.0) || rate <= limit.limit) continue;
        any = true;
        const long frame = rates.*limit.frame;
        exceeded = "frame " + std::to_string(frame) + " changes " + limit.name + " at " +
                   std::to_string(rate) + " " + limit.unit + " (limit " +
                   std::to_string(limit.limit) + ")";
        // The step from frame - 1 to frame lies in this segment (or at its start).
        const std::size_t k =
            std::min(segments[static_cast<std::size_t>(frame)], keyframes.size() - 2);
        double& a = keyframes[k].*limit.value;
        double& b = keyframes[k + 1].*limit.value;
        const double mean = 0.5 * (a + b);
        const double factor = 0.9 * limit.limit / rate;
        a = mean + (a - mean) * factor;
        b = mean + (b - mean) * factor;
        eased.insert(static_cast<int>(k));
        eased.insert(static_cast<int>(k + 1));
    }
    return any;
}

}  // namespace

PlaybackReport checkPlayback(const CameraSpline& spline, const PlaybackSettings& settings,
                             const ClearanceQuery& clearance, const FrameThirdsScorer& thirds) {
    const std::vector<CameraPose> poses = playbackPoses(spline, settings.fps, settings.seconds);
    PlaybackReport report = summarize(frameClearances(poses, clearance));
    report.rates = measureRates(
        poses, playbackAims(spline, settings.fps, settings.seconds, settings.centre), settings.fps);
    addFraming(report, poses, thirds);
    return report;
}

Expected<RepairedPath> repairForPlayback(std::vector<CameraConfig> keyframes,
                                         const OrbitSettings& orbit, double fovDeg,
                                         const PlaybackSettings& settings,
                                         const ClearanceQuery& clearance,
                                         const FrameThirdsScorer& thirds) {
    if (keyframes.size() < 2) return Error::runtime("playback: a path needs at least 2 keyframes");
    RepairedPath repaired;
    std::set<int> raised, eased;
    int easings = 0;
    for (int attempt = 0;; ++attempt) {
        const CameraSpline spline = keySpline(keyframes, orbit, fovDeg, settings.samplesPerSegment);
        const long count = playbackFrameCount(settings.fps, settings.seconds);
        std::vector<CameraPose> poses(static_cast<std::size_t>(count));
        std::vector<glm::dvec3> aims(poses.size());
        std::vector<std::size_t> segments(poses.size());
        for (long f = 0; f < count; ++f) {
            const double u = playbackFrameParameter(f, count);
            poses[static_cast<std::size_t>(f)] = spline.poseAt(u);
            aims[static_cast<std::size_t>(f)] = spline.aimAt(u, settings.centre);
            segments[static_cast<std::size_t>(f)] = spline.segmentAt(u);
        }
        const std::vector<double> clearances = frameClearances(poses, clearance);
        PlaybackReport report = summarize(clearances);
        if (report.minClearance >= settings.minClearance) {
            report.rates = measureRates(poses, aims, settings.fps);
            std::string exceeded;
            if (easeMotion(keyframes, report.rates, segments, settings, eased, exceeded)) {
                if (++easings > settings.easeAttempts) {
                    // Easing moves keyframe values towards each other; what it cannot slow is
                    // the pitch the spline adds between keyframes far apart on the orbit.
                    return Error::runtime(
                        "playback: " + exceeded + " and easing the keyframes (" +
                        std::to_string(settings.easeAttempts) +
                        " rounds) did not slow it; more keyframes (planner.nodes) shorten the "
                        "turns between them, or raise the limit");
                }
                --attempt;  // easing rounds do not use up the clearance repair's attempts
                continue;
            }
            addFraming(report, poses, thirds);
            repaired.keyframes = std::move(keyframes);
            repaired.raisedKeyframes.assign(raised.begin(), raised.end());
            repaired.easedKeyframes.assign(eased.begin(), eased.end());
            repaired.attempts = attempt;
            repaired.report = report;
            return repaired;
        }
        // Raise the two keyframes around every offending frame by the largest shortfall seen
        // in their segment; the spline moves with its control points.
        std::vector<double> raise(keyframes.size(), 0.0);
        for (std::size_t f = 0; f < clearances.size(); ++f) {
            const double shortfall = settings.minClearance - clearances[f];
            if (!(shortfall > 0.0)) continue;
            const double amount = shortfall + settings.repairMargin;
            raise[segments[f]] = std::max(raise[segments[f]], amount);
            raise[segments[f] + 1] = std::max(raise[segments[f] + 1], amount);
        }
        bool moved = false;
        for (std::size_t k = 0; k < keyframes.size() && attempt < settings.repairAttempts; ++k) {
            if (raise[k] <= 0.0) continue;
            const double height = std::min(keyframes[k].height + raise[k], settings.maxHeight);
            if (height > keyframes[k].height) {
                keyframes[k].height = height;
                raised.insert(static_cast<int>(k));
                moved = true;
            }
        }
        if (!moved) {
            return Error::runtime(
                "playback: frame " + std::to_string(report.worstFrame) + " of " +
                std::to_string(report.framesChecked) + " passes " +
                std::to_string(report.minClearance) + " from geometry (min_clearance " +
                std::to_string(settings.minClearance) + ") and raising the keyframes (" +
                std::to_string(attempt) + " attempts, max_height " +
                std::to_string(settings.maxHeight) + ") did not clear it");
        }
    }
}

}  // namespace flypath
