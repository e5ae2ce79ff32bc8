#include "flypath/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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
    // POSIX calls rather than a stream: a full disk must be reported with its reason, and
    // close() is where some file systems report it.
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        return Error::runtime(target.string() + ": cannot write: " + std::strerror(errno));
    }
    std::size_t written = 0;
    int failure = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            failure = n < 0 ? errno : ENOSPC;
            break;
        }
        written += std::size_t(n);
    }
    if (::close(fd) != 0 && failure == 0) failure = errno;
    if (failure != 0) {
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        return Error::runtime(target.string() + ": cannot write: " + std::strerror(failure));
    }
    return commitTemporary(temporary, target);
}

}  // namespace flypath
