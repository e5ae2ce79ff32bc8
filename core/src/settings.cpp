// Names of the settings' enums, as scene files, path.json and the command line spell them: one
// table an enum, read both ways (parseEnum, enumName in settings.h).
#include "flypath/core/settings.h"

#include <algorithm>
#include <cmath>

namespace flypath {

namespace {

constexpr EnumName<Detector> kDetectorNames[] = {
    {Detector::Mask, "mask"},
    {Detector::Contour, "contour"},
};

constexpr EnumName<Criterion> kCriterionNames[] = {
    {Criterion::Thirds, "thirds"}, {Criterion::Normals, "normals"}, {Criterion::Combo, "combo"},
    {Criterion::Flat, "flat"},     {Criterion::Random, "random"},
};

constexpr EnumName<EnvironmentType> kEnvironmentNames[] = {
    {EnvironmentType::Underwater, "underwater"},
    {EnvironmentType::Studio, "studio"},
};

constexpr EnumName<Sampling> kSamplingNames[] = {
    {Sampling::Adaptive, "adaptive"},
    {Sampling::Fixed, "fixed"},
};

constexpr EnumName<ToneMapping> kToneMappingNames[] = {
    {ToneMapping::PbrNeutral, "pbr_neutral"},
    {ToneMapping::None, "none"},
};

constexpr EnumName<SubjectLighting> kSubjectLightingNames[] = {
    {SubjectLighting::Materials, "materials"},
    {SubjectLighting::Lit, "lit"},
    {SubjectLighting::Unlit, "unlit"},
};

constexpr EnumName<OrbitShape> kOrbitShapeNames[] = {
    {OrbitShape::Ellipse, "ellipse"},
    {OrbitShape::Footprint, "footprint"},
};

constexpr EnumName<UpAxis> kUpAxisNames[] = {
    {UpAxis::Y, "y"},
    {UpAxis::Z, "z"},
};

}  // namespace

std::span<const EnumName<Detector>> enumNames(Detector) { return kDetectorNames; }
std::span<const EnumName<Criterion>> enumNames(Criterion) { return kCriterionNames; }
std::span<const EnumName<EnvironmentType>> enumNames(EnvironmentType) { return kEnvironmentNames; }
std::span<const EnumName<Sampling>> enumNames(Sampling) { return kSamplingNames; }
std::span<const EnumName<OrbitShape>> enumNames(OrbitShape) { return kOrbitShapeNames; }
std::span<const EnumName<UpAxis>> enumNames(UpAxis) { return kUpAxisNames; }
std::span<const EnumName<ToneMapping>> enumNames(ToneMapping) { return kToneMappingNames; }
std::span<const EnumName<SubjectLighting>> enumNames(SubjectLighting) {
    return kSubjectLightingNames;
}

int heightForRenderAspect(int width, const RenderSettings& render) {
    if (render.width <= 0 || render.height <= 0) return std::max(1, width * 3 / 4);
    const double height = double(width) * double(render.height) / double(render.width);
    return std::max(1, int(std::lround(height)));
}

void resolveEvaluationSize(EvaluationSettings& evaluation, const RenderSettings& render) {
    if (evaluation.height <= 0) evaluation.height = heightForRenderAspect(evaluation.width, render);
}

}  // namespace flypath
