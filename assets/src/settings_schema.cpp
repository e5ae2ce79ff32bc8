#include "settings_schema.h"

#include <fmt/format.h>

#include <algorithm>
#include <climits>

namespace flypath::schema {

namespace {
constexpr std::size_t kMaxValueShownInErrors = 40;
}  // namespace

void fail(std::string jsonPath, std::string problem) {
    throw Problem{std::move(jsonPath), std::move(problem)};
}

std::string shown(const Json& value) {
    std::string text = value.dump();
    if (text.size() > kMaxValueShownInErrors) {
        text = text.substr(0, kMaxValueShownInErrors - 3) + "...";
    }
    return text;
}

std::string formatNumber(double value) { return fmt::format("{:.10g}", value); }

bool Range::contains(double v) const {
    if (!std::isfinite(v) || std::fabs(v) > kMaxMagnitude) return false;
    if (minOpen ? v <= min : v < min) return false;
    if (maxOpen ? v >= max : v > max) return false;
    return true;
}

std::string Range::describe(const char* what) const {
    const bool bounded = std::isfinite(min), boundedAbove = std::isfinite(max);
    std::string text = what;
    if (bounded && boundedAbove) {
        text += std::string(" in ") + (minOpen ? "(" : "[") + formatNumber(min) + ", " +
                formatNumber(max) + (maxOpen ? ")" : "]");
    } else if (bounded) {
        text += std::string(minOpen ? " > " : " >= ") + formatNumber(min);
    } else if (boundedAbove) {
        text += std::string(maxOpen ? " < " : " <= ") + formatNumber(max);
    }
    return text;
}

Reader::Reader(const Json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) fail(path_, "expected an object, got " + shown(object_));
}

std::string Reader::pathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

const Json* Reader::find(const char* key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
}

void Reader::number(const char* key, double& out, const Range& range, bool* given) {
    if (const Json* value = find(key)) {
        out = readNumber(*value, pathOf(key), range);
        if (given) *given = true;
    }
}

void Reader::seed(const char* key, std::uint64_t& out) {
    const Json* value = find(key);
    if (!value) return;
    if (value->is_number_unsigned()) {
        out = value->get<std::uint64_t>();
    } else if (value->is_number_integer() && value->get<long long>() >= 0) {
        out = static_cast<std::uint64_t>(value->get<long long>());
    } else {
        fail(pathOf(key), "expected an integer >= 0, got " + shown(*value));
    }
}

void Reader::boolean(const char* key, bool& out) {
    const Json* value = find(key);
    if (!value) return;
    if (!value->is_boolean()) fail(pathOf(key), "expected true or false, got " + shown(*value));
    out = value->get<bool>();
}

void Reader::text(const char* key, std::string& out) {
    if (const Json* value = find(key)) out = readText(*value, pathOf(key));
}

void Reader::numbers(const char* key, double* out, std::size_t count, const Range& range) {
    const Json* value = find(key);
    if (!value) return;
    const std::string path = pathOf(key);
    if (!value->is_array() || value->size() != count) {
        fail(path,
             "expected an array of " + std::to_string(count) + " numbers, got " + shown(*value));
    }
    for (std::size_t i = 0; i < count; ++i) {
        out[i] = readNumber((*value)[i], path + "[" + std::to_string(i) + "]", range);
    }
}

void Reader::vec3(const char* key, glm::dvec3& out, const Range& range, bool* given) {
    if (given && object_.contains(key)) *given = true;
    double values[3] = {out.x, out.y, out.z};
    numbers(key, values, 3, range);
    out = {values[0], values[1], values[2]};
}

void Reader::vec2(const char* key, glm::dvec2& out, const Range& range) {
    double values[2] = {out.x, out.y};
    numbers(key, values, 2, range);
    out = {values[0], values[1]};
}

void Reader::points2(const char* key, std::vector<glm::dvec2>& out, std::size_t minCount,
                     std::size_t maxCount) {
    const Json* value = find(key);
    if (!value) return;
    const std::string path = pathOf(key);
    if (!value->is_array() || value->size() < minCount || value->size() > maxCount) {
        const std::string count =
            minCount == maxCount ? std::to_string(minCount)
                                 : std::to_string(minCount) + " to " + std::to_string(maxCount);
        fail(path, "expected an array of " + count + " [x, z] points, got " + shown(*value));
    }
    out.clear();
    for (std::size_t i = 0; i < value->size(); ++i) {
        const Json& point = (*value)[i];
        const std::string at = path + "[" + std::to_string(i) + "]";
        if (!point.is_array() || point.size() != 2)
            fail(at, "expected [x, z], got " + shown(point));
        out.push_back({readNumber(point[0], at + "[0]", kAnyNumber),
                       readNumber(point[1], at + "[1]", kAnyNumber)});
    }
}

