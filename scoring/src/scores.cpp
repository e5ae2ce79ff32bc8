// Viewpoint scores (docs/scoring.md "The scores"). The renderer's buffers are read in place through
// cv::Mat headers; the only images this file makes are the contour detector's 8-bit ones, and those
// live in thread_local buffers so that scoring a view allocates nothing once warmed up.
#include "flypath/scoring/scores.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace flypath {

ScoringSettings ScoringSettings::from(const EvaluationSettings& evaluation) {
    ScoringSettings settings;
    // The scene loader rejects unknown detector names; anything else here keeps the default.
    settings.detector = evaluation.subjectDetector;
    settings.threshold = evaluation.threshold;
    settings.normalThreshold = evaluation.normalThreshold;
    settings.framing = evaluation.framing;
    settings.framingMargin = evaluation.framingMargin;
    settings.subjectSeenFraction = evaluation.subjectSeenFraction;
    settings.coverageWeight = evaluation.coverageWeight;
    settings.pointFramedDistance = evaluation.pointFramedDistance;
    return settings;
}

ScoringSettings ScoringSettings::from(const SceneSettings& scene) {
    ScoringSettings settings = from(scene.evaluation);
    settings.subjectWeights.clear();
    for (const SubjectSettings& subject : scene.subjects)
        settings.subjectWeights.push_back(subject.weight);
    if (settings.subjectWeights.empty()) settings.subjectWeights.push_back(1.0);
    settings.sidesMayCut = scene.orbit.shape == OrbitShape::Footprint;
    return settings;
}

namespace {

// Linear float -> sRGB 8-bit, giving exactly what the renderer's linearToSrgb8 gives (so the
// contour detector sees the pixels of the PNG a user would look at), from a table: the exact
// curve's pow per channel would cost more than the rest of the detector.
class SrgbEncoder {
public:
    SrgbEncoder() {
        // codeStart_[c] = the smallest linear value whose code is > c, found by bisection on
        // the bit patterns of non-negative floats, which order like the floats themselves.
        const std::uint32_t oneBits = std::bit_cast<std::uint32_t>(1.0f);
        for (int code = 0; code < 255; ++code) {
            std::uint32_t low = 0;
            std::uint32_t high = oneBits;
            while (low < high) {
                const std::uint32_t middle = low + (high - low) / 2;
                if (linearToSrgb8(std::bit_cast<float>(middle)) > code) {
                    high = middle;
                } else {
                    low = middle + 1;
                }
            }
            codeStart_[code] = std::bit_cast<float>(low);
        }
        codeStart_[255] = INFINITY;
        // The bucket of a float is its top 16 bits; each bucket starts at its first value's code
        // and encode() walks up across the (at most one or two) boundaries inside it.
        for (std::uint32_t bucket = 0; bucket < kBuckets; ++bucket) {
            const float first = std::bit_cast<float>(bucket << 16);
            bucketCode_[bucket] = slowEncode(first);
        }
    }

    std::uint8_t encode(float linear) const {
        if (!(linear > 0.0f)) return 0;  // negatives and NaN
        if (linear >= 1.0f) return 255;
        int code = bucketCode_[std::bit_cast<std::uint32_t>(linear) >> 16];
        while (linear >= codeStart_[code]) ++code;
        return static_cast<std::uint8_t>(code);
    }

private:
    static constexpr std::uint32_t kBuckets = (0x3F800000u >> 16) + 1;

    std::uint8_t slowEncode(float linear) const {
        const auto* end = codeStart_.data() + 255;
        return static_cast<std::uint8_t>(std::upper_bound(codeStart_.data(), end, linear) -
                                         codeStart_.data());
    }

