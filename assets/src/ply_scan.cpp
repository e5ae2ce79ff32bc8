#include "ply_scan.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <vector>

#include "flypath/core/texel.h"
#include "mesh_placement.h"
#include "polygon_triangulation.h"

namespace flypath::ply {
namespace {

// Headers longer than this are no PLY any tool writes (each line declares one property).
constexpr std::size_t kMaxHeaderBytes = 1 << 20;

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct ScalarType {
    int bytes = 0;  // 0: not a PLY type
    bool isFloat = false;
    bool isSigned = false;
};

ScalarType scalarType(const std::string& name) {
    if (name == "char" || name == "int8") return {1, false, true};
    if (name == "uchar" || name == "uint8") return {1, false, false};
    if (name == "short" || name == "int16") return {2, false, true};
    if (name == "ushort" || name == "uint16") return {2, false, false};
    if (name == "int" || name == "int32") return {4, false, true};
    if (name == "uint" || name == "uint32") return {4, false, false};
    if (name == "float" || name == "float32") return {4, true, true};
    if (name == "double" || name == "float64") return {8, true, true};
    return {};
}

// What a vertex property is to the reader (read): a position, normal, colour or texture
// coordinate component.
enum class Role { None, X, Y, Z, NormalX, NormalY, NormalZ, Red, Green, Blue, Alpha, U, V };

Role roleOf(const std::string& name) {
    static const std::pair<const char*, Role> kNames[] = {
        {"x", Role::X},
        {"y", Role::Y},
        {"z", Role::Z},
        {"nx", Role::NormalX},
        {"ny", Role::NormalY},
        {"nz", Role::NormalZ},
        {"red", Role::Red},
        {"green", Role::Green},
        {"blue", Role::Blue},
        {"alpha", Role::Alpha},
        {"r", Role::Red},
        {"g", Role::Green},
        {"b", Role::Blue},
        {"a", Role::Alpha},
        {"diffuse_red", Role::Red},
        {"diffuse_green", Role::Green},
        {"diffuse_blue", Role::Blue},
        {"diffuse_alpha", Role::Alpha},
        {"u", Role::U},
        {"v", Role::V},
        {"s", Role::U},
        {"t", Role::V},
        {"texture_u", Role::U},
        {"texture_v", Role::V},
        {"texture_s", Role::U},
        {"texture_t", Role::V},
    };
    for (const auto& [text, role] : kNames) {
        if (name == text) return role;
    }
    return Role::None;
}

struct Property {
    std::string name;
    ScalarType value;
    bool isList = false;
    ScalarType count;  // lists only
    int axis = -1;     // the vertex element's x, y and z: 0, 1, 2
    Role role = Role::None;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

class Scanner {
public:
    Scanner(const unsigned char* data, std::size_t size, const std::string& fileLabel,
            const GltfLoadOptions& options)
        : data_(data), size_(size), fileLabel_(fileLabel), options_(options) {}

