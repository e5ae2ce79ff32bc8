// The score's "why" picture: what the scorer saw, with what it measured drawn on top.
#include "flypath/scoring/overlay.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace flypath {

namespace {

// Colours in the overlay's RGB channel order (OpenCV's drawing does not care about order).
const cv::Scalar kThirdsLineColor(255, 230, 60);
const cv::Scalar kBoxColor(0, 255, 0);
const cv::Scalar kBoxTopColor(255, 40, 200);
const cv::Scalar kLegendTextColor(255, 255, 255);
const cv::Vec3f kFacingTint(40.0f, 110.0f, 255.0f);  // the paper's "blue pixels"
constexpr float kFacingTintAmount = 0.55f;

// Without a colour buffer (mask-detector evaluations shade nothing) the picture comes from the
// normals, lit from the camera, in a base colour per object.
cv::Vec3b shadeFromNormal(std::uint8_t id, float normalZ) {
    cv::Vec3f base;
    switch (id) {
        case kIdNothing:
            return {20, 24, 32};
        case kIdSubject:
            base = {210, 195, 170};
            break;
        case kIdSeafloor:
            base = {140, 135, 120};
            break;
        default:
            base = {110, 150, 120};
            break;
    }
    const float light = 0.25f + 0.75f * std::clamp(normalZ, 0.0f, 1.0f);
    return {cv::saturate_cast<std::uint8_t>(base[0] * light),
            cv::saturate_cast<std::uint8_t>(base[1] * light),
            cv::saturate_cast<std::uint8_t>(base[2] * light)};
}

void drawBackground(const ImageBuffers& view, cv::Mat& canvas) {
    const std::size_t pixels = view.pixelCount();
    const bool haveColor = view.color.size() == 4 * pixels;
    const bool haveNormals = view.normal.size() == 3 * pixels;
    const bool haveIds = view.id.size() == pixels;
    auto* out = canvas.ptr<cv::Vec3b>(0);
    for (std::size_t i = 0; i < pixels; ++i) {
        if (haveColor) {
            out[i] = {linearToSrgb8(view.color[4 * i]), linearToSrgb8(view.color[4 * i + 1]),
                      linearToSrgb8(view.color[4 * i + 2])};
        } else {
            const std::uint8_t id = haveIds ? view.id[i] : std::uint8_t(kIdSubject);
            out[i] = shadeFromNormal(id, haveNormals ? view.normal[3 * i + 2] : 1.0f);
        }
    }
}

void tintFacingPixels(const ImageBuffers& view, double normalThreshold, cv::Mat& canvas) {
    const std::size_t pixels = view.pixelCount();
    if (view.id.size() != pixels || view.normal.size() != 3 * pixels) return;
    auto* out = canvas.ptr<cv::Vec3b>(0);
    const float threshold = static_cast<float>(normalThreshold);
    for (std::size_t i = 0; i < pixels; ++i) {
        if (view.id[i] != kIdSubject || !(view.normal[3 * i + 2] > threshold)) continue;
        const cv::Vec3f mixed =
            cv::Vec3f(out[i]) * (1.0f - kFacingTintAmount) + kFacingTint * kFacingTintAmount;
        out[i] = cv::Vec3b(mixed);
    }
}

void drawThirdsLines(cv::Mat& canvas) {
    const int width = canvas.cols;
    const int height = canvas.rows;
    for (int row : {height / 3, 2 * height / 3}) {
        cv::line(canvas, {0, row}, {width - 1, row}, kThirdsLineColor, 1, cv::LINE_8);
    }
    for (int column : {width / 3, 2 * width / 3}) {
        cv::line(canvas, {column, 0}, {column, height - 1}, kThirdsLineColor, 1, cv::LINE_8);
    }
}

// The box, with its top edge (the row the thirds error measures) two pixels thick and in its
// own colour.
void drawSubjectBox(const PixelBox& box, cv::Mat& canvas) {
    const cv::Rect rect =
        cv::Rect(box.x, box.y, box.width, box.height) & cv::Rect(0, 0, canvas.cols, canvas.rows);
    if (rect.empty()) return;
    cv::rectangle(canvas, rect, kBoxColor, 1, cv::LINE_8);
    const cv::Rect topEdge(rect.x, rect.y, rect.width, std::min(2, rect.height));
    cv::rectangle(canvas, topEdge, kBoxTopColor, cv::FILLED, cv::LINE_8);
}

// Three lines of text in the bottom-left corner on a darkened panel, scaled to the image.
void drawLegend(const ViewScores& scores, cv::Mat& canvas) {
    char lines[3][64];
    std::snprintf(lines[0], sizeof lines[0], "thirds error %.3f", scores.thirdsError);
    std::snprintf(lines[1], sizeof lines[1], "normals %.3f", scores.normalsFraction);
    std::snprintf(lines[2], sizeof lines[2], "weight %.3f", scores.weight);

    const int font = cv::FONT_HERSHEY_SIMPLEX;
    const double scale = std::clamp(canvas.rows / 700.0, 0.3, 1.5);
    const int thickness = scale > 0.8 ? 2 : 1;
    int baseline = 0;
    const cv::Size lineSize = cv::getTextSize(lines[0], font, scale, thickness, &baseline);
    const int margin = std::max(2, lineSize.height / 2);
    const int lineHeight = lineSize.height + baseline + margin;
    const int panelHeight = 3 * lineHeight + margin;
    const int panelWidth = lineSize.width + 2 * margin;
    const cv::Rect panel = cv::Rect(0, canvas.rows - panelHeight, panelWidth, panelHeight) &
                           cv::Rect(0, 0, canvas.cols, canvas.rows);
    if (panel.empty()) return;
    cv::Mat region = canvas(panel);
    region *= 0.35;  // darken, so the text reads over any view
    for (int i = 0; i < 3; ++i) {
        const int baselineRow =
            canvas.rows - panelHeight + margin + (i + 1) * lineHeight - baseline;
        cv::putText(canvas, lines[i], {margin, baselineRow}, font, scale, kLegendTextColor,
                    thickness, cv::LINE_AA);
    }
}

}  // namespace

Rgb8Image drawOverlay(const ImageBuffers& view, const ViewScores& scores,
                      const ScoringSettings& settings) {
    Rgb8Image image;
    if (view.width <= 0 || view.height <= 0) return image;
    image.width = view.width;
    image.height = view.height;
    image.rgb.resize(view.pixelCount() * 3);
    cv::Mat canvas(view.height, view.width, CV_8UC3, image.rgb.data());
    drawBackground(view, canvas);
    tintFacingPixels(view, settings.normalThreshold, canvas);
    drawThirdsLines(canvas);
    if (scores.subjectSeen) drawSubjectBox(scores.bbox, canvas);
    drawLegend(scores, canvas);
    return image;
}

}  // namespace flypath
