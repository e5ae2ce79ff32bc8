#include "flypath/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace flypath {

namespace {

constexpr const char* kTemporaryMark = ".tmp-";

std::string sanitizedHostName() {
    std::array<char, 256> name{};
    if (::gethostname(name.data(), name.size() - 1) != 0) name[0] = '\0';
    std::string host = name.data();
    if (host.empty()) host = "host";
    for (char& c : host) {
        const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                          (c >= '0' && c <= '9') || c == '.' || c == '_';
        if (!keep) c = '_';
    }
    return host;
}

// The PID namespace's inode: processes in different namespaces may share ids.
std::string pidNamespace() {
    struct stat info {};
    if (::stat("/proc/self/ns/pid", &info) != 0) return "0";
    return std::to_string(static_cast<unsigned long long>(info.st_ino));
}

Status writeTemporary(const std::filesystem::path& target, const std::filesystem::path& temporary,
                      const std::string& bytes) {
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
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        return Error::runtime(target.string() + ": cannot write: " + std::strerror(failure));
    }
    return Status::success();
}

}  // namespace

const std::string& temporaryHostTag() {
    static const std::string tag = sanitizedHostName() + "_" + pidNamespace();
    return tag;
}

std::filesystem::path temporarySibling(const std::filesystem::path& target) {
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    std::string name = ".";
    name += target.filename().string();
    name += kTemporaryMark;
    name += temporaryHostTag();
    name += "-";
    name += std::to_string(::getpid());
    name += target.extension().string();
    return folder / name;
}

std::optional<TemporaryOwner> temporaryOwner(const std::string& fileName) {
    if (fileName.empty() || fileName[0] != '.') return std::nullopt;
    const std::size_t mark = fileName.rfind(kTemporaryMark);
    if (mark == std::string::npos) return std::nullopt;
    // HOST-PID then the target's extension (if any): ".frame_00001.png.tmp-vm_4026-77.png".
    std::string rest = fileName.substr(mark + std::strlen(kTemporaryMark));
    const std::size_t dash = rest.rfind('-');
    if (dash == std::string::npos || dash == 0) return std::nullopt;
    TemporaryOwner owner;
    owner.host = rest.substr(0, dash);
    const std::string tail = rest.substr(dash + 1);
    std::size_t digits = 0;
    while (digits < tail.size() && tail[digits] >= '0' && tail[digits] <= '9') ++digits;
    if (digits == 0 || digits > 9) return std::nullopt;
    const std::string extension = tail.substr(digits);
    if (!extension.empty() && extension[0] != '.') return std::nullopt;
    owner.pid = std::stol(tail.substr(0, digits));
    if (owner.pid <= 0) return std::nullopt;
    return owner;
}

bool temporaryOwnerIsDead(const TemporaryOwner& owner) {
    if (owner.host != temporaryHostTag()) return false;
    if (owner.pid == long(::getpid())) return false;
    return ::kill(pid_t(owner.pid), 0) != 0 && errno == ESRCH;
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
    std::error_code renameError;
    std::filesystem::rename(temporary, target, renameError);
    if (renameError) {
        std::error_code ignored;  // the removal must not replace the reason of the failure
        std::filesystem::remove(temporary, ignored);
        return Error::runtime(target.string() + ": cannot write: " + renameError.message());
    }
    return Status::success();
}

Status writeFileAtomically(const std::filesystem::path& target, const std::string& bytes) {
    if (Status status = checkWritableFolder(target); !status) return status;
    const std::filesystem::path temporary = temporarySibling(target);
    if (Status status = writeTemporary(target, temporary, bytes); !status) return status;
    return commitTemporary(temporary, target);
}

Expected<bool> createFileAtomically(const std::filesystem::path& target, const std::string& bytes) {
    if (Status status = checkWritableFolder(target); !status) return status.error();
    const std::filesystem::path temporary = temporarySibling(target);
    if (Status status = writeTemporary(target, temporary, bytes); !status) return status.error();
    const int linked = ::link(temporary.c_str(), target.c_str());
    const int linkError = errno;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    if (linked == 0) return true;
    if (linkError == EEXIST) return false;
    return Error::runtime(target.string() + ": cannot write: " + std::strerror(linkError));
}

}  // namespace flypath
