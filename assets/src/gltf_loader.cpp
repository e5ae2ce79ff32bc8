// glTF 2.0 loading: read the file ourselves (limits, .glb framing), check the JSON against the
// schema (gltf_schema.h), let tinygltf parse it with file access and image decoding under our
// control, decode compressed geometry (gltf_compression.h), validate everything, and only then
// read accessors, flatten the node hierarchy and decode the base colour textures.
#include "flypath/assets/gltf_loader.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <optional>
#include <set>
#include <system_error>

#include "file_sandbox.h"
#include "flypath/core/large_array.h"
#include "gltf_compression.h"
#include "gltf_instancing.h"
#include "gltf_materials.h"
#include "gltf_schema.h"
#include "gltf_validate.h"
#include "mesh_placement.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;

// Deeper JSON than this is no glTF anyone wrote by hand or tool; tinygltf converts `extras`
// recursively, so unbounded nesting would overflow the stack.
constexpr int kMaxJsonNesting = 128;

Error fail(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what);
}

// The same decoding tinygltf applies to buffer and image URIs before it opens them.
std::string percentDecode(const std::string& uri) {
    auto hexValue = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string decoded;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            decoded += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            decoded += static_cast<char>(hexValue(uri[i + 1]) * 16 + hexValue(uri[i + 2]));
            i += 2;
        } else {
            decoded += uri[i];
        }
    }
    return decoded;
}

// File access for the URIs inside a model: tinygltf calls these for buffers and images.
struct FileAccess {
    files::Sandbox sandbox;  // the model's folder, canonical
    std::string basePrefix;  // what tinygltf puts in front of a URI: folder + "/"
    std::uint64_t maxFileBytes = 0;
    std::map<std::string, std::string> refusals;  // decoded URI -> why it was not opened

    // Why a (decoded) URI may not be opened, or nothing when it may.
    std::optional<std::string> refusal(const std::string& uri) const {
        return sandbox.refusal(uri);
    }

    // The URI part of a path tinygltf built, or nothing for a path outside the model folder
    // (tinygltf also searches the working directory, which we never want).
    std::optional<std::string> uriOf(const std::string& path) const {
        if (path.rfind(basePrefix, 0) != 0) return std::nullopt;
        return path.substr(basePrefix.size());
    }

    static bool fileExists(const std::string& path, void* user) {
        auto* access = static_cast<FileAccess*>(user);
        try {
            const std::optional<std::string> uri = access->uriOf(path);
            if (!uri)
                return fs::path(path).is_absolute() && access->sandbox.allowExternalFiles() &&
                       !access->refusal(path);
            if (auto reason = access->refusal(*uri)) {
                access->refusals[*uri] = *reason;
                return false;
            }
            return true;
        } catch (...) {
            return false;
        }
    }

    static std::string expandFilePath(const std::string& path, void* user) {
        auto* access = static_cast<FileAccess*>(user);
        // tinygltf joins even absolute URIs to the folder; give them back when allowed.
        const std::optional<std::string> uri = access->uriOf(path);
        if (uri && access->sandbox.allowExternalFiles() && fs::path(*uri).is_absolute()) {
            return *uri;
        }
        return path;
    }

    static bool readFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                         void* user) {
        auto* access = static_cast<FileAccess*>(user);
        try {
            if (auto reason = files::readWholeFile(path, access->maxFileBytes, *out)) {
                if (err) *err += *reason;
                const std::optional<std::string> uri = access->uriOf(path);
                access->refusals[uri.value_or(path)] = *reason;
                return false;
            }
            return true;
        } catch (...) {
            if (err) *err += "cannot be read";
            return false;
        }
    }

    static bool writeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                          void*) {
        if (err) *err += "flypath never writes files while loading";
        return false;
    }
};

// Keeps the encoded bytes of URI images; bufferView images are read after validation, because
// tinygltf 2.7 hands the callback a pointer it never range-checked.
bool captureImageBytes(tinygltf::Image* image, const int imageIndex, std::string*, std::string*,
                       int, int, const unsigned char* bytes, int size, void* user) {
    if (image == nullptr || image->bufferView >= 0 || bytes == nullptr || size <= 0) return true;
    try {
        auto* images = static_cast<gltf::EncodedImages*>(user);
        (*images)[imageIndex].assign(bytes, bytes + size);
    } catch (...) {
        // Out of memory for one image is a material problem: it loads without the texture.
    }
    return true;
}

int jsonNestingDepth(const unsigned char* text, std::size_t size) {
    int depth = 0;
    int deepest = 0;
    bool inString = false;
    for (std::size_t i = 0; i < size; ++i) {
        const unsigned char c = text[i];
        if (inString) {
            if (c == '\\') {
                ++i;
            } else if (c == '"') {
                inString = false;
            }
        } else if (c == '"') {
            inString = true;
        } else if (c == '{' || c == '[') {
            deepest = std::max(deepest, ++depth);
        } else if (c == '}' || c == ']') {
            --depth;
        }
    }
    return deepest;
}