    // Walks the file (which run accepted), reading its vertices and faces into `mesh`.
    // The header is parsed again (cheap); the body is walked once, checked as run checks it.
    Status read(const glm::dvec3& shift, std::uint64_t triangles, Mesh& mesh) {
        if (auto s = readHeader(); !s) return s;
        if (auto s = checkElements(); !s) return s;
        shift_ = shift;
        mesh_ = &mesh;
        bool has[int(Role::V) + 1] = {};
        for (Element& element : elements_) {
            if (element.name != "vertex") continue;
            for (Property& p : element.properties) {
                if (!p.isList) p.role = roleOf(p.name);
                has[int(p.role)] = true;
            }
        }
        const std::size_t n = std::size_t(summary_.vertices);
        mesh.positions.assign(n, glm::vec3(0.0f));
        if (has[int(Role::NormalX)] && has[int(Role::NormalY)] && has[int(Role::NormalZ)]) {
            mesh.normals.assign(n, glm::vec3(0.0f));
        }
        if (has[int(Role::Red)] && has[int(Role::Green)] && has[int(Role::Blue)]) {
            mesh.colors.assign(n, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
        }
        if (has[int(Role::U)] && has[int(Role::V)]) mesh.uvs.assign(n, glm::vec2(0.0f, 1.0f));
        mesh.triangles.reserve(std::size_t(triangles));
        return format_ == Format::Ascii ? walkAscii() : walkBinary();
    }

    Expected<Summary> run() {
        if (auto s = readHeader(); !s) return s.error();
        if (auto s = checkElements(); !s) return s.error();
        const Status walked = format_ == Format::Ascii ? walkAscii() : walkBinary();
        if (!walked) return walked.error();
        summary_.binary = format_ != Format::Ascii;
        return summary_;
    }

private:
    Status readHeader() {
        if (size_ < 4 || (std::memcmp(data_, "ply", 3) != 0 && std::memcmp(data_, "PLY", 3) != 0) ||
            (data_[3] != '\n' && data_[3] != '\r')) {
            return fail(fileLabel_, "is not a PLY file (it does not start with \"ply\")");
        }
        std::size_t end = 0;
        const std::size_t limit = std::min(size_, kMaxHeaderBytes);
        std::vector<std::string> lines;
        std::size_t lineStart = 0;
        for (; end < limit; ++end) {
            if (data_[end] != '\n') continue;
            std::string line(reinterpret_cast<const char*>(data_) + lineStart, end - lineStart);
            if (!line.empty() && line.back() == '\r') line.pop_back();
            lines.push_back(line);
            lineStart = end + 1;
            if (line == "end_header") break;
        }
        if (lines.empty() || lines.back() != "end_header") {
            return fail(fileLabel_, size_ > kMaxHeaderBytes
                                        ? "PLY header: no end_header in the first 1 MiB"
                                        : "PLY header: no end_header line (truncated file?)");
        }
        body_ = lineStart;
        if (lines[0] != "ply" && lines[0] != "PLY") {
            return fail(fileLabel_, "is not a PLY file (it does not start with \"ply\")");
        }
        for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
            std::istringstream in(lines[i]);
            std::string keyword;
            in >> keyword;
            const std::string where = "PLY header line " + std::to_string(i + 1);
            // A header is text: Assimp reads a control byte (a NUL) as the end of the line and
            // so sees another header than this scan, which its triangulation can abort on.
            const auto control = std::find_if(lines[i].begin(), lines[i].end(), [](char c) {
                const auto byte = static_cast<unsigned char>(c);
                return (byte < 0x20 && byte != '\t') || byte == 0x7f;
            });
            if (control != lines[i].end()) {
                return fail(fileLabel_, where + ": a control byte " +
                                            std::to_string(static_cast<unsigned char>(*control)) +
                                            " in the header (a PLY header is text)");
            }
            if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
            if (keyword != "format" && keyword != "element" && keyword != "property") {
                summary_.warnings.push_back(
                    fileLabel_ + ": " + where + ": \"" + lines[i].substr(0, 60) +
                    "\" is outside the PLY header grammar (no comment keyword); ignored, as "
                    "Assimp and MeshLab read it");
                continue;
            }
            if (keyword == "format") {
                std::string format;
                std::string version;
                in >> format >> version;
                if (format == "ascii") {
                    format_ = Format::Ascii;
                } else if (format == "binary_little_endian") {
                    format_ = Format::BinaryLittleEndian;
                } else if (format == "binary_big_endian") {
                    format_ = Format::BinaryBigEndian;
                } else {
                    return fail(fileLabel_, where + ": unknown format \"" + format + "\"");
                }
                haveFormat_ = true;
            } else if (keyword == "element") {
                Element element;
                std::string count;
                in >> element.name >> count;
                char* stop = nullptr;
                element.count = std::strtoull(count.c_str(), &stop, 10);
                if (element.name.empty() || count.empty() || *stop != '\0' || count[0] == '-') {
                    return fail(fileLabel_,
                                where + ": \"" + lines[i] + "\" is not \"element NAME COUNT\"");
                }
                elements_.push_back(element);
            } else if (keyword == "property") {
                if (elements_.empty()) {
                    return fail(fileLabel_, where + ": a property before any element");
                }
                Property property;
                std::string type;
                in >> type;
                if (type == "list") {
                    std::string countType;
                    std::string valueType;
                    in >> countType >> valueType >> property.name;
                    property.isList = true;
                    property.count = scalarType(countType);
                    property.value = scalarType(valueType);
                    if (property.count.bytes == 0 || property.count.isFloat ||
                        property.value.bytes == 0) {
                        return fail(fileLabel_, where + ": \"" + lines[i] +
                                                    "\" has an unknown or non-integer list type");
                    }
                } else {
                    in >> property.name;
                    property.value = scalarType(type);
                    if (property.value.bytes == 0) {
                        return fail(fileLabel_, where + ": unknown property type \"" + type + "\"");
                    }
                }
                if (property.name.empty()) {
                    return fail(fileLabel_, where + ": a property without a name");
                }
                elements_.back().properties.push_back(property);
            }
        }
        if (!haveFormat_) return fail(fileLabel_, "PLY header: no format line");
        return {};
    }

