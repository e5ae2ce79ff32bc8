#pragma once
// The files a model refers to (glTF buffers and images, OBJ material libraries and textures):
// read whole under the size limit, and kept inside the model's folder unless external files
// are allowed (docs/own_model.md "Files outside the model's folder"). Private to the assets module.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace flypath::files {

// Reads a regular file of at most `maxBytes`; the reason it cannot otherwise ("file not found",
// "is N bytes, larger than the limit maxFileBytes (M)", ...).
std::optional<std::string> readWholeFile(const std::filesystem::path& file, std::uint64_t maxBytes,
                                         std::vector<unsigned char>& bytes);

// Whether `candidate` (canonical) is `folder` (canonical) or lies below it.
bool isInsideFolder(const std::filesystem::path& folder, const std::filesystem::path& candidate);

class Sandbox {
public:
    // `folder` is made canonical; relative references resolve against it.
    Sandbox(const std::filesystem::path& folder, bool allowExternalFiles);

    const std::filesystem::path& folder() const { return folder_; }
    bool allowExternalFiles() const { return allowExternalFiles_; }

    // The file a reference (relative to the folder, or absolute) names, symlinks resolved.
    std::filesystem::path resolve(const std::string& reference) const;

    // Why a reference may not be opened, or nothing when it may. Refusals that the sandbox
    // makes (not missing files) contain "not allowed".
    std::optional<std::string> refusal(const std::string& reference) const;

private:
    std::filesystem::path folder_;
    bool allowExternalFiles_ = false;
};

}  // namespace flypath::files