std::uint32_t readLittleEndian32(const unsigned char* bytes) {
    return std::uint32_t(bytes[0]) | std::uint32_t(bytes[1]) << 8 | std::uint32_t(bytes[2]) << 16 |
           std::uint32_t(bytes[3]) << 24;
}

// Checks the .glb header and chunk table against the file size; the JSON chunk on success.
Expected<std::pair<std::size_t, std::size_t>> checkGlbFraming(
    const std::vector<unsigned char>& bytes, const std::string& fileLabel) {
    const std::size_t size = bytes.size();
    if (size < 20) {
        return fail(fileLabel, "truncated .glb: " + std::to_string(size) +
                                   " bytes, but the header and JSON chunk header need 20");
    }
    const std::uint32_t version = readLittleEndian32(&bytes[4]);
    const std::uint32_t length = readLittleEndian32(&bytes[8]);
    if (version != 2) {
        return fail(fileLabel, "is binary glTF version " + std::to_string(version) +
                                   "; only version 2 is supported");
    }
    if (length > size) {
        return fail(fileLabel, "truncated .glb: the header says " + std::to_string(length) +
                                   " bytes, but the file has " + std::to_string(size));
    }
    const std::uint64_t jsonLength = readLittleEndian32(&bytes[12]);
    if (readLittleEndian32(&bytes[16]) != 0x4E4F534Au) {
        return fail(fileLabel, "the first .glb chunk is not JSON");
    }
    const std::uint64_t jsonEnd = 20 + jsonLength;
    if (jsonLength == 0 || jsonEnd > length) {
        return fail(fileLabel, "truncated .glb: the JSON chunk needs bytes 20.." +
                                   std::to_string(jsonEnd) + ", but the file has " +
                                   std::to_string(length));
    }
    if (jsonEnd < length) {
        if (jsonEnd + 8 > length) {
            return fail(fileLabel, "truncated .glb: the BIN chunk header is incomplete");
        }
        const std::uint64_t binLength = readLittleEndian32(&bytes[jsonEnd]);
        if (jsonEnd + 8 + binLength > length) {
            return fail(fileLabel, "truncated .glb: the BIN chunk needs bytes " +
                                       std::to_string(jsonEnd + 8) + ".." +
                                       std::to_string(jsonEnd + 8 + binLength) +
                                       ", but the file has " + std::to_string(length));
        }
        if (readLittleEndian32(&bytes[jsonEnd + 4]) != 0x004E4942u) {
            return fail(fileLabel, "the second .glb chunk is not BIN");
        }
    }
    return std::pair<std::size_t, std::size_t>{20, static_cast<std::size_t>(jsonLength)};
}

std::string oneLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text;
}

// A glTF document as tinygltf parsed it, with compressed data decoded, and the warnings the
// schema check gave.
struct ParsedDocument {
    tinygltf::Model model;
    std::vector<std::string> warnings;
};

// A .glb of the JSON `text` and, when `bin` is given, a BIN chunk of its `binLength` bytes.
std::vector<unsigned char> makeGlb(std::string text, const unsigned char* bin,
                                   std::size_t binLength) {
    while (text.size() % 4 != 0) text += ' ';
    const std::size_t binChunk = bin != nullptr ? 8 + (binLength + 3) / 4 * 4 : 0;
    std::vector<unsigned char> out(20 + text.size() + binChunk, 0);
    auto put32 = [&](std::size_t at, std::uint64_t v) {
        for (int k = 0; k < 4; ++k) out[at + k] = static_cast<unsigned char>(v >> (8 * k));
    };
    std::memcpy(out.data(), "glTF", 4);
    put32(4, 2);
    put32(8, out.size());
    put32(12, text.size());
    put32(16, 0x4E4F534Au);
    std::memcpy(out.data() + 20, text.data(), text.size());
    if (bin != nullptr) {
        const std::size_t at = 20 + text.size();
        put32(at, binChunk - 8);
        put32(at + 4, 0x004E4942u);
        if (binLength > 0) std::memcpy(out.data() + at + 8, bin, binLength);
    }
    return out;
}

// From this size on, the .glb's BIN chunk does not go through tinygltf, which would copy it
// (a copy of a 200 MB chunk costs more than the parse on a virtual machine: BENCHMARKS.md
// "Loading large models").
constexpr std::uint64_t kHandOverBytes = 4u << 20;