    Status checkElements() {
        for (Element& element : elements_) {
            if (element.count > 0 && element.properties.empty()) {
                return fail(fileLabel_, "PLY element " + element.name + " has " +
                                            std::to_string(element.count) +
                                            " rows but no properties");
            }
            if (element.name == "vertex") {
                summary_.vertices = element.count;
                for (Property& p : element.properties) {
                    if (!p.isList && (p.name == "x" || p.name == "y" || p.name == "z"))
                        p.axis = p.name[0] - 'x';
                }
                for (const char* axis : {"x", "y", "z"}) {
                    const bool present =
                        std::any_of(element.properties.begin(), element.properties.end(),
                                    [&](const Property& p) { return !p.isList && p.name == axis; });
                    if (!present) {
                        return fail(fileLabel_,
                                    std::string("PLY element vertex has no ") + axis + " property");
                    }
                }
                for (const Property& p : element.properties) {
                    if (p.name == "red" || p.name == "r" || p.name == "diffuse_red") {
                        summary_.hasColors = true;
                    }
                }
            } else if (element.name == "face") {
                summary_.faces = element.count;
                const bool indexed =
                    std::any_of(element.properties.begin(), element.properties.end(),
                                [&](const Property& p) { return isFaceIndexList(element, p); });
                // Assimp leaks the mesh it built when faces have no index list.
                if (element.count > 0 && !indexed) {
                    return fail(fileLabel_, "PLY element face has no vertex_indices list");
                }
                if (element.count > options_.maxTriangles) {
                    return fail(fileLabel_, "declares " + std::to_string(element.count) +
                                                " faces, more than the limit maxTriangles (" +
                                                std::to_string(options_.maxTriangles) + ")");
                }
            }
        }
        // Without faces the vertices are a point cloud, under its own limit.
        if (summary_.faces == 0 && summary_.vertices > options_.maxPoints) {
            return fail(fileLabel_, "declares " + std::to_string(summary_.vertices) +
                                        " vertices and no faces, more points than the limit "
                                        "maxPoints (" +
                                        std::to_string(options_.maxPoints) + ")");
        }
        const std::uint64_t maxVertices = 3 * options_.maxTriangles + 3;
        if (summary_.faces > 0 && summary_.vertices > maxVertices) {
            return fail(fileLabel_, "declares " + std::to_string(summary_.vertices) +
                                        " vertices, more than 3 x the limit maxTriangles allows");
        }
        return {};
    }

    bool isFaceIndexList(const Element& element, const Property& property) const {
        return element.name == "face" && property.isList &&
               (property.name == "vertex_indices" || property.name == "vertex_index");
    }

    Status addPolygon(std::uint64_t row, std::uint64_t corners) {
        // Assimp's triangulation aborts on faces of fewer corners (an assertion, not an error).
        if (corners < 3) {
            return fail(fileLabel_, "PLY element face row " + std::to_string(row) + " has " +
                                        std::to_string(corners) +
                                        " vertex indices; a face needs at least 3");
        }
        summary_.triangles += corners - 2;
        if (summary_.triangles > options_.maxTriangles) {
            return fail(fileLabel_, "its faces triangulate to more than the limit maxTriangles (" +
                                        std::to_string(options_.maxTriangles) + ")");
        }
        return {};
    }

