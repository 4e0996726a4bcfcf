#include "writer_lock.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>

#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store_error.hpp"

namespace sweep::orchestrator {
namespace {

// One byte far past the ones SQLite locks (its lock bytes start at 1 GiB, PENDING_BYTE), so
// that this open-file-description lock never meets SQLite's own POSIX locks on the file.
constexpr off_t kWriterByte = off_t{1} << 40;

struct flock writer_byte_lock(short type) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = kWriterByte;
  lock.l_len = 1;
  return lock;
}

}  // namespace

WriterLock::WriterLock(const std::string& db_path) : path_(db_path) {
  // The database file itself (made empty if new: SQLite reads an empty file as an empty
  // database), so that every path to it, hard links included, meets one lock.
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOCTTY, 0644);
  if (fd_ < 0) throw StoreError(path_ + ": cannot open the database: " + std::strerror(errno));
  struct flock lock = writer_byte_lock(F_WRLCK);
  if (::fcntl(fd_, F_OFD_SETLK, &lock) != 0) {
    const int error = errno;
    ::close(fd_);
    if (error != EAGAIN && error != EACCES)
      throw StoreError(db_path + ": cannot lock the database: " + std::strerror(error));
    throw StoreError(db_path +
                     ": another `sweep run` is writing to this database; wait for "
                     "it, or use another --db");
  }
}

WriterLock::~WriterLock() {
  ::close(fd_);
}

bool writer_active(const std::string& db_path) {
  // The descriptor stays open for the process's life: closing a descriptor of the database
  // file would drop every POSIX lock SQLite holds on it in this process (a reader's shared
  // lock, or another connection's in `sweep serve`).
  static std::mutex mutex;
  static std::map<std::string, int> descriptors;
  std::lock_guard guard(mutex);
  auto it = descriptors.find(db_path);
  if (it == descriptors.end()) {
    const int fd = ::open(db_path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) return false;
    it = descriptors.emplace(db_path, fd).first;
  }
  struct flock lock = writer_byte_lock(F_WRLCK);
  return ::fcntl(it->second, F_OFD_GETLK, &lock) == 0 && lock.l_type != F_UNLCK;
}

}  // namespace sweep::orchestrator