// How much of buffer 0 (the BIN chunk) tinygltf must see when the rest is handed over: the
// bytes up to the end of the last image stored in it, which tinygltf points its image callback
// at while parsing (at least 1, since tinygltf copies at least a byte), or all of it when the
// images cannot be read as the schema expects.
std::uint64_t tinygltfPrefixOfBuffer0(const nlohmann::json& json, std::uint64_t byteLength) {
    std::uint64_t prefix = 1;
    const auto images = json.find("images");
    if (images == json.end()) return prefix;
    const auto views = json.find("bufferViews");
    if (!images->is_array()) return byteLength;
    for (const nlohmann::json& image : *images) {
        if (!image.is_object() || !image.contains("bufferView")) continue;
        const nlohmann::json& index = image["bufferView"];
        if (!index.is_number_unsigned() || views == json.end() || !views->is_array() ||
            index.get<std::uint64_t>() >= views->size()) {
            return byteLength;
        }
        const nlohmann::json& view = (*views)[index.get<std::size_t>()];
        if (!view.is_object()) return byteLength;
        const auto unsignedAt = [&](const char* key, std::uint64_t fallback) {
            const auto it = view.find(key);
            if (it == view.end()) return std::optional<std::uint64_t>(fallback);
            if (!it->is_number_unsigned()) return std::optional<std::uint64_t>();
            return std::optional<std::uint64_t>(it->get<std::uint64_t>());
        };
        const std::optional<std::uint64_t> buffer = unsignedAt("buffer", 0);
        const std::optional<std::uint64_t> offset = unsignedAt("byteOffset", 0);
        const std::optional<std::uint64_t> length = unsignedAt("byteLength", 0);
        if (!buffer || !offset || !length || *offset > byteLength || *length > byteLength) {
            return byteLength;
        }
        if (*buffer == 0) prefix = std::max(prefix, *offset + *length);
    }
    return std::min(prefix, byteLength);
}

// glTF 1.0 before anything else: its documents hold objects where 2.0 has arrays, so the
// schema's messages would be about the wrong thing.
Status checkGltfVersion(const nlohmann::json& json, const std::string& fileLabel) {
    const auto asset = json.find("asset");
    const bool versionOne = asset != json.end() && asset->is_object() &&
                            asset->contains("version") && (*asset)["version"].is_string() &&
                            (*asset)["version"].get<std::string>().rfind("1.", 0) == 0;
    const bool objectsOfOne = json.contains("accessors") && json["accessors"].is_object();
    if (versionOne || objectsOfOne) {
        return fail(fileLabel,
                    "is glTF 1.0; only glTF 2.0 is supported (`assimp export IN OUT.glb` or "
                    "Blender convert it)");
    }
    return {};
}

