#include "server/ExclusiveFileLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace liqdem::service {

ExclusiveFileLock::ExclusiveFileLock(const std::filesystem::path& file, const std::string& what) {
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open lock file " + file.string() + ": " + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error(
        error == EWOULDBLOCK
            ? what + " is in use by another liqdemd (lock " + file.string() + ")"
            : "cannot lock " + file.string() + ": " + std::strerror(error));
  }
}

ExclusiveFileLock::~ExclusiveFileLock() { ::close(fd_); }

}  // namespace liqdem::service