    std::array<float, 256> codeStart_{};
    std::array<std::uint8_t, kBuckets> bucketCode_{};
};

const SrgbEncoder& srgbEncoder() {
    static const SrgbEncoder encoder;
    return encoder;
}

// What the id and normal buffers say, in one pass: the subject's pixel count, its exact
// bounding rows and columns, and how many of its pixels face the camera.
struct SubjectScan {
    long subjectPixels = 0;
    long facingPixels = 0;
    int minX = 0, minY = 0, maxX = -1, maxY = -1;
};

SubjectScan scanSubject(const ImageBuffers& view, double normalThreshold) {
    SubjectScan scan;
    const int width = view.width;
    const int height = view.height;
    if (width <= 0 || height <= 0 || view.id.size() != view.pixelCount()) return scan;
    // cv::Mat only takes mutable pointers; nothing here writes through them.
    const cv::Mat ids(height, width, CV_8UC1, const_cast<std::uint8_t*>(view.id.data()));
    const bool haveNormals = view.normal.size() == 3 * view.pixelCount();
    const cv::Mat normals =
        haveNormals ? cv::Mat(height, width, CV_32FC3, const_cast<float*>(view.normal.data()))
                    : cv::Mat();
    const float threshold = static_cast<float>(normalThreshold);
    scan.minX = width;
    scan.minY = height;
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* idRow = ids.ptr<std::uint8_t>(y);
        const cv::Vec3f* normalRow = haveNormals ? normals.ptr<cv::Vec3f>(y) : nullptr;
        int rowMin = width;
        int rowMax = -1;
        long rowCount = 0;
        long rowFacing = 0;
        for (int x = 0; x < width; ++x) {
            if (idRow[x] != kIdSubject) continue;
            rowMin = std::min(rowMin, x);
            rowMax = x;
            ++rowCount;
            if (normalRow && normalRow[x][2] > threshold) ++rowFacing;
        }
        if (rowCount == 0) continue;
        scan.subjectPixels += rowCount;
        scan.facingPixels += rowFacing;
        scan.minX = std::min(scan.minX, rowMin);
        scan.maxX = std::max(scan.maxX, rowMax);
        scan.minY = std::min(scan.minY, y);
        scan.maxY = y;
    }
    return scan;
}

// The paper's detector: linear colour -> sRGB 8-bit -> gray (cv::cvtColor RGB2GRAY, i.e.
// 0.299 R + 0.587 G + 0.114 B in OpenCV's fixed point) -> 5x5 normalized box blur ->
// binary threshold (gray > threshold) -> external contours -> the bounding rectangle with the
// largest area (the first one on ties). Returns false when nothing passes the threshold.
bool detectByContour(const ImageBuffers& view, int threshold, PixelBox& box) {
    const int width = view.width;
    const int height = view.height;
    if (width <= 0 || height <= 0 || view.color.size() != 4 * view.pixelCount()) return false;

    thread_local cv::Mat rgb;
    thread_local cv::Mat gray;
    thread_local cv::Mat blurred;
    thread_local std::vector<std::vector<cv::Point>> contours;

    const cv::Mat color(height, width, CV_32FC4, const_cast<float*>(view.color.data()));
    rgb.create(height, width, CV_8UC3);
    const SrgbEncoder& encoder = srgbEncoder();
    for (int y = 0; y < height; ++y) {
        const cv::Vec4f* in = color.ptr<cv::Vec4f>(y);
        cv::Vec3b* out = rgb.ptr<cv::Vec3b>(y);
        for (int x = 0; x < width; ++x) {
            out[x] = {encoder.encode(in[x][0]), encoder.encode(in[x][1]), encoder.encode(in[x][2])};
        }
    }

    // OpenCV runs its own loops on the TBB pool. Isolation keeps this thread from picking up
    // another view's task while it waits, which would reuse the thread_local images above.
    tbb::this_task_arena::isolate([&] {
        cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
        cv::blur(gray, blurred, cv::Size(5, 5));
        cv::threshold(blurred, blurred, threshold, 255, cv::THRESH_BINARY);
        cv::findContours(blurred, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    });

    long bestArea = -1;
    for (const auto& contour : contours) {
        const cv::Rect rect = cv::boundingRect(contour);
        const long area = long(rect.width) * long(rect.height);
        if (area > bestArea) {
            bestArea = area;
            box = {rect.x, rect.y, rect.width, rect.height};
        }
    }
    return bestArea >= 0;
}

// Each subject's pixels and top row from the `subject` buffer, and the coverage over them.
void scoreSubjects(const ImageBuffers& view, const ScoringSettings& settings, ViewScores& scores) {
    const std::size_t count = settings.subjectWeights.size();
    scores.subjects.assign(count, SubjectScores{});
    std::vector<int> top(count, view.height);
    if (view.subject.size() == view.pixelCount()) {
        for (int y = 0; y < view.height; ++y) {
            const std::uint8_t* row = view.subject.data() + std::size_t(y) * view.width;
            for (int x = 0; x < view.width; ++x) {
                const unsigned s = row[x];
                if (s == 0 || s > count) continue;
                ++scores.subjects[s - 1].pixels;
                top[s - 1] = std::min(top[s - 1], y);
            }
        }
    }
    const double pixels = double(std::max<std::size_t>(1, view.pixelCount()));
    double covered = 0.0, total = 0.0;
    for (std::size_t s = 0; s < count; ++s) {
        SubjectScores& subject = scores.subjects[s];
        subject.pixelsFraction = double(subject.pixels) / pixels;
        subject.seen = subject.pixelsFraction >= settings.subjectSeenFraction;
        if (subject.pixels > 0)
            subject.thirdsError = std::abs(double(top[s]) / double(view.height) - 1.0 / 3.0);
        const double w = settings.subjectWeights[s];
        covered += w * std::min(1.0, subject.pixelsFraction / settings.subjectSeenFraction);
        total += w;
    }
    scores.coverage = total > 0.0 ? covered / total : 1.0;
}

}  // namespace