    Error truncated(const Element& element, std::uint64_t row) const {
        return fail(fileLabel_, "PLY element " + element.name + " row " + std::to_string(row) +
                                    " of " + std::to_string(element.count) +
                                    " is missing: the file ends early");
    }

    std::uint64_t readUnsigned(std::size_t at, const ScalarType& type, bool& negative) const {
        std::uint64_t value = 0;
        for (int b = 0; b < type.bytes; ++b) {
            const int shift =
                format_ == Format::BinaryLittleEndian ? 8 * b : 8 * (type.bytes - 1 - b);
            value |= std::uint64_t{data_[at + b]} << shift;
        }
        negative = type.isSigned && (value >> (8 * type.bytes - 1)) != 0;
        return value;
    }

    // A negative two's complement value of `bytes` bytes (its sign bit set), in decimal.
    static std::string signedText(std::uint64_t value, int bytes) {
        const std::uint64_t magnitude = (~value + 1) & (~std::uint64_t{0} >> (64 - 8 * bytes));
        std::string text = std::to_string(magnitude);
        text.insert(text.begin(), '-');
        return text;
    }

    Status walkBinary() {
        std::size_t at = body_;
        for (const Element& element : elements_) {
            bool fixed = true;
            std::uint64_t rowBytes = 0;
            for (const Property& p : element.properties) {
                fixed = fixed && !p.isList;
                rowBytes += static_cast<std::uint64_t>(p.value.bytes);
            }
            if (fixed) {
                std::uint64_t bytes = 0;
                if (__builtin_mul_overflow(rowBytes, element.count, &bytes) || bytes > size_ - at) {
                    return fail(fileLabel_, "PLY element " + element.name + " declares " +
                                                std::to_string(element.count) + " rows of " +
                                                std::to_string(rowBytes) + " bytes, but only " +
                                                std::to_string(size_ - at) + " bytes follow");
                }
                if (mesh_ != nullptr && element.name == "vertex") {
                    for (std::uint64_t row = 0; row < element.count; ++row) {
                        std::size_t column = at + std::size_t(row * rowBytes);
                        for (const Property& p : element.properties) {
                            take(p, row, binaryValue(p.value, column));
                            column += p.value.bytes;
                        }
                    }
                } else if (hasPreciseAxis(element) && mesh_ == nullptr) {
                    for (std::uint64_t row = 0; row < element.count; ++row) {
                        std::size_t column = at + std::size_t(row * rowBytes);
                        for (const Property& p : element.properties) {
                            visitBinaryValue(p, column);
                            column += p.value.bytes;
                        }
                    }
                }
                at += static_cast<std::size_t>(bytes);
                continue;
            }
            for (std::uint64_t row = 0; row < element.count; ++row) {
                for (const Property& p : element.properties) {
                    if (!p.isList) {
                        if (static_cast<std::size_t>(p.value.bytes) > size_ - at) {
                            return truncated(element, row);
                        }
                        if (mesh_ != nullptr) {
                            if (element.name == "vertex") take(p, row, binaryValue(p.value, at));
                        } else {
                            visitBinaryValue(p, at);
                        }
                        at += p.value.bytes;
                        continue;
                    }
                    if (static_cast<std::size_t>(p.count.bytes) > size_ - at) {
                        return truncated(element, row);
                    }
                    bool negative = false;
                    const std::uint64_t n = readUnsigned(at, p.count, negative);
                    at += p.count.bytes;
                    if (negative || n > (size_ - at) / p.value.bytes) {
                        return fail(
                            fileLabel_,
                            "PLY element " + element.name + " row " + std::to_string(row) +
                                " property " + p.name + " is a list of " +
                                (negative ? std::string("a negative number") : std::to_string(n)) +
                                " values, more than the file holds");
                    }
                    if (isFaceIndexList(element, p) && !p.value.isFloat) {
                        corners_.clear();
                        for (std::uint64_t k = 0; k < n; ++k) {
                            bool negativeIndex = false;
                            const std::uint64_t index =
                                readUnsigned(at + k * p.value.bytes, p.value, negativeIndex);
                            if (negativeIndex || index >= summary_.vertices) {
                                return indexOutOfRange(row, negativeIndex
                                                                ? signedText(index, p.value.bytes)
                                                                : std::to_string(index));
                            }
                            if (mesh_ != nullptr) corners_.push_back(std::uint32_t(index));
                        }
                        addFan();
                    }
                    at += static_cast<std::size_t>(n * p.value.bytes);
                    if (isFaceIndexList(element, p)) {
                        if (auto s = addPolygon(row, n); !s) return s;
                    }
                }
            }
        }
        return {};
    }