// Parses the document with tinygltf. The returned model holds every buffer; images that came
// from a URI are in `encodedImages`.
Expected<ParsedDocument> parseDocument(const fs::path& file, const std::string& fileLabel,
                                       const GltfLoadOptions& options,
                                       gltf::EncodedImages& encodedImages) {
    std::vector<unsigned char> bytes;
    if (auto reason = files::readWholeFile(file, options.maxFileBytes, bytes)) {
        return fail(fileLabel, *reason);
    }
    if (bytes.size() > std::numeric_limits<std::uint32_t>::max()) {
        return fail(fileLabel, "is larger than 4 GiB, which glTF does not allow");
    }

    std::error_code error;
    const fs::path folder = fs::weakly_canonical(fs::absolute(file, error).parent_path(), error);
    FileAccess access{files::Sandbox(folder, options.allowExternalFiles),
                      folder.string() + "/",
                      options.maxFileBytes,
                      {}};

    tinygltf::TinyGLTF parser;
    parser.SetFsCallbacks({&FileAccess::fileExists, &FileAccess::expandFilePath,
                           &FileAccess::readFile, &FileAccess::writeFile, &access});
    parser.SetImageLoader(&captureImageBytes, &encodedImages);

    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::size_t jsonBegin = 0;
    std::size_t jsonLength = bytes.size();
    if (binary) {
        auto chunk = checkGlbFraming(bytes, fileLabel);
        if (!chunk) return chunk.error();
        std::tie(jsonBegin, jsonLength) = *chunk;
    } else {
        const auto firstText = std::find_if(bytes.begin(), bytes.end(), [](unsigned char c) {
            return c != ' ' && c != '\t' && c != '\r' && c != '\n';
        });
        if (firstText == bytes.end() || *firstText != '{') {
            const bool glbName = file.extension() == ".glb" || file.extension() == ".GLB";
            return fail(fileLabel, glbName ? "is not binary glTF (it does not start with \"glTF\")"
                                           : "is neither glTF JSON nor binary glTF");
        }
    }
    if (jsonNestingDepth(bytes.data() + jsonBegin, jsonLength) > kMaxJsonNesting) {
        return fail(fileLabel,
                    "its JSON nests deeper than " + std::to_string(kMaxJsonNesting) + " levels");
    }

    // The schema first, on the file's own JSON: tinygltf ignores wrong types in silence.
    ParsedDocument parsedDocument;
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(
            bytes.begin() + static_cast<std::ptrdiff_t>(jsonBegin),
            bytes.begin() + static_cast<std::ptrdiff_t>(jsonBegin + jsonLength));
    } catch (const nlohmann::json::exception& exception) {
        return fail(fileLabel, std::string("invalid glTF: the JSON does not parse (") +
                                   exception.what() + ")");
    }
    if (auto status = checkGltfVersion(json, fileLabel); !status) return status.error();
    Expected<gltf::SchemaResult> schema =
        gltf::checkSchema(json, fileLabel, parsedDocument.warnings);
    if (!schema) return schema.error();
    bool modified = schema->modified;
    Expected<gltf::CompressionPlan> plan =
        gltf::prepareCompressed(json, binary, fileLabel, modified);
    if (!plan) return plan.error();

    // The BIN chunk (checked by checkGlbFraming), when the file has one.
    const std::size_t jsonEnd = jsonBegin + jsonLength;
    const std::uint32_t glbLength = binary ? readLittleEndian32(&bytes[8]) : 0;
    const bool hasBin = binary && jsonEnd < glbLength;
    const std::size_t binBegin = hasBin ? jsonEnd + 8 : 0;
    const std::uint64_t binLength = hasBin ? readLittleEndian32(&bytes[jsonEnd]) : 0;
    // A large buffer 0 in the BIN chunk is handed over to the parsed document instead of
    // copied: tinygltf is told it is `prefix` bytes long and gets only those.
    std::optional<std::uint64_t> handedOver;  // buffer 0's byteLength
    std::uint64_t prefix = binLength;
    if (hasBin && json.contains("buffers") && json["buffers"].is_array() &&
        !json["buffers"].empty() && json["buffers"][0].is_object()) {
        nlohmann::json& buffer = json["buffers"][0];
        const auto byteLength = buffer.find("byteLength");
        if (!buffer.contains("uri") && byteLength != buffer.end() &&
            byteLength->is_number_unsigned() && byteLength->get<std::uint64_t>() <= binLength &&
            byteLength->get<std::uint64_t>() >= kHandOverBytes) {
            handedOver = byteLength->get<std::uint64_t>();
            prefix = tinygltfPrefixOfBuffer0(json, *handedOver);
            if (prefix < *handedOver) {
                *byteLength = prefix;
                modified = true;
            } else {
                handedOver.reset();
            }
        }
    }
    std::vector<unsigned char> rewritten;  // what tinygltf parses, when not `bytes`
    if (modified) {
        // tinygltf reads what the checks left: the JSON written again.
        std::string text = json.dump();
        if (binary) {
            rewritten = makeGlb(std::move(text), hasBin ? &bytes[binBegin] : nullptr,
                                static_cast<std::size_t>(prefix));
        } else {
            rewritten.assign(text.begin(), text.end());
        }
    }
    json = nlohmann::json();
    if (handedOver) {
        // Buffer 0's bytes to the front, the rest dropped: the buffer's data, in place.
        std::memmove(bytes.data(), &bytes[binBegin], static_cast<std::size_t>(*handedOver));
        bytes.resize(static_cast<std::size_t>(*handedOver));
    }
    const std::vector<unsigned char>& input = modified ? rewritten : bytes;

    tinygltf::Model& document = parsedDocument.model;
    std::string errors;
    std::string warnings;
    bool parsed = false;
    try {
        if (binary) {
            const std::uint32_t length = readLittleEndian32(&input[8]);
            parsed = parser.LoadBinaryFromMemory(&document, &errors, &warnings, input.data(),
                                                 length, folder.string());
        } else {
            parsed = parser.LoadASCIIFromString(
                &document, &errors, &warnings, reinterpret_cast<const char*>(input.data()),
                static_cast<unsigned int>(input.size()), folder.string());
        }
    } catch (const std::exception& exception) {
        errors += exception.what();
        parsed = false;
    } catch (...) {
        errors += "unknown parser failure";
        parsed = false;
    }
    if (!parsed) {
        // tinygltf parses buffers first and stops at the one it could not load.
        for (const auto& [uri, reason] : access.refusals) {
            return fail(fileLabel, "buffer " + std::to_string(document.buffers.size()) + " uri \"" +
                                       uri + "\" " + reason);
        }
        return fail(fileLabel, "invalid glTF: " + oneLine(errors));
    }

    rewritten = {};
    if (handedOver) {
        if (document.buffers.empty() || document.buffers[0].data.size() != prefix) {
            return fail(fileLabel, "invalid glTF: buffer 0 was not read from the BIN chunk");
        }
        document.buffers[0].data.swap(bytes);
    }
    bytes = {};

    // A URI image tinygltf could not open only warned; one that escapes the folder is an error.
    for (std::size_t i = 0; i < document.images.size(); ++i) {
        const std::string& uri = document.images[i].uri;
        if (uri.empty() || uri.rfind("data:", 0) == 0) continue;
        const std::string decoded = percentDecode(uri);
        const std::optional<std::string> reason = access.refusal(decoded);
        if (reason && reason->find("not allowed") != std::string::npos) {
            return fail(fileLabel,
                        "image " + std::to_string(i) + " uri \"" + uri + "\" " + *reason);
        }
    }
    if (auto status = gltf::decodeCompressed(document, *plan, fileLabel, options); !status) {
        return status.error();
    }
    return parsedDocument;
}

// A mesh placed in the world by a node.
struct MeshInstance {
    int node = -1;
    int mesh = -1;
    glm::dmat4 worldFromMesh{1.0};
};

