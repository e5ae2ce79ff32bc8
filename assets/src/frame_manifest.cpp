#include "flypath/assets/frame_manifest.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "flypath/core/atomic_file.h"
#include "flypath/core/sha256.h"

namespace flypath {

namespace {

using OrderedJson = nlohmann::ordered_json;

constexpr const char* kManifestFormat = "flypath-frames";
constexpr int kManifestVersion = 1;
constexpr const char* kIdAttribute = "flypath:frames";
constexpr const char* kIsaAttribute = "flypath:isa";

// The file's bytes; nullopt when it does not exist.
Expected<std::optional<std::string>> readIfThere(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec) && !ec) return std::optional<std::string>();
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) {
        return Error::runtime(file.string() + ": cannot read: " + std::strerror(errno));
    }
    return std::optional<std::string>(std::move(bytes));
}

// Every field once, in file order, for the writer and the reader; `check` judges the field just
// read (the writer ignores it).
template <class Visitor, class Manifest>
void describeManifest(Visitor& v, Manifest& m) {
    v.constant("format", kManifestFormat, "expected \"flypath-frames\"");
    v.constant("version", kManifestVersion, "this flypath reads version 1");
    v.field("frames", m.frames);
    v.check(m.frames >= 1, "out of range");
    v.pair("size", m.width, m.height);
    v.check(m.width >= 1 && m.height >= 1, "out of range");
    v.field("spp", m.spp);
    v.check(m.spp >= 1, "out of range");
    v.field("sampling", m.sampling);
    v.field("frame_format", m.format);
    v.check(m.format == "png" || m.format == "exr", "expected \"png\" or \"exr\"");
    v.field("fps", m.fps);
    v.check(m.fps > 0, "out of range");
    v.field("seconds", m.seconds);
    v.field("path_sha256", m.pathSha256);
    v.field("flypath_version", m.flypathVersion);
    v.field("isa", m.isa);
}

struct ManifestWriter {
    OrderedJson root;
    template <class T>
    void constant(const char* key, const T& value, const char*) {
        root[key] = value;
    }
    template <class T>
    void field(const char* key, const T& value) {
        root[key] = value;
    }
    void pair(const char* key, int first, int second) { root[key] = {first, second}; }
    void check(bool, const char*) {}
};

// Throws std::invalid_argument for a failed check, nlohmann's exceptions for a missing field or
// one of the wrong type; `key` names the field read last.
struct ManifestReader {
    const nlohmann::json& root;
    std::string key;

    const nlohmann::json& at(const char* name) {
        key = name;
        return root.at(name);
    }
    template <class T>
    void constant(const char* name, const T& value, const char* problem) {
        if (at(name).get<T>() != value) throw std::invalid_argument(problem);
    }
    void constant(const char* name, const char* value, const char* problem) {
        if (at(name).get<std::string>() != value) throw std::invalid_argument(problem);
    }
    template <class T>
    void field(const char* name, T& out) {
        out = at(name).get<T>();
    }
    void pair(const char* name, int& first, int& second) {
        const nlohmann::json& value = at(name);
        if (!value.is_array() || value.size() != 2) throw std::invalid_argument("expected [W, H]");
        first = value[0].get<int>();
        second = value[1].get<int>();
    }
    void check(bool ok, const char* problem) {
        if (!ok) throw std::invalid_argument(problem);
    }
};

}  // namespace

std::string frameManifestToJson(const FrameManifest& manifest) {
    ManifestWriter writer;
    describeManifest(writer, manifest);
    return writer.root.dump(2) + "\n";
}

Expected<FrameManifest> frameManifestFromJson(const std::string& text, const std::string& name) {
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        return Error::badInput(name + ": not valid JSON (" + e.what() + ")");
    }
    ManifestReader reader{root, {}};
    try {
        FrameManifest manifest;
        describeManifest(reader, manifest);
        return manifest;
    } catch (const std::exception& e) {
        const std::string what = dynamic_cast<const nlohmann::json::exception*>(&e)
                                     ? "missing or of the wrong type"
                                     : e.what();
        return Error::badInput(name + ": " + reader.key + ": " + what);
    }
}

Expected<std::optional<FrameManifest>> readFrameManifest(const std::filesystem::path& folder) {
    const std::filesystem::path file = folder / kFrameManifestName;
    Expected<std::optional<std::string>> text = readIfThere(file);
    if (!text) return text.error();
    if (!*text) return std::optional<FrameManifest>();
    Expected<FrameManifest> manifest = frameManifestFromJson(**text, file.string());
    if (!manifest) return manifest.error();
    return std::optional<FrameManifest>(std::move(manifest).value());
}

Expected<bool> createFrameManifest(const std::filesystem::path& folder,
                                   const FrameManifest& manifest) {
    return createFileAtomically(folder / kFrameManifestName, frameManifestToJson(manifest));
}

std::string frameManifestId(const FrameManifest& manifest) {
    return sha256Hex(frameManifestToJson(manifest)).substr(0, 16);
}

ImageText frameText(const FrameManifest& manifest) {
    return {{kIdAttribute, frameManifestId(manifest)}, {kIsaAttribute, manifest.isa}};
}

std::string frameIsa(const ImageHeader& header) {
    const auto isa = header.text.find(kIsaAttribute);
    return isa == header.text.end() ? "none" : isa->second;
}

bool frameCarries(const ImageHeader& header, const ImageText& text) {
    for (const auto& [name, value] : text) {
        const auto found = header.text.find(name);
        if (found == header.text.end() || found->second != value) return false;
    }
    return true;
}

bool frameIsComplete(const std::filesystem::path& file, const ImageText& text) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return false;
    const Expected<ImageHeader> header = readImageHeader(file);
    return header && frameCarries(*header, text);
}

std::string frameFileName(long frame, const std::string& format) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05ld.%s", frame, format.c_str());
    return name;
}

std::string frameFilePattern(const std::string& format) { return "frame_%05d." + format; }

}  // namespace flypath