    // Text and binary doubles are finer than float; binary floats and integers (and integers
    // in text, which Assimp reads as such) are read exactly.
    bool isPrecise(const Property& p) const {
        return p.axis >= 0 && p.value.isFloat && (format_ == Format::Ascii || p.value.bytes == 8);
    }
    bool hasPreciseAxis(const Element& element) const {
        return std::any_of(element.properties.begin(), element.properties.end(),
                           [this](const Property& p) { return isPrecise(p); });
    }

    // A coordinate a binary file holds as a double: into the bounds.
    void visitBinaryValue(const Property& p, std::size_t at) {
        if (!isPrecise(p)) return;
        bool negative = false;
        const std::uint64_t bits = readUnsigned(at, p.value, negative);
        double value = 0.0;
        std::memcpy(&value, &bits, sizeof value);
        extendPrecise(p.axis, value);
    }

    // A binary value of `type` at `at`, as a double (integers exactly, within 2^53).
    double binaryValue(const ScalarType& type, std::size_t at) const {
        bool negative = false;
        const std::uint64_t bits = readUnsigned(at, type, negative);
        if (type.isFloat) {
            if (type.bytes == 4) {
                float value = 0.0f;
                const auto word = static_cast<std::uint32_t>(bits);
                std::memcpy(&value, &word, sizeof value);
                return double(value);
            }
            double value = 0.0;
            std::memcpy(&value, &bits, sizeof value);
            return value;
        }
        if (!negative) return double(bits);
        const std::uint64_t magnitude = (~bits + 1) & (~std::uint64_t{0} >> (64 - 8 * type.bytes));
        return -double(magnitude);
    }

    // One vertex value into the mesh by its property's role. Colour channels of integer types
    // are scaled by the type's largest value (255 for uchar); non-finite values read as 0.
    void take(const Property& p, std::uint64_t row, double value) {
        if (p.role == Role::None) return;
        if (!std::isfinite(value)) value = 0.0;
        const std::size_t i = std::size_t(row);
        switch (p.role) {
            case Role::X:
            case Role::Y:
            case Role::Z: {
                const int axis = int(p.role) - int(Role::X);
                mesh_->positions[i][axis] = float(value - shift_[axis]);
                return;
            }
            case Role::NormalX:
            case Role::NormalY:
            case Role::NormalZ:
                if (!mesh_->normals.empty()) {
                    mesh_->normals[i][int(p.role) - int(Role::NormalX)] = float(value);
                }
                return;
            case Role::Red:
            case Role::Green:
            case Role::Blue:
            case Role::Alpha:
                if (!mesh_->colors.empty()) {
                    const double scale =
                        p.value.isFloat
                            ? 1.0
                            : double((std::uint64_t{1}
                                      << (8 * p.value.bytes - (p.value.isSigned ? 1 : 0))) -
                                     1);
                    mesh_->colors[i][int(p.role) - int(Role::Red)] = float(value / scale);
                }
                return;
            case Role::U:
                if (!mesh_->uvs.empty()) mesh_->uvs[i].x = float(value);
                return;
            case Role::V:
                if (!mesh_->uvs.empty()) mesh_->uvs[i].y = float(1.0 - value);
                return;
            default:
                return;
        }
    }