glm::dmat4 parentFromNode(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());
    glm::dvec3 translation(0.0);
    glm::dquat rotation(1.0, 0.0, 0.0, 0.0);
    glm::dvec3 scale(1.0);
    if (node.translation.size() == 3) translation = glm::make_vec3(node.translation.data());
    if (node.rotation.size() == 4) {
        // glTF stores x, y, z, w; glm's constructor takes w first.
        rotation = glm::normalize(
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
    }
    if (node.scale.size() == 3) scale = glm::make_vec3(node.scale.data());
    return glm::translate(glm::dmat4(1.0), translation) * glm::mat4_cast(rotation) *
           glm::scale(glm::dmat4(1.0), scale);
}

std::vector<MeshInstance> collectInstances(const tinygltf::Model& document,
                                           const glm::dmat4& worldFromScene,
                                           std::vector<NamedNode>* named = nullptr) {
    std::vector<MeshInstance> instances;
    std::vector<std::pair<int, glm::dmat4>> stack;  // node, sceneFromParent
    const std::vector<int> roots = gltf::rootNodes(document);
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
        stack.emplace_back(*it, worldFromScene);
    while (!stack.empty()) {
        const auto [nodeIndex, worldFromParent] = stack.back();
        stack.pop_back();
        const tinygltf::Node& node = document.nodes[nodeIndex];
        const glm::dmat4 worldFromNode = worldFromParent * parentFromNode(node);
        if (const auto instancing =
                node.mesh >= 0 ? gltf::instancingOf(document, node) : std::nullopt) {
            for (std::size_t i = 0; i < instancing->count; ++i) {
                instances.push_back(
                    {nodeIndex, node.mesh,
                     worldFromNode * gltf::nodeFromInstance(document, *instancing, i)});
            }
        } else if (node.mesh >= 0) {
            instances.push_back({nodeIndex, node.mesh, worldFromNode});
        }
        if (named && !node.name.empty()) named->push_back({node.name, glm::vec3(worldFromNode[3])});
        for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) {
            stack.emplace_back(*child, worldFromNode);
        }
    }
    return instances;
}

int attributeAccessor(const tinygltf::Primitive& primitive, const char* semantic) {
    auto it = primitive.attributes.find(semantic);
    return it == primitive.attributes.end() ? -1 : it->second;
}

const char* modeName(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return "POINTS";
        case TINYGLTF_MODE_LINE:
            return "LINES";
        case TINYGLTF_MODE_LINE_LOOP:
            return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP:
            return "LINE_STRIP";
        case TINYGLTF_MODE_TRIANGLES:
            return "TRIANGLES";
        case TINYGLTF_MODE_TRIANGLE_STRIP:
            return "TRIANGLE_STRIP";
        case TINYGLTF_MODE_TRIANGLE_FAN:
            return "TRIANGLE_FAN";
        default:
            return "unknown";
    }
}

bool isTriangleMode(int mode) {
    return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
           mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

bool isLoadable(const tinygltf::Primitive& primitive) {
    return isTriangleMode(primitive.mode) && attributeAccessor(primitive, "POSITION") >= 0;
}

std::uint64_t cornerCountOf(const tinygltf::Model& document, const tinygltf::Primitive& primitive) {
    const int source =
        primitive.indices >= 0 ? primitive.indices : attributeAccessor(primitive, "POSITION");
    return document.accessors[source].count;
}

// At most this many triangles (degenerate strip and fan triangles included).
std::uint64_t triangleCountOf(const tinygltf::Model& document,
                              const tinygltf::Primitive& primitive) {
    if (!isLoadable(primitive)) return 0;
    const std::uint64_t corners = cornerCountOf(document, primitive);
    if (primitive.mode == TINYGLTF_MODE_TRIANGLES) return corners / 3;
    return corners >= 3 ? corners - 2 : 0;
}

// A strip's or fan's corner sequence as a triangle list (glTF 2.0, "Primitive Topologies").
// Triangles that repeat a vertex (how strips are joined) are dropped: they have no area.
std::vector<glm::uvec3> stripOrFanTriangles(const std::vector<std::uint32_t>& corners, int mode) {
    std::vector<glm::uvec3> list;
    if (corners.size() < 3) return list;
    reserveLarge(list, corners.size() - 2);
    for (std::size_t i = 0; i + 2 < corners.size(); ++i) {
        std::uint32_t a, b, c;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // Every other triangle swaps its first two corners, so all keep the strip's winding.
            a = corners[i + (i % 2)];
            b = corners[i + 1 - (i % 2)];
            c = corners[i + 2];
        } else {
            a = corners[i + 1];
            b = corners[i + 2];
            c = corners[0];
        }
        if (a == b || b == c || a == c) continue;
        list.emplace_back(a, b, c);
    }
    return list;
}

// Which uv set a primitive's base colour texture reads, and the transform to apply to it.
struct UvChoice {
    int set = 0;  // TEXCOORD_<set>
    std::optional<glm::dmat3> transform;
};

// Vertices (or triangles) a parallel loop of the decoder gives each task at least.
constexpr std::size_t kGrain = 1 << 14;

