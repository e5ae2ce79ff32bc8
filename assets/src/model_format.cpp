#include "model_format.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string_view>

namespace flypath {

namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const fs::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

struct Head {
    std::string bytes;  // the first kHeadBytes (fewer when the file is shorter)
    std::uintmax_t size = 0;
};

constexpr std::size_t kHeadBytes = 1024;

Head headOf(const fs::path& file) {
    Head head;
    std::error_code error;
    head.size = fs::file_size(file, error);
    if (error) head.size = 0;
    std::ifstream in(file, std::ios::binary);
    head.bytes.resize(kHeadBytes);
    in.read(head.bytes.data(), std::streamsize(kHeadBytes));
    head.bytes.resize(std::size_t(in.gcount()));
    return head;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The first white-space separated word, lower-cased.
std::string firstWord(const std::string& bytes) {
    std::size_t i = 0;
    while (i < bytes.size() && isSpace(bytes[i])) ++i;
    std::string word;
    while (i < bytes.size() && !isSpace(bytes[i]) && word.size() < 16) {
        word += char(std::tolower(static_cast<unsigned char>(bytes[i++])));
    }
    return word;
}

std::uint32_t littleEndian32(const std::string& bytes, std::size_t at) {
    std::uint32_t value = 0;
    for (int k = 3; k >= 0; --k) value = (value << 8) | static_cast<unsigned char>(bytes[at + k]);
    return value;
}

bool startsWith(const std::string& bytes, std::string_view prefix) {
    return bytes.size() >= prefix.size() && bytes.compare(0, prefix.size(), prefix) == 0;
}

std::optional<ModelFormat> byContent(const Head& head) {
    const std::string& b = head.bytes;
    if (startsWith(b, "glTF")) return ModelFormat::Gltf;
    if (startsWith(b, "LASF")) return ModelFormat::Las;
    const std::string word = firstWord(b);
    if (!word.empty() && word[0] == '{') return ModelFormat::Gltf;
    if (startsWith(b, "ply\n") || startsWith(b, "ply\r\n")) return ModelFormat::Ply;
    if (startsWith(b, "Kaydara FBX Binary") || startsWith(b, "; FBX")) return ModelFormat::Fbx;
    if (word.rfind("<", 0) == 0 && b.find("<COLLADA") != std::string::npos) {
        return ModelFormat::Collada;
    }
    // OFF, COFF, NOFF, CNOFF, STOFF ...: the header word ends in "off".
    if (word.size() >= 3 && word.size() <= 6 && word.compare(word.size() - 3, 3, "off") == 0) {
        return ModelFormat::Off;
    }
    // Binary STL: an 80-byte header, a triangle count and 50 bytes a triangle, exactly. Its
    // header may start with "solid" too, so this comes before the ASCII test.
    if (b.size() >= 84 && head.size == 84 + 50 * std::uintmax_t(littleEndian32(b, 80))) {
        return ModelFormat::Stl;
    }
    if (word == "solid") return ModelFormat::Stl;
    // 3DS: the main chunk (0x4D4D) whose length is the file's.
    if (b.size() >= 6 && startsWith(b, "MM") && littleEndian32(b, 2) == head.size) {
        return ModelFormat::ThreeDs;
    }
    return std::nullopt;
}

// Every format flypath reads: its name in messages, the extension flypath gives such a file,
// and another extension it goes by.
struct FormatEntry {
    ModelFormat format;
    const char* name;
    const char* extension;
    const char* alias;  // or nullptr
};
constexpr FormatEntry kFormats[] = {
    {ModelFormat::Gltf, "glTF", ".gltf", ".glb"},
    {ModelFormat::Obj, "OBJ", ".obj", nullptr},
    {ModelFormat::Ply, "PLY", ".ply", nullptr},
    {ModelFormat::Stl, "STL", ".stl", nullptr},
    {ModelFormat::Fbx, "FBX", ".fbx", nullptr},
    {ModelFormat::Collada, "COLLADA", ".dae", nullptr},
    {ModelFormat::ThreeDs, "3DS", ".3ds", nullptr},
    {ModelFormat::Off, "OFF", ".off", nullptr},
    {ModelFormat::Xyz, "XYZ", ".xyz", nullptr},
    {ModelFormat::Pts, "PTS", ".pts", nullptr},
    {ModelFormat::Las, "LAS", ".las", ".laz"},
};

const FormatEntry* entryOf(ModelFormat format) {
    for (const FormatEntry& entry : kFormats) {
        if (entry.format == format) return &entry;
    }
    return nullptr;
}

std::optional<ModelFormat> byExtension(const std::string& extension) {
    for (const FormatEntry& entry : kFormats) {
        if (extension == entry.extension || (entry.alias && extension == entry.alias))
            return entry.format;
    }
    return std::nullopt;
}

constexpr const char* kReadable =
    "glTF 2.0 (.gltf, .glb), OBJ, PLY, STL, FBX, COLLADA (.dae), 3DS and OFF, and point clouds "
    "as PLY, OBJ, XYZ, PTS and LAS";

}  // namespace

std::optional<ModelFormat> modelFormatOf(const fs::path& file) {
    if (auto format = byContent(headOf(file))) return format;
    return byExtension(lowerExtension(file));
}

UpAxis naturalUpAxis(const fs::path& file) {
    return modelFormatOf(file) == ModelFormat::Las ? UpAxis::Z : UpAxis::Y;
}

const char* formatName(ModelFormat format) {
    const FormatEntry* entry = entryOf(format);
    return entry ? entry->name : "model";
}

const char* formatExtension(ModelFormat format) {
    const FormatEntry* entry = entryOf(format);
    return entry ? entry->extension : "";
}

std::string unreadableFormatReason(const fs::path& file) {
    const std::string extension = lowerExtension(file);
    const Head head = headOf(file);
    const std::string glb = (file.parent_path() / file.stem()).string() + ".glb";
    const std::string assimpExport = "`assimp export " + file.string() + " " + glb + "`";
    auto is = [&](std::initializer_list<const char*> names) {
        return std::any_of(names.begin(), names.end(),
                           [&](const char* name) { return extension == name; });
    };
    if (startsWith(head.bytes, "BLENDER") || is({".blend"})) {
        return "is a Blender file, which flypath does not read: open it in Blender and export "
               "glTF 2.0 (File > Export > glTF 2.0, format .glb)";
    }
    if (is({".zae"})) return "is a zipped COLLADA file: unzip it and load the .dae inside";
    if (is({".ifc"})) {
        return "is an IFC (BIM) file, which flypath does not read: convert it with "
               "IfcOpenShell's `IfcConvert " +
               file.string() + " " + glb + "`";
    }
    if (is({".usd", ".usda", ".usdc", ".usdz"})) {
        return "is a USD file, which flypath does not read: import it in Blender (File > Import "
               "> Universal Scene Description) and export glTF 2.0 (.glb)";
    }
    if (is({".e57", ".ptx", ".pcd"})) {
        return "is a point cloud in a format flypath does not read (it reads point clouds as "
               "PLY, OBJ, XYZ, PTS and LAS): convert it, e.g. with `pdal translate " +
               file.string() + " " + (file.parent_path() / file.stem()).string() +
               ".las` or CloudCompare's Save As PLY";
    }
    if (is({".step", ".stp", ".iges", ".igs", ".sldprt", ".f3d", ".skp", ".max", ".c4d", ".ma",
            ".mb"})) {
        return "is a file of a CAD or modelling program, which flypath does not read: export "
               "glTF 2.0, FBX, OBJ or STL from that program";
    }
    if (is({".3mf", ".x3d", ".x",   ".ase",     ".lwo", ".lws",  ".ac",  ".ms3d",
            ".b3d", ".md2", ".md3", ".md5mesh", ".mdl", ".ogex", ".irr", ".irrmesh",
            ".cob", ".smd", ".nff", ".dxf",     ".amf", ".3d",   ".q3o", ".xgl",
            ".zgl", ".hmp", ".ter", ".raw",     ".ndo"})) {
        return "is a format flypath does not read (it reads " + std::string(kReadable) +
               "): convert it to glTF with " + assimpExport + " (Debian's assimp-utils)";
    }
    return "is not a model format flypath reads (" + std::string(kReadable) +
           "): convert it to glTF, e.g. with Blender's glTF 2.0 export or " + assimpExport;
}

}  // namespace flypath