    // The face just read (corners_) as triangles (polygon_triangulation.h).
    void addFan() {
        if (mesh_ == nullptr || corners_.size() < 3) return;
        if (corners_.size() == 3) {
            mesh_->triangles.emplace_back(corners_[0], corners_[1], corners_[2]);
            return;
        }
        points_.clear();
        for (std::uint32_t corner : corners_) points_.push_back(mesh_->positions[corner]);
        local_.clear();
        polygon::triangulate(points_.data(), points_.size(), local_);
        for (const glm::uvec3& t : local_) {
            mesh_->triangles.emplace_back(corners_[t.x], corners_[t.y], corners_[t.z]);
        }
    }

    void extendPrecise(int axis, double value) {
        summary_.preciseMin[axis] = std::min(summary_.preciseMin[axis], value);
        summary_.preciseMax[axis] = std::max(summary_.preciseMax[axis], value);
    }

    // A coordinate of a text file: into the bounds.
    void visitTextValue(const Property& p, double value) {
        if (isPrecise(p)) extendPrecise(p.axis, value);
    }

    // The next whitespace-separated token, or false at the end of the file.
    // The separators Assimp's ASCII reader accepts between values.
    static bool isSpace(unsigned char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

    bool nextToken(std::size_t& at, std::size_t& begin, std::size_t& end) const {
        while (at < size_ && isSpace(data_[at])) ++at;
        if (at >= size_) return false;
        begin = at;
        while (at < size_ && !isSpace(data_[at])) ++at;
        end = at;
        return true;
    }

    // A value of the property's type: an integer for integer types, a decimal number for float
    // types, nothing else (Assimp gives up half-way on anything else and leaks what it built).
    static std::optional<double> numberOf(const std::string& token, const ScalarType& type) {
        if (token.empty() || token.size() > 64) return std::nullopt;
        for (char c : token) {
            const bool digit = c >= '0' && c <= '9';
            const bool sign = c == '-' || c == '+';
            const bool decimal = c == '.' || c == 'e' || c == 'E';
            if (!digit && !sign && !(type.isFloat && decimal)) return std::nullopt;
        }
        char* stop = nullptr;
        const double value = std::strtod(token.c_str(), &stop);
        if (*stop != '\0' || !std::isfinite(value)) return std::nullopt;
        return value;
    }

    Error notANumber(const Element& element, std::uint64_t row, const Property& p,
                     const std::string& token) const {
        std::string shown;
        for (char c : token.substr(0, 24)) {
            shown += (c >= 32 && c < 127) ? std::string(1, c) : std::string("?");
        }
        return fail(fileLabel_, "PLY element " + element.name + " row " + std::to_string(row) +
                                    " property " + p.name + ": \"" + shown + "\" is not " +
                                    (p.value.isFloat && !p.isList ? "a number" : "an integer"));
    }

    // `index` as the file holds it: an ASCII index may be any size (2e20 has no integer type).
    Error indexOutOfRange(std::uint64_t row, const std::string& index) const {
        return fail(fileLabel_, "PLY element face row " + std::to_string(row) +
                                    " refers to vertex " + index + ", but there are " +
                                    std::to_string(summary_.vertices) + " vertices");
    }

    Status walkAscii() {
        std::size_t at = body_;
        std::size_t begin = 0;
        std::size_t end = 0;
        auto tokenAt = [&] {
            return std::string(reinterpret_cast<const char*>(data_) + begin, end - begin);
        };
        for (const Element& element : elements_) {
            for (std::uint64_t row = 0; row < element.count; ++row) {
                for (const Property& p : element.properties) {
                    if (!nextToken(at, begin, end)) return truncated(element, row);
                    if (!p.isList) {
                        const std::optional<double> value = numberOf(tokenAt(), p.value);
                        if (!value) return notANumber(element, row, p, tokenAt());
                        if (mesh_ != nullptr) {
                            if (element.name == "vertex") take(p, row, *value);
                        } else {
                            visitTextValue(p, *value);
                        }
                        continue;
                    }
                    const std::string token = tokenAt();
                    const std::optional<double> count = numberOf(token, p.count);
                    // Each value needs at least two bytes (a digit and a separator).
                    if (!count || *count < 0 || *count > double((size_ - at) / 2 + 1)) {
                        return fail(fileLabel_, "PLY element " + element.name + " row " +
                                                    std::to_string(row) + " property " + p.name +
                                                    " is a list of \"" + token +
                                                    "\" values, more than the file holds");
                    }
                    const auto n = static_cast<std::uint64_t>(*count);
                    const bool faceIndices = isFaceIndexList(element, p);
                    corners_.clear();
                    for (std::uint64_t k = 0; k < n; ++k) {
                        if (!nextToken(at, begin, end)) return truncated(element, row);
                        const std::optional<double> value = numberOf(tokenAt(), p.value);
                        if (!value) return notANumber(element, row, p, tokenAt());
                        if (faceIndices && (*value < 0 || *value >= double(summary_.vertices))) {
                            return indexOutOfRange(row, tokenAt());
                        }
                        if (faceIndices && mesh_ != nullptr)
                            corners_.push_back(std::uint32_t(*value));
                    }
                    if (faceIndices) addFan();
                    if (faceIndices) {
                        if (auto s = addPolygon(row, n); !s) return s;
                    }
                }
            }
        }
        return {};
    }

    const unsigned char* data_;
    std::size_t size_;
    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    Format format_ = Format::Ascii;
    bool haveFormat_ = false;
    std::size_t body_ = 0;
    std::vector<Element> elements_;
    Summary summary_;
    // Reading (read): the shift taken off positions, the mesh and the face being read.
    glm::dvec3 shift_{0.0};
    Mesh* mesh_ = nullptr;
    std::vector<std::uint32_t> corners_;
    std::vector<glm::vec3> points_;
    std::vector<glm::uvec3> local_;
};

}  // namespace

Expected<Summary> scan(const unsigned char* data, std::size_t size, const std::string& fileLabel,
                       const GltfLoadOptions& options) {
    return Scanner(data, size, fileLabel, options).run();
}

Expected<Mesh> read(const unsigned char* data, std::size_t size, const std::string& fileLabel,
                    const GltfLoadOptions& options, const Summary& summary,
                    const glm::dvec3& shift) {
    Scanner scanner(data, size, fileLabel, options);
    Mesh mesh;
    if (Status status = scanner.read(shift, summary.triangles, mesh); !status) {
        return status.error();
    }
    return mesh;
}

glm::dvec3 shiftOf(const Summary& summary) {
    glm::dvec3 min(0.0), max(0.0);
    for (int k = 0; k < 3; ++k) {
        if (summary.preciseMin[k] <= summary.preciseMax[k]) {
            min[k] = summary.preciseMin[k];
            max[k] = summary.preciseMax[k];
        }
    }
    return mesh::gridCentre(min, max);
}

Expected<points::Cloud> readVertices(const unsigned char* data, std::size_t size,
                                     const std::string& fileLabel, const GltfLoadOptions& options,
                                     const Summary& summary) {
    // Read as a mesh less the shift, then put back in double: the cloud is placed and
    // re-centred in double (point_cloud.h).
    const glm::dvec3 shift = shiftOf(summary);
    Expected<Mesh> mesh = read(data, size, fileLabel, options, summary, shift);
    if (!mesh) return mesh.error();
    points::Cloud cloud;
    cloud.positions.reserve(mesh->positions.size());
    for (const glm::vec3& p : mesh->positions) cloud.positions.push_back(glm::dvec3(p) + shift);
    cloud.normals = std::move(mesh->normals);
    // Colours are sRGB-encoded, as 8-bit vertex colours of meshes are read.
    cloud.colors.reserve(mesh->colors.size());
    for (const glm::vec4& c : mesh->colors) {
        cloud.colors.emplace_back(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b), c.a);
    }
    return cloud;
}

}  // namespace flypath::ply