// A primitive's triangles, as indices into its vertex attributes, by its mode.
std::vector<glm::uvec3> primitiveTriangles(const tinygltf::Model& document,
                                           const tinygltf::Primitive& primitive,
                                           std::size_t vertexCount) {
    const std::optional<gltf::AccessorReader> indices =
        primitive.indices >= 0 ? std::optional(gltf::AccessorReader(document, primitive.indices))
                               : std::nullopt;
    const std::size_t cornerCount = indices ? indices->count() : vertexCount;
    auto corner = [&](std::size_t i) {
        return indices ? indices->index(i) : static_cast<std::uint32_t>(i);
    };
    if (primitive.mode == TINYGLTF_MODE_TRIANGLES) {
        std::vector<glm::uvec3> triangles;
        allocateLarge(triangles, cornerCount / 3);
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, triangles.size(), kGrain),
            [&](const tbb::blocked_range<std::size_t>& range) {
                for (std::size_t t = range.begin(); t != range.end(); ++t) {
                    triangles[t] = {corner(3 * t), corner(3 * t + 1), corner(3 * t + 2)};
                }
            });
        return triangles;
    }
    std::vector<std::uint32_t> corners;
    allocateLarge(corners, cornerCount);
    for (std::size_t i = 0; i < cornerCount; ++i) corners[i] = corner(i);
    return stripOrFanTriangles(corners, primitive.mode);
}

// Renumbers the vertices the triangles use as 0, 1, ... in their order in the file, so an
// instance never copies vertices no triangle touches. The used vertices' old numbers, or
// nothing when the triangles use every vertex (and keep their numbers).
std::optional<std::vector<std::uint32_t>> renumberUsedVertices(std::vector<glm::uvec3>& triangles,
                                                               std::size_t vertexCount) {
    std::vector<std::uint32_t> used;
    if (vertexCount <= 12 * triangles.size() + 1024) {
        // A table indexed by vertex: marked in parallel, numbered by a running count.
        std::vector<std::uint32_t> newIndex;
        allocateLarge(newIndex, vertexCount);
        std::fill(newIndex.begin(), newIndex.end(), 0u);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), kGrain),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              for (std::size_t t = range.begin(); t != range.end(); ++t) {
                                  for (int k = 0; k < 3; ++k) {
                                      std::atomic_ref<std::uint32_t>(newIndex[triangles[t][k]])
                                          .store(1u, std::memory_order_relaxed);
                                  }
                              }
                          });
        std::uint32_t next = 0;
        for (std::uint32_t& entry : newIndex) {
            const bool isUsed = entry != 0;
            entry = next;
            next += isUsed ? 1 : 0;
        }
        if (next == vertexCount) return std::nullopt;
        used.reserve(next);
        for (std::size_t v = 0; v < vertexCount; ++v) {
            const std::uint32_t after = v + 1 < vertexCount ? newIndex[v + 1] : next;
            if (after != newIndex[v]) used.push_back(static_cast<std::uint32_t>(v));
        }
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), kGrain),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              for (std::size_t t = range.begin(); t != range.end(); ++t) {
                                  for (int k = 0; k < 3; ++k)
                                      triangles[t][k] = newIndex[triangles[t][k]];
                              }
                          });
        return used;
    }
    // A few triangles over a huge vertex array (possible without a bufferView): the sorted
    // list of the used vertices instead of a table.
    used.reserve(3 * triangles.size());
    for (const glm::uvec3& t : triangles) used.insert(used.end(), {t.x, t.y, t.z});
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    if (used.size() == vertexCount) return std::nullopt;
    for (glm::uvec3& t : triangles) {
        for (int k = 0; k < 3; ++k) {
            t[k] = static_cast<std::uint32_t>(std::lower_bound(used.begin(), used.end(), t[k]) -
                                              used.begin());
        }
    }
    return used;
}

// One primitive's vertices in mesh space, reduced to the vertices its triangles use.
mesh::Geometry decodePrimitive(const tinygltf::Model& document,
                               const tinygltf::Primitive& primitive, const UvChoice& uv) {
    mesh::Geometry geometry;
    const int positionAccessor = attributeAccessor(primitive, "POSITION");
    const std::size_t vertexCount = document.accessors[positionAccessor].count;
    geometry.triangles = primitiveTriangles(document, primitive, vertexCount);
    const std::optional<std::vector<std::uint32_t>> used =
        renumberUsedVertices(geometry.triangles, vertexCount);
    const std::size_t kept = used ? used->size() : vertexCount;

    // Only the used vertices are read: primitives that share one large vertex array (strips
    // and fans often do) each convert just their own. Each vertex on its own, in parallel.
    auto gather = [&](int accessor, auto& out, std::size_t spare, auto makeValue) {
        if (accessor < 0) return;
        const gltf::AccessorReader reader(document, accessor);
        reserveLarge(out, kept + spare);
        out.resize(kept);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kept, kGrain),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              float values[4];
                              for (std::size_t v = range.begin(); v != range.end(); ++v) {
                                  reader.floats(used ? (*used)[v] : v, values);
                                  out[v] = makeValue(values, reader.components());
                              }
                          });
    };
    // One spare position: the renderer lets Embree read the array in place, with a 16-byte
    // load of the last vertex.
    gather(positionAccessor, geometry.positions, 1,
           [](const float* p, int) { return glm::vec3(p[0], p[1], p[2]); });
    gather(attributeAccessor(primitive, "NORMAL"), geometry.normals, 0,
           [](const float* n, int) { return glm::vec3(n[0], n[1], n[2]); });
    gather(attributeAccessor(primitive, ("TEXCOORD_" + std::to_string(uv.set)).c_str()),
           geometry.uvs, 0, [&](const float* t, int) {
               if (!uv.transform) return glm::vec2(t[0], t[1]);
               const glm::dvec3 moved = *uv.transform * glm::dvec3(t[0], t[1], 1.0);
               return glm::vec2(moved.x, moved.y);
           });
    gather(attributeAccessor(primitive, "COLOR_0"), geometry.colors, 0,
           [](const float* c, int components) {
               return glm::vec4(c[0], c[1], c[2], components == 4 ? c[3] : 1.0f);
           });
    return geometry;
}

