#pragma once
// One `sweep run` writes to a database at a time (WriterLock); the readers ask whether one
// is writing now (writer_active).

#include <string>

namespace sweep::orchestrator {

// One `sweep run` writes to a database at a time: an open-file-description lock on a byte of
// the database file itself (the kernel drops it when the process dies, even by kill -9). The
// lock belongs to the file, not to a name, so that a symlink, a `./` path, a hard link or a
// bind mount of the same database meets the same lock.
class WriterLock {
 public:
  /// Throws StoreError when another `sweep run` holds the lock or the file cannot be made.
  explicit WriterLock(const std::string& db_path);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// True while some `sweep run` holds the writer lock of `db_path` (tested, never taken).
bool writer_active(const std::string& db_path);

}  // namespace sweep::orchestrator
