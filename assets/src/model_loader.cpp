#include "flypath/assets/model_loader.h"

#include <string>

#include "assimp_loader.h"
#include "model_format.h"

namespace flypath {

namespace fs = std::filesystem;

Expected<Model> loadModel(const fs::path& file, const ModelLoadOptions& options,
                          const glm::mat4& placement) {
    std::error_code error;
    if (fs::is_directory(file, error)) {
        return Error::badInput(file.string() + ": is a directory, not a model file");
    }
    if (!fs::exists(file, error)) return Error::badInput(file.string() + ": file not found");
    const std::optional<ModelFormat> format = modelFormatOf(file);
    if (!format) return Error::badInput(file.string() + ": " + unreadableFormatReason(file));
    if (*format == ModelFormat::Gltf) return loadGltf(file, options, placement);
    return loadAssimpModel(file, *format, options, placement);
}

}  // namespace flypath
