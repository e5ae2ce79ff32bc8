// LAS 1.0-1.4 point records (the ASPRS LAS specification): the public header block, then
// fixed-length records whose integer X, Y, Z become coordinates by the header's scale and
// offset, in double.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <utility>

#include "flypath/core/texel.h"
#include "point_cloud.h"

namespace flypath::points {
namespace {

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

template <class T>
T readLittle(const unsigned char* at) {
    T value;
    std::memcpy(&value, at, sizeof value);  // LAS is little-endian, as every target of flypath
    return value;
}

// The header fields flypath reads, at the offsets the specification gives them.
constexpr std::size_t kVersionMajor = 24, kVersionMinor = 25, kHeaderSize = 94, kPointOffset = 96,
                      kPointFormat = 104, kRecordLength = 105, kLegacyCount = 107, kScale = 131,
                      kOffset = 155, kCount64 = 247;
constexpr std::size_t kMinHeader = 227;  // LAS 1.0-1.2; 1.3 adds 8 bytes, 1.4 148
constexpr std::size_t kMinHeader14 = 375;

// Where a point format keeps its RGB (-1: none), and its shortest record.
struct PointLayout {
    int rgb = -1;
    std::size_t length = 0;
};

std::optional<PointLayout> layoutOf(int format) {
    static constexpr std::pair<int, PointLayout> kLayouts[] = {
        {0, {-1, 20}}, {1, {-1, 28}}, {2, {20, 26}}, {3, {28, 34}},
        {6, {-1, 30}}, {7, {30, 36}}, {8, {30, 38}},
    };
    for (const auto& [number, layout] : kLayouts) {
        if (number == format) return layout;
    }
    return std::nullopt;
}

struct Header {
    int major = 0, minor = 0;
    std::size_t pointOffset = 0;
    int format = 0;
    std::size_t recordLength = 0;
    std::uint64_t count = 0;
    glm::dvec3 scale{1.0}, offset{0.0};
};

Expected<Header> readHeader(const std::vector<unsigned char>& bytes, const std::string& fileLabel) {
    const unsigned char* data = bytes.data();
    if (bytes.size() < kMinHeader) {
        return fail(fileLabel, "is not a valid LAS file (" + std::to_string(bytes.size()) +
                                   " bytes, less than the 227 of a LAS header)");
    }
    Header header;
    header.major = data[kVersionMajor];
    header.minor = data[kVersionMinor];
    const int formatByte = data[kPointFormat];
    // LASzip marks compressed records by bit 7 (and bit 6) of the point format.
    if ((formatByte & 0xC0) != 0) {
        return fail(fileLabel,
                    "is a compressed LAS file (LAZ), which flypath does not read: decompress it "
                    "with `laszip -i in.laz -o out.las` (LAStools) or `pdal translate in.laz "
                    "out.las` (PDAL), then load the .las");
    }
    if (header.major != 1 || header.minor > 4) {
        return fail(fileLabel, "LAS version " + std::to_string(header.major) + "." +
                                   std::to_string(header.minor) +
                                   " is not one flypath reads (1.0 to 1.4)");
    }
    const std::size_t headerSize = readLittle<std::uint16_t>(data + kHeaderSize);
    header.pointOffset = readLittle<std::uint32_t>(data + kPointOffset);
    header.format = formatByte;
    header.recordLength = readLittle<std::uint16_t>(data + kRecordLength);
    header.count = readLittle<std::uint32_t>(data + kLegacyCount);
    if (header.minor == 4 && header.count == 0 && headerSize >= kMinHeader14 &&
        bytes.size() >= kMinHeader14) {
        header.count = readLittle<std::uint64_t>(data + kCount64);
    }
    for (int axis = 0; axis < 3; ++axis) {
        header.scale[axis] = readLittle<double>(data + kScale + 8 * std::size_t(axis));
        header.offset[axis] = readLittle<double>(data + kOffset + 8 * std::size_t(axis));
        if (!std::isfinite(header.scale[axis]) || header.scale[axis] == 0.0 ||
            !std::isfinite(header.offset[axis])) {
            return fail(fileLabel, std::string("LAS header: the ") + char('x' + axis) +
                                       " scale or offset is not a finite number (scale not 0)");
        }
    }
    if (headerSize < kMinHeader || header.pointOffset < headerSize) {
        return fail(fileLabel, "LAS header: header size " + std::to_string(headerSize) +
                                   " and point data offset " + std::to_string(header.pointOffset) +
                                   " do not fit together");
    }
    return header;
}

}  // namespace

bool isLas(const unsigned char* data, std::size_t size) {
    return size >= 4 && std::memcmp(data, "LASF", 4) == 0;
}

Expected<Cloud> readLas(const std::vector<unsigned char>& bytes, const std::string& fileLabel,
                        const GltfLoadOptions& options) {
    if (!isLas(bytes.data(), bytes.size())) {
        return fail(fileLabel, "is not a LAS file (it does not start with \"LASF\")");
    }
    Expected<Header> read = readHeader(bytes, fileLabel);
    if (!read) return read.error();
    const Header& header = *read;
    const std::optional<PointLayout> layout = layoutOf(header.format);
    if (!layout) {
        return fail(fileLabel, "LAS point format " + std::to_string(header.format) +
                                   " is not one flypath reads (0-3 and 6-8)");
    }
    if (header.recordLength < layout->length) {
        return fail(fileLabel, "LAS header: point records of " +
                                   std::to_string(header.recordLength) + " bytes, but format " +
                                   std::to_string(header.format) + " needs " +
                                   std::to_string(layout->length));
    }
    if (header.count > options.maxPoints) {
        return fail(fileLabel, "has " + std::to_string(header.count) +
                                   " points, more than the limit maxPoints (" +
                                   std::to_string(options.maxPoints) + ")");
    }
    const std::size_t available =
        bytes.size() > header.pointOffset ? bytes.size() - header.pointOffset : 0;
    const std::uint64_t complete = available / header.recordLength;
    if (complete < header.count) {
        return fail(fileLabel, "LAS point record " + std::to_string(complete) + " of " +
                                   std::to_string(header.count) +
                                   " is missing: the file ends early (truncated?)");
    }
    Cloud cloud;
    const auto count = std::size_t(header.count);
    cloud.positions.resize(count);
    std::vector<std::array<std::uint16_t, 3>> rgb(layout->rgb >= 0 ? count : 0);
    std::uint16_t brightest = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const unsigned char* record = bytes.data() + header.pointOffset + i * header.recordLength;
        glm::dvec3 p;
        for (int axis = 0; axis < 3; ++axis) {
            const auto stored = readLittle<std::int32_t>(record + 4 * std::size_t(axis));
            p[axis] = double(stored) * header.scale[axis] + header.offset[axis];
        }
        cloud.positions[i] = p;
        if (layout->rgb < 0) continue;
        for (std::size_t c = 0; c < 3; ++c) {
            rgb[i][c] = readLittle<std::uint16_t>(record + std::size_t(layout->rgb) + 2 * c);
            brightest = std::max(brightest, rgb[i][c]);
        }
    }
    if (!rgb.empty()) {
        // The specification's colours are 16-bit; some writers store 8-bit values in them.
        const float scale = brightest <= 255 ? 255.0f : 65535.0f;
        cloud.colors.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
            cloud.colors[i] = glm::vec4(srgbToLinear(float(rgb[i][0]) / scale),
                                        srgbToLinear(float(rgb[i][1]) / scale),
                                        srgbToLinear(float(rgb[i][2]) / scale), 1.0f);
        }
    }
    return cloud;
}

}  // namespace flypath::points