// What the renderer would show wrongly, each said once for the primitive WHERE: COLOR_0 outside
// [0, 1] (Assimp writes -1) is clamped, and normals of zero length (the Khronos validator's
// ACCESSOR_VECTOR3_NON_UNIT) are left for the placement to compute from the faces.
void repairAttributes(mesh::Geometry& geometry, const std::string& where,
                      const std::function<void(const std::string&)>& warn) {
    std::size_t clamped = 0;
    for (glm::vec4& colour : geometry.colors) {
        const glm::vec4 inRange = glm::clamp(colour, 0.0f, 1.0f);
        // NaN fails every comparison: max(NaN, 0) is taken as 0 here.
        const glm::vec4 fixed(
            std::isnan(colour.x) ? 0.0f : inRange.x, std::isnan(colour.y) ? 0.0f : inRange.y,
            std::isnan(colour.z) ? 0.0f : inRange.z, std::isnan(colour.w) ? 1.0f : inRange.w);
        if (fixed != colour) {
            colour = fixed;
            ++clamped;
        }
    }
    if (clamped > 0) {
        warn(where + " has " + std::to_string(clamped) + " of its " +
             std::to_string(geometry.colors.size()) +
             " COLOR_0 values outside [0, 1]; clamped to [0, 1]");
    }
    std::size_t zeroLength = 0;
    for (const glm::vec3& normal : geometry.normals) {
        const double length = glm::length(glm::dvec3(normal));  // as the placement measures it
        zeroLength += !(length > 1e-30) || !std::isfinite(length);
    }
    if (zeroLength > 0) {
        warn(where + " has " + std::to_string(zeroLength) + " of its " +
             std::to_string(geometry.normals.size()) +
             " normals of zero length (or not finite); those are computed from the faces");
    }
}

// Takes the model's centre (GltfLoadOptions::recentre) off the instances' transforms and the
// named nodes' origins, in double, keeping it in Model::origin.
void recentre(const tinygltf::Model& document,
              const std::map<std::pair<int, int>, mesh::Geometry>& decoded,
              const glm::mat4& placement, Model& model, std::vector<MeshInstance>& instances) {
    mesh::PlacedBounds bounds;
    for (const MeshInstance& instance : instances) {
        const auto& primitives = document.meshes[instance.mesh].primitives;
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            auto it = decoded.find({instance.mesh, static_cast<int>(p)});
            if (it != decoded.end()) bounds.add(it->second.positions, instance.worldFromMesh);
        }
    }
    model.origin = bounds.centre();
    if (model.origin == glm::dvec3(0.0)) return;
    model.nodes.clear();
    instances = collectInstances(
        document, glm::translate(glm::dmat4(1.0), -model.origin) * glm::dmat4(placement),
        &model.nodes);
}

