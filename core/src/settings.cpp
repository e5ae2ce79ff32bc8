// Names of the settings' enums, as scene files, path.json and the command line spell them: one
// table an enum, read both ways (parseEnum, enumName in settings.h).
#include "flypath/core/settings.h"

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

}  // namespace

std::span<const EnumName<Detector>> enumNames(Detector) { return kDetectorNames; }
std::span<const EnumName<Criterion>> enumNames(Criterion) { return kCriterionNames; }
std::span<const EnumName<EnvironmentType>> enumNames(EnvironmentType) { return kEnvironmentNames; }
std::span<const EnumName<Sampling>> enumNames(Sampling) { return kSamplingNames; }

}  // namespace flypath
