#include "flypath/assets/model_loader.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>

#include "assimp_loader.h"

namespace flypath {

namespace fs = std::filesystem;

std::optional<ModelFormat> modelFormatOf(const fs::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    // The content decides for glTF: "glTF" starts a .glb, "{" (after white space) a .gltf.
    std::ifstream in(file, std::ios::binary);
    char start[64] = {};
    in.read(start, sizeof start);
    const std::streamsize read = in ? std::streamsize(sizeof start) : in.gcount();
    if (read >= 4 && std::string(start, 4) == "glTF") return ModelFormat::Gltf;
    for (std::streamsize i = 0; i < read; ++i) {
        const char c = start[i];
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
        if (c == '{') return ModelFormat::Gltf;
        break;
    }
    if (extension == ".gltf" || extension == ".glb") return ModelFormat::Gltf;
    if (extension == ".obj") return ModelFormat::Obj;
    if (extension == ".ply") return ModelFormat::Ply;
    return std::nullopt;
}

Expected<Model> loadModel(const fs::path& file, const ModelLoadOptions& options,
                          const glm::mat4& placement) {
    std::error_code error;
    if (!fs::exists(file, error)) return Error::badInput(file.string() + ": file not found");
    const std::optional<ModelFormat> format = modelFormatOf(file);
    if (!format) {
        return Error::badInput(file.string() +
                               ": is neither glTF (.gltf, .glb) nor an .obj or .ply file");
    }
    if (*format == ModelFormat::Gltf) return loadGltf(file, options, placement);
    return loadAssimpModel(file, *format, options, placement);
}

}  // namespace flypath