void Reader::size(int& width, int& height) {
    const Json* size = find("size");
    const bool separate = object_.contains("width") || object_.contains("height");
    integer("width", width, 1, kMaxImageDimension);
    integer("height", height, 1, kMaxImageDimension);
    if (!size) return;
    const std::string path = pathOf("size");
    if (separate) fail(path, "give either size or width and height, not both");
    if (!size->is_array() || size->size() != 2) {
        fail(path, "expected [width, height], got " + shown(*size));
    }
    width = static_cast<int>(readInteger((*size)[0], path + "[0]", 1, kMaxImageDimension));
    height = static_cast<int>(readInteger((*size)[1], path + "[1]", 1, kMaxImageDimension));
}

void Reader::order(const char* lowKey, double low, const char* highKey, double high) {
    if (low > high) {
        fail(pathOf(highKey),
             formatNumber(high) + " is less than " + lowKey + " " + formatNumber(low));
    }
}

void Reader::require(bool ok, const char* key, const std::string& problem) {
    if (!ok) fail(pathOf(key), problem);
}

void Reader::finish() const {
    for (const auto& [key, value] : object_.items()) {
        if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
        std::string expected;
        for (std::size_t i = 0; i < known_.size(); ++i) {
            expected += (i > 0 ? ", " : "") + known_[i];
        }
        fail(pathOf(key), "unknown key (expected one of: " + expected + ")");
    }
}

double Reader::readNumber(const Json& value, const std::string& path, const Range& range) {
    if (!value.is_number()) {
        fail(path, "expected " + range.describe("a number") + ", got " + shown(value));
    }
    const double number = value.get<double>();
    if (std::fabs(number) > kMaxMagnitude) {
        fail(path, "expected " + range.describe("a number") + " and at most " +
                       formatNumber(kMaxMagnitude) + " in magnitude, got " + shown(value));
    }
    if (!range.contains(number)) {
        fail(path, "expected " + range.describe("a number") + ", got " + shown(value));
    }
    return number;
}

long long Reader::readInteger(const Json& value, const std::string& path, long long min,
                              long long max) {
    const Range range = Range::between(static_cast<double>(min), static_cast<double>(max));
    const std::string expected =
        "expected " + (max == LLONG_MAX ? Range::atLeast(static_cast<double>(min)) : range)
                          .describe("an integer");
    long long number = 0;
    if (value.is_number_unsigned()) {
        if (value.get<std::uint64_t>() > static_cast<std::uint64_t>(LLONG_MAX)) {
            fail(path, expected + ", got " + shown(value));
        }
        number = static_cast<long long>(value.get<std::uint64_t>());
    } else if (value.is_number_integer()) {
        number = value.get<long long>();
    } else if (value.is_number_float() && std::isfinite(value.get<double>()) &&
               value.get<double>() == std::floor(value.get<double>()) &&
               std::fabs(value.get<double>()) < 9.0e15) {
        number = static_cast<long long>(value.get<double>());  // 12.0 is an integer too
    } else {
        fail(path, expected + ", got " + shown(value));
    }
    if (number < min || number > max) fail(path, expected + ", got " + shown(value));
    return number;
}

std::string Reader::readText(const Json& value, const std::string& path) {
    if (!value.is_string() || value.get<std::string>().empty()) {
        fail(path, "expected a non-empty string, got " + shown(value));
    }
    return value.get<std::string>();
}

void checkAcrossSections(const OrbitSettings& orbit, const CameraSettings& camera,
                         const PlannerSettings& planner, const std::string& prefix) {
    if (camera.heightMax > orbit.maxHeight) {
        fail(prefix + "camera.height_max", formatNumber(camera.heightMax) +
                                               " is above orbit.max_height " +
                                               formatNumber(orbit.maxHeight));
    }
    if (camera.pitchMinDeg < planner.pitchLimitMinDeg ||
        camera.pitchMaxDeg > planner.pitchLimitMaxDeg) {
        fail(prefix + "camera.pitch_min_deg",
             "the initial pitch range [" + formatNumber(camera.pitchMinDeg) + ", " +
                 formatNumber(camera.pitchMaxDeg) + "] is outside planner's pitch limits [" +
                 formatNumber(planner.pitchLimitMinDeg) + ", " +
                 formatNumber(planner.pitchLimitMaxDeg) + "]");
    }
}

}  // namespace flypath::schema
