#include "file_sandbox.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

#include "flypath/core/large_array.h"

namespace flypath::files {

namespace fs = std::filesystem;

std::optional<std::string> readWholeFile(const fs::path& file, std::uint64_t maxBytes,
                                         std::vector<unsigned char>& bytes) {
    std::error_code error;
    const fs::file_status status = fs::status(file, error);
    if (error || !fs::exists(status)) return "file not found";
    if (fs::is_directory(status)) return "is a directory, not a file";
    if (!fs::is_regular_file(status)) return "is not a regular file";
    const std::uintmax_t size = fs::file_size(file, error);
    if (error) return "cannot read its size (" + error.message() + ")";
    if (size > maxBytes) {
        return "is " + std::to_string(size) + " bytes, larger than the limit maxFileBytes (" +
               std::to_string(maxBytes) + ")";
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) return "cannot be opened";
    allocateLarge(bytes, static_cast<std::size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) {
        return "cannot be read";
    }
    return std::nullopt;
}

bool isInsideFolder(const fs::path& folder, const fs::path& candidate) {
    auto folderPart = folder.begin();
    auto candidatePart = candidate.begin();
    for (; folderPart != folder.end(); ++folderPart, ++candidatePart) {
        if (folderPart->empty()) continue;  // a trailing separator
        if (candidatePart == candidate.end() || *folderPart != *candidatePart) return false;
    }
    return true;
}

Sandbox::Sandbox(const fs::path& folder, bool allowExternalFiles)
    : allowExternalFiles_(allowExternalFiles) {
    std::error_code error;
    folder_ = fs::weakly_canonical(fs::absolute(folder, error), error);
    if (error) folder_ = folder;
}

fs::path Sandbox::resolve(const std::string& reference) const {
    const fs::path relative(reference);
    std::error_code error;
    const fs::path resolved =
        fs::weakly_canonical(relative.is_absolute() ? relative : folder_ / relative, error);
    return error ? folder_ / relative : resolved;
}

std::optional<std::string> Sandbox::refusal(const std::string& reference) const {
    if (reference.empty()) return "is empty";
    const std::size_t scheme = reference.find("://");
    if (scheme != std::string::npos && scheme > 0 &&
        std::all_of(
            reference.begin(), reference.begin() + std::ptrdiff_t(scheme),
            [](unsigned char c) { return std::isalnum(c) || c == '+' || c == '-' || c == '.'; })) {
        return "is a remote URI (remote URIs are not fetched: download the file into the model's "
               "folder and name it there)";
    }
    const fs::path relative(reference);
    if (relative.is_absolute() && !allowExternalFiles_) {
        return "is an absolute path (external files are not allowed without "
               "--allow-external-files)";
    }
    std::error_code error;
    const fs::path target = relative.is_absolute() ? relative : folder_ / relative;
    const fs::path resolved = fs::weakly_canonical(target, error);
    if (error) return "cannot be resolved (" + error.message() + ")";
    if (!allowExternalFiles_ && !isInsideFolder(folder_, resolved)) {
        return "leaves the model's folder (external files are not allowed without "
               "--allow-external-files)";
    }
    const fs::file_status status = fs::status(resolved, error);
    if (error || !fs::exists(status)) return "was not found";
    if (!fs::is_regular_file(status)) return "is not a regular file";
    return std::nullopt;
}

}  // namespace flypath::files