ViewScores scoreView(const ImageBuffers& view, const ScoringSettings& settings) {
    ViewScores scores;
    const SubjectScan scan = scanSubject(view, settings.normalThreshold);
    scores.subjectPixels = scan.subjectPixels;
    if (view.pixelCount() > 0) {
        scores.normalsFraction = double(scan.facingPixels) / double(view.pixelCount());
    }

    if (settings.detector == Detector::Contour) {
        scores.subjectSeen = detectByContour(view, settings.threshold, scores.bbox);
    } else if (scan.subjectPixels > 0) {
        scores.subjectSeen = true;
        scores.bbox = {scan.minX, scan.minY, scan.maxX - scan.minX + 1, scan.maxY - scan.minY + 1};
    }

    if (scores.subjectSeen) {
        scores.thirdsOffset = double(scores.bbox.y) / double(view.height) - 1.0 / 3.0;
        scores.thirdsError = std::abs(scores.thirdsOffset);
    } else {
        scores.thirdsError = 1.0;
    }
    scores.weight = (1.0 - scores.thirdsError) + scores.normalsFraction;
    if (settings.subjectWeights.size() > 1) scoreSubjects(view, settings, scores);
    return scores;
}

double framingShare(const ScreenRect& rect, int width, int height, double margin) {
    if (!rect.bounded) return 1.0;
    if (rect.empty() || width <= 0 || height <= 0) return 0.0;
    const double m = std::clamp(margin, 0.0, 0.49);
    const double fx0 = m * width, fx1 = (1.0 - m) * width;
    const double fy0 = m * height, fy1 = (1.0 - m) * height;
    const double area = (rect.x1 - rect.x0) * (rect.y1 - rect.y0);
    if (!(area > 0.0) || !std::isfinite(area)) return 1.0;
    const double ix = std::max(0.0, std::min(rect.x1, fx1) - std::max(rect.x0, fx0));
    const double iy = std::max(0.0, std::min(rect.y1, fy1) - std::max(rect.y0, fy0));
    return std::clamp(1.0 - ix * iy / area, 0.0, 1.0);
}

void applyFraming(ViewScores& scores, const ScreenRect& subject, int width, int height,
                  const ScoringSettings& settings) {
    scores.framingPenalty =
        settings.framing ? framingShare(subject, width, height, settings.framingMargin) : 0.0;
}

double framingShareAlong(const ScreenRect& whole, const ScreenRect& betweenSides, int width,
                         int height, double margin) {
    if (width <= 0 || height <= 0) return 0.0;
    const double m = std::clamp(margin, 0.0, 0.49);
    if (whole.bounded && whole.x1 - whole.x0 <= (1.0 - 2.0 * m) * width)
        return framingShare(whole, width, height, margin);
    if (!betweenSides.bounded) return 1.0;
    // Nothing of a subject in view between the sides: wholly outside, as on the ellipse.
    if (betweenSides.empty()) return whole.empty() ? 0.0 : 1.0;
    const double span = betweenSides.y1 - betweenSides.y0;
    if (!std::isfinite(span)) return 1.0;
    const double inside = std::max(
        0.0, std::min(betweenSides.y1, (1.0 - m) * height) - std::max(betweenSides.y0, m * height));
    return std::clamp(1.0 - inside / span, 0.0, 1.0);
}

void applyFraming(ViewScores& scores, const ScreenRect& whole, const ScreenRect& betweenSides,
                  int width, int height, const ScoringSettings& settings) {
    if (!settings.sidesMayCut) return applyFraming(scores, whole, width, height, settings);
    scores.framingPenalty = settings.framing ? framingShareAlong(whole, betweenSides, width, height,
                                                                 settings.framingMargin)
                                             : 0.0;
}

}  // namespace flypath
