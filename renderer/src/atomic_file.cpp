#include "flypath/renderer/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace flypath {

std::filesystem::path temporarySibling(const std::filesystem::path& target) {
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    std::string name = ".";
    name += target.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    name += target.extension().string();
    return folder / name;
}

Status checkWritableFolder(const std::filesystem::path& target) {
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) {
        return Error::badInput(target.string() + ": cannot write: folder " + folder.string() +
                               " does not exist");
    }
    if (::access(folder.c_str(), W_OK) != 0) {
        return Error::badInput(target.string() + ": cannot write: folder " + folder.string() +
                               " is not writable (" + std::strerror(errno) + ")");
    }
    return Status::success();
}

Status commitTemporary(const std::filesystem::path& temporary,
                       const std::filesystem::path& target) {
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return Error::runtime(target.string() + ": cannot write: " + ec.message());
    }
    return Status::success();
}

Status writeFileAtomically(const std::filesystem::path& target, const std::string& bytes) {
    if (Status status = checkWritableFolder(target); !status) return status;
    const std::filesystem::path temporary = temporarySibling(target);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(temporary, ec);
            return Error::runtime(target.string() + ": cannot write (disk full?)");
        }
    }
    return commitTemporary(temporary, target);
}

}  // namespace flypath
