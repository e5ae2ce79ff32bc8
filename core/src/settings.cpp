// Names of the settings' enums, as scene files, path.json and the command line spell them.
#include "flypath/core/settings.h"

namespace flypath {

std::optional<Detector> parseDetector(const std::string& name) {
    if (name == "mask") return Detector::Mask;
    if (name == "contour") return Detector::Contour;
    return std::nullopt;
}

std::optional<Criterion> parseCriterion(const std::string& name) {
    if (name == "thirds") return Criterion::Thirds;
    if (name == "normals") return Criterion::Normals;
    if (name == "combo") return Criterion::Combo;
    if (name == "flat") return Criterion::Flat;
    if (name == "random") return Criterion::Random;
    return std::nullopt;
}

const char* detectorName(Detector detector) {
    switch (detector) {
        case Detector::Mask:
            return "mask";
        case Detector::Contour:
            return "contour";
    }
    return "mask";
}

const char* criterionName(Criterion criterion) {
    switch (criterion) {
        case Criterion::Thirds:
            return "thirds";
        case Criterion::Normals:
            return "normals";
        case Criterion::Combo:
            return "combo";
        case Criterion::Flat:
            return "flat";
        case Criterion::Random:
            return "random";
    }
    return "combo";
}

}  // namespace flypath
