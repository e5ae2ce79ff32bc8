// The text point formats: XYZ and PTS lines, and the v lines of an OBJ without faces.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

#include "flypath/core/texel.h"
#include "point_cloud.h"

namespace flypath::points {
namespace {

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

bool isSeparator(char c) { return c == ' ' || c == '\t' || c == '\r' || c == ',' || c == ';'; }

// The values of one line, at most `capacity` (one more is reported as too many).
struct Values {
    static constexpr std::size_t kCapacity = 16;
    std::array<double, kCapacity> value{};
    std::array<bool, kCapacity> whole{};  // written without a fraction or exponent
    std::size_t count = 0;
    std::optional<std::string> bad;  // the first token that is not a number
};

Values parseValues(std::string_view line) {
    Values values;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSeparator(line[i])) ++i;
        if (i == line.size()) break;
        const std::size_t begin = i;
        while (i < line.size() && !isSeparator(line[i])) ++i;
        std::string_view token = line.substr(begin, i - begin);
        if (values.count == Values::kCapacity) {
            ++values.count;
            return values;
        }
        if (!token.empty() && token[0] == '+') token.remove_prefix(1);
        double value = 0.0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) {
            values.bad = std::string(line.substr(begin, std::min<std::size_t>(i - begin, 24)));
            return values;
        }
        values.value[values.count] = value;
        values.whole[values.count] = token.find_first_of(".eE") == std::string_view::npos;
        ++values.count;
    }
    return values;
}

// What each column of a point line holds, by how many there are (docs/own_model.md "Point
// clouds"). Six columns are colours when the first point's last three are whole numbers.
struct Columns {
    int intensity = -1, color = -1, normal = -1;  // the first column of each, -1 for none
};

std::optional<Columns> columnsFor(const Values& first) {
    switch (first.count) {
        case 3:
            return Columns{};
        case 4:
            return Columns{3, -1, -1};
        case 6: {
            const bool whole = first.whole[3] && first.whole[4] && first.whole[5];
            return whole ? Columns{-1, 3, -1} : Columns{-1, -1, 3};
        }
        case 7:
            return Columns{3, 4, -1};
        case 9:
            return Columns{-1, 3, 6};
        case 10:
            return Columns{3, 4, 7};
        default:
            return std::nullopt;
    }
}

std::string shown(const std::string& token) {
    std::string out;
    for (char c : token) out += (c >= 32 && c < 127) ? c : '?';
    return out;
}

// Colour values 0..255, or 0..1 when the first point's are not whole numbers, sRGB-encoded.
glm::vec4 linearColor(const Values& values, int column, double scale) {
    glm::vec4 color(1.0f);
    for (int c = 0; c < 3; ++c) {
        const double encoded = std::clamp(values.value[std::size_t(column + c)] / scale, 0.0, 1.0);
        color[c] = srgbToLinear(float(encoded));
    }
    return color;
}

// The line starting at `begin`, without its end of line; `begin` moves past it.
std::string_view nextLine(const std::vector<unsigned char>& bytes, std::size_t& begin) {
    const char* text = reinterpret_cast<const char*>(bytes.data());
    std::size_t end = begin;
    while (end < bytes.size() && bytes[end] != '\n') ++end;
    std::string_view line(text + begin, end - begin);
    begin = end + 1;
    return line;
}

bool isBlankOrComment(std::string_view line) {
    std::size_t i = 0;
    while (i < line.size() && isSeparator(line[i])) ++i;
    return i == line.size() || line[i] == '#' || line.compare(i, 2, "//") == 0;
}

Error tooManyPoints(const std::string& fileLabel, const GltfLoadOptions& options) {
    return fail(fileLabel, "has more points than the limit maxPoints (" +
                               std::to_string(options.maxPoints) + ")");
}

}  // namespace

