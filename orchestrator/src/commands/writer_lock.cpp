#include "writer_lock.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store_error.hpp"

namespace sweep::orchestrator {
namespace {

struct flock whole_file_lock(short type) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  return lock;
}

}  // namespace

WriterLock::WriterLock(const std::string& db_path)
    : path_(resolved_database_path(db_path) + ".lock") {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw StoreError(path_ + ": cannot create the lock file: " + std::strerror(errno));
  struct flock lock = whole_file_lock(F_WRLCK);
  if (::fcntl(fd_, F_OFD_SETLK, &lock) != 0) {
    ::close(fd_);
    throw StoreError(db_path +
                     ": another `sweep run` is writing to this database; wait for "
                     "it, or use another --db");
  }
}

WriterLock::~WriterLock() {
  ::close(fd_);
}

bool writer_active(const std::string& db_path) {
  const int fd = ::open((resolved_database_path(db_path) + ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock lock = whole_file_lock(F_WRLCK);
  const bool held = ::fcntl(fd, F_OFD_GETLK, &lock) == 0 && lock.l_type != F_UNLCK;
  ::close(fd);
  return held;
}

}  // namespace sweep::orchestrator
