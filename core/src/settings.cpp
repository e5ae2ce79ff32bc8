// Names of the settings' enums, as scene files, path.json and the command line spell them: one
// table an enum, read both ways.
#include "flypath/core/settings.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

namespace flypath {

namespace {

constexpr std::pair<Detector, const char*> kDetectorNames[] = {
    {Detector::Mask, "mask"},
    {Detector::Contour, "contour"},
};

constexpr std::pair<Criterion, const char*> kCriterionNames[] = {
    {Criterion::Thirds, "thirds"}, {Criterion::Normals, "normals"}, {Criterion::Combo, "combo"},
    {Criterion::Flat, "flat"},     {Criterion::Random, "random"},
};

template <class Enum, std::size_t N>
std::optional<Enum> parseName(const std::pair<Enum, const char*> (&table)[N],
                              const std::string& name) {
    for (const auto& [value, text] : table)
        if (name == text) return value;
    return std::nullopt;
}

template <class Enum, std::size_t N>
const char* nameOf(const std::pair<Enum, const char*> (&table)[N], Enum value) {
    for (const auto& [entry, text] : table)
        if (entry == value) return text;
    return table[0].second;
}

}  // namespace

std::optional<Detector> parseDetector(const std::string& name) {
    return parseName(kDetectorNames, name);
}
std::optional<Criterion> parseCriterion(const std::string& name) {
    return parseName(kCriterionNames, name);
}
const char* detectorName(Detector detector) { return nameOf(kDetectorNames, detector); }
const char* criterionName(Criterion criterion) { return nameOf(kCriterionNames, criterion); }

int heightForRenderAspect(int width, const RenderSettings& render) {
    if (render.width <= 0 || render.height <= 0) return std::max(1, width * 3 / 4);
    const double height = double(width) * double(render.height) / double(render.width);
    return std::max(1, int(std::lround(height)));
}

void resolveEvaluationSize(EvaluationSettings& evaluation, const RenderSettings& render) {
    if (evaluation.height <= 0) evaluation.height = heightForRenderAspect(evaluation.width, render);
}

}  // namespace flypath