Expected<Model> buildModel(const tinygltf::Model& document, const gltf::EncodedImages& images,
                           const std::string& fileLabel, const GltfLoadOptions& options,
                           const glm::mat4& placement, std::vector<std::string> warnings) {
    Model model;
    model.warnings = std::move(warnings);
    auto warn = [&](const std::string& what) { model.warnings.push_back(fileLabel + ": " + what); };

    std::vector<MeshInstance> instances =
        collectInstances(document, glm::dmat4(placement), &model.nodes);
    std::uint64_t triangles = 0;
    bool pointsOrLines = false;
    for (const MeshInstance& instance : instances) {
        for (const tinygltf::Primitive& primitive : document.meshes[instance.mesh].primitives) {
            pointsOrLines = pointsOrLines || !isTriangleMode(primitive.mode);
            triangles += triangleCountOf(document, primitive);
            if (triangles > options.maxTriangles) {
                return fail(fileLabel,
                            "has more triangles in its scene than the limit maxTriangles (" +
                                std::to_string(options.maxTriangles) + ")");
            }
        }
    }
    if (triangles == 0) {
        const std::string scene = document.defaultScene >= 0
                                      ? "scene " + std::to_string(document.defaultScene)
                                      : std::string("the scene (all root nodes)");
        if (pointsOrLines) {
            return fail(fileLabel, scene +
                                       " has no triangles: its primitives are points or lines, "
                                       "which flypath does not support (it renders triangles, "
                                       "triangle strips and triangle fans)");
        }
        return fail(fileLabel, scene +
                                   " has no triangles (no node with a mesh primitive of mode "
                                   "TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN with POSITION)");
    }

    // Warn once per primitive, however many nodes instance its mesh.
    std::set<int> usedMeshes;
    for (const MeshInstance& instance : instances) usedMeshes.insert(instance.mesh);
    std::map<std::pair<int, int>, mesh::Geometry> decoded;
    bool precisionWarned = false;
    for (int meshIndex : usedMeshes) {
        const auto& primitives = document.meshes[meshIndex].primitives;
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            const tinygltf::Primitive& primitive = primitives[p];
            const std::string where =
                "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(p);
            if (!isTriangleMode(primitive.mode)) {
                warn(where + " has mode " + std::to_string(primitive.mode) + " (" +
                     modeName(primitive.mode) +
                     "): points or lines, which flypath does not support; skipped");
                continue;
            }
            if (attributeAccessor(primitive, "POSITION") < 0) {
                warn(where + " has no POSITION attribute; skipped");
                continue;
            }
            int material = -1;
            if (primitive.material >= 0 &&
                static_cast<std::size_t>(primitive.material) < document.materials.size()) {
                material = primitive.material;
            } else if (primitive.material != -1) {
                warn(where + " refers to material " + std::to_string(primitive.material) +
                     ", but there are " + std::to_string(document.materials.size()) +
                     " materials; using the default material");
            }
            UvChoice uv;
            if (const std::optional<gltf::BaseColorUvs> chosen =
                    material >= 0 ? gltf::baseColorUvs(document, material) : std::nullopt) {
                uv.set = chosen->texCoord;
                uv.transform = chosen->transform;
                const std::string semantic = "TEXCOORD_" + std::to_string(uv.set);
                if (attributeAccessor(primitive, semantic.c_str()) < 0) {
                    warn(where + " has no " + semantic + ", which material " +
                         std::to_string(material) + " baseColorTexture reads; shown untextured");
                }
            }
            mesh::Geometry geometry = decodePrimitive(document, primitive, uv);
            repairAttributes(geometry, where, warn);
            if (!precisionWarned) {
                if (auto lost = mesh::lostPrecision(geometry.positions, geometry.triangles)) {
                    warn(where + ": " + *lost);
                    precisionWarned = true;
                }
            }
            const std::uint64_t corners = cornerCountOf(document, primitive);
            if (primitive.mode == TINYGLTF_MODE_TRIANGLES && corners % 3 != 0) {
                warn(where + " has " + std::to_string(corners) +
                     " triangle corners, not a multiple of 3; the last " +
                     std::to_string(corners % 3) + " are ignored");
            }
            geometry.material = material;
            decoded.emplace(std::make_pair(meshIndex, static_cast<int>(p)), std::move(geometry));
        }
    }

    if (options.recentre) recentre(document, decoded, placement, model, instances);

    // The last instance of a primitive takes its decoded arrays; the others copy them.
    std::map<int, int> instancesLeft;  // mesh -> instances not yet placed
    for (const MeshInstance& instance : instances) ++instancesLeft[instance.mesh];
    for (const MeshInstance& instance : instances) {
        const auto& primitives = document.meshes[instance.mesh].primitives;
        const bool last = --instancesLeft[instance.mesh] == 0;
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            auto it = decoded.find({instance.mesh, static_cast<int>(p)});
            if (it == decoded.end() || it->second.triangles.empty()) continue;
            const std::string mover = "node " + std::to_string(instance.node) + " moves mesh " +
                                      std::to_string(instance.mesh) + " primitive " +
                                      std::to_string(p);
            Expected<TriangleMesh> mesh =
                last ? mesh::place(std::move(it->second), instance.worldFromMesh, fileLabel, mover)
                     : mesh::place(it->second, instance.worldFromMesh, fileLabel, mover);
            if (!mesh) return mesh.error();
            model.meshes.push_back(std::move(mesh).value());
        }
    }
    if (model.meshes.empty()) {
        return fail(fileLabel, "has no triangles (every triangle primitive is empty)");
    }

    if (auto status = gltf::buildMaterials(document, images, fileLabel, options, model); !status) {
        return status.error();
    }
    return model;
}

}  // namespace

Expected<Model> loadGltf(const std::filesystem::path& file, const GltfLoadOptions& options,
                         const glm::mat4& placement) {
    const std::string fileLabel = file.string();
    try {
        gltf::EncodedImages images;
        Expected<ParsedDocument> parsed = parseDocument(file, fileLabel, options, images);
        if (!parsed) return parsed.error();
        tinygltf::Model* document = &parsed->model;
        if (auto status = gltf::validateModel(*document, fileLabel, options); !status) {
            return status.error();
        }
        return buildModel(*document, images, fileLabel, options, placement,
                          std::move(parsed->warnings));
    } catch (const std::bad_alloc&) {
        return fail(fileLabel, "needs more memory than is available");
    } catch (const std::exception& exception) {
        return fail(fileLabel, std::string("could not be loaded: ") + exception.what());
    }
}

}  // namespace flypath