Expected<Cloud> readText(const std::vector<unsigned char>& bytes, TextLayout layout,
                         const std::string& fileLabel, const GltfLoadOptions& options) {
    Cloud cloud;
    std::optional<Columns> columns;
    std::size_t width = 0;
    double colorScale = 255.0;
    std::size_t lineNumber = 0;
    for (std::size_t at = 0; at < bytes.size();) {
        const std::string_view line = nextLine(bytes, at);
        ++lineNumber;
        if (isBlankOrComment(line)) continue;
        const Values values = parseValues(line);
        const std::string where = "line " + std::to_string(lineNumber);
        if (values.bad) {
            return fail(fileLabel, where + ": \"" + shown(*values.bad) + "\" is not a number");
        }
        // A PTS file gives each scan's point count on a line of its own.
        if (values.count == 1 && values.whole[0] && (layout == TextLayout::Pts || !columns)) {
            continue;
        }
        if (!columns) {
            columns = columnsFor(values);
            if (!columns) {
                return fail(fileLabel, where + ": " + std::to_string(values.count) +
                                           " values; a point line has 3 (x y z), 4 (x y z "
                                           "intensity), 6 (x y z r g b, or nx ny nz), 7 (x y z "
                                           "intensity r g b), 9 (x y z r g b nx ny nz) or 10");
            }
            width = values.count;
            if (columns->color >= 0) {
                const auto c = std::size_t(columns->color);
                const bool whole = values.whole[c] && values.whole[c + 1] && values.whole[c + 2];
                colorScale = whole ? 255.0 : 1.0;
            }
        } else if (values.count != width) {
            return fail(fileLabel, where + ": " + std::to_string(values.count) +
                                       " values, but the first point has " + std::to_string(width));
        }
        if (cloud.positions.size() == options.maxPoints) return tooManyPoints(fileLabel, options);
        cloud.positions.emplace_back(values.value[0], values.value[1], values.value[2]);
        if (columns->color >= 0)
            cloud.colors.push_back(linearColor(values, columns->color, colorScale));
        if (columns->normal >= 0) {
            const auto c = std::size_t(columns->normal);
            cloud.normals.emplace_back(values.value[c], values.value[c + 1], values.value[c + 2]);
        }
    }
    if (cloud.positions.empty()) {
        return fail(fileLabel, "has no point lines (x y z ...): there is nothing to render");
    }
    return cloud;
}

Expected<Cloud> readObjVertices(const std::vector<unsigned char>& bytes,
                                const std::string& fileLabel, const GltfLoadOptions& options) {
    Cloud cloud;
    std::size_t lineNumber = 0;
    for (std::size_t at = 0; at < bytes.size();) {
        std::string_view line = nextLine(bytes, at);
        ++lineNumber;
        std::size_t i = 0;
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        line.remove_prefix(i);
        const bool vertex =
            line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t');
        const bool normal =
            line.size() > 3 && line.compare(0, 2, "vn") == 0 && (line[2] == ' ' || line[2] == '\t');
        if (!vertex && !normal) continue;
        const Values values = parseValues(line.substr(vertex ? 2 : 3));
        const std::string where = "line " + std::to_string(lineNumber);
        if (values.bad) {
            return fail(fileLabel, "is not a valid OBJ file: " + where + ": \"" +
                                       shown(*values.bad) + "\" is not a number");
        }
        if (values.count < 3) {
            return fail(fileLabel, "is not a valid OBJ file: " + where + ": " +
                                       std::string(vertex ? "a v" : "a vn") +
                                       " line needs 3 numbers");
        }
        if (normal) {
            cloud.normals.emplace_back(values.value[0], values.value[1], values.value[2]);
            continue;
        }
        if (cloud.positions.size() == options.maxPoints) return tooManyPoints(fileLabel, options);
        cloud.positions.emplace_back(values.value[0], values.value[1], values.value[2]);
        // "v x y z r g b": the vertex colours MeshLab and CloudCompare write, 0..1.
        if (values.count >= 6) cloud.colors.push_back(linearColor(values, 3, 1.0));
    }
    if (cloud.positions.empty()) {
        return fail(fileLabel,
                    "has no vertices and no faces (v and f lines): there is nothing "
                    "to render");
    }
    if (cloud.normals.size() != cloud.positions.size()) cloud.normals.clear();
    if (cloud.colors.size() != cloud.positions.size()) cloud.colors.clear();
    return cloud;
}

}  // namespace flypath::points
