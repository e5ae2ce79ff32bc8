#include "obj_positions.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace flypath::obj {
namespace {

bool isBlank(unsigned char c) { return c == ' ' || c == '\t'; }

// The byte ranges of the first three numbers of the "v" line starting at `i`, and their
// values; false when the line is no "v" line or they do not parse.
struct VertexLine {
    std::size_t begin[3];
    std::size_t end[3];
    double value[3];
};

bool readVertexLine(const std::vector<unsigned char>& bytes, std::size_t i, std::size_t lineEnd,
                    VertexLine& line) {
    while (i < lineEnd && isBlank(bytes[i])) ++i;
    if (i + 1 >= lineEnd || bytes[i] != 'v' || !isBlank(bytes[i + 1])) return false;
    i += 1;
    const char* text = reinterpret_cast<const char*>(bytes.data());
    for (int k = 0; k < 3; ++k) {
        while (i < lineEnd && isBlank(bytes[i])) ++i;
        // from_chars takes no leading '+'; Assimp does.
        const std::size_t start = i < lineEnd && bytes[i] == '+' ? i + 1 : i;
        const auto parsed = std::from_chars(text + start, text + lineEnd, line.value[k]);
        if (parsed.ec != std::errc() || !std::isfinite(line.value[k])) return false;
        line.begin[k] = i;
        line.end[k] = std::size_t(parsed.ptr - text);
        i = line.end[k];
        if (i < lineEnd && !isBlank(bytes[i]) && bytes[i] != '\r') return false;
    }
    return true;
}

// Calls visit(line) for each "v" line that parses.
template <class Visit>
void eachVertexLine(const std::vector<unsigned char>& bytes, Visit&& visit) {
    const std::size_t n = bytes.size();
    for (std::size_t i = 0; i < n;) {
        const auto newline = std::find(bytes.begin() + std::ptrdiff_t(i), bytes.end(), '\n');
        const std::size_t lineEnd = std::size_t(newline - bytes.begin());
        VertexLine line;
        if (readVertexLine(bytes, i, lineEnd, line)) visit(line);
        i = lineEnd + 1;
    }
}

}  // namespace

PositionBounds positionBounds(const std::vector<unsigned char>& bytes) {
    PositionBounds bounds;
    eachVertexLine(bytes, [&](const VertexLine& line) {
        for (int k = 0; k < 3; ++k) {
            bounds.min[k] = std::min(bounds.min[k], line.value[k]);
            bounds.max[k] = std::max(bounds.max[k], line.value[k]);
        }
    });
    return bounds;
}

}  // namespace flypath::obj
