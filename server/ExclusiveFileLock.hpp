#pragma once
// An advisory lock (flock) held while the object lives. The kernel drops it when the process
// dies, even by kill -9, so a restarted daemon never finds a stale lock.
#include <filesystem>
#include <string>

namespace liqdem::service {

class ExclusiveFileLock {
 public:
  // Throws std::runtime_error naming what is locked if another process holds the lock.
  ExclusiveFileLock(const std::filesystem::path& file, const std::string& what);
  ~ExclusiveFileLock();
  ExclusiveFileLock(const ExclusiveFileLock&) = delete;
  ExclusiveFileLock& operator=(const ExclusiveFileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace liqdem::service
