#pragma once
// Files a command writes at a path the user names (`sweep export --out`, the files `sweep
// simulate --out` writes in its folder): what such a path may name, checked before the work
// and again when writing.
//
// - Nothing: the file is written to a temporary beside it and renamed into place.
// - A regular file: refused unless `force`; then replaced the same way. A symlink is
//   followed: the file it names is written, the link stays.
// - A FIFO, a socket, or /dev/stdout, /dev/stderr, /dev/fd/N: written to, never replaced.
// - A device or a folder: refused.
// - Any of `protected_files` (the database being read and its -wal, -shm, -journal and lock
//   files), by file identity (device and inode), so that a hard link, a bind mount or
//   another spelling of the same file is refused too, even with `force`.

#include <stdexcept>
#include <string>
#include <vector>

namespace sweep::results {

/// Why an output may not be, or could not be, written; the message names the option and path.
class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OutputFileRules {
  bool force = false;                        ///< an existing regular file may be replaced
  std::vector<std::string> protected_files;  ///< never written, by identity
};

/// The files that make up the SQLite database at `db_path` (the file, -wal, -shm, -journal
/// and the writer's lock file): what an output must never replace.
std::vector<std::string> database_files(const std::string& db_path);

/// Throws OutputFileError ("--out PATH: ...") when `path` may not be written under
/// `rules`. `option` names the option in messages ("--out").
void check_output_file(const std::string& path, const OutputFileRules& rules,
                       const std::string& option = "--out");

/// Checks `path` (as check_output_file) and writes `text` to it: through a temporary and a
/// rename where it is or will be a regular file, directly into a FIFO or stdout. Every write,
/// the fsync and the close are checked; throws OutputFileError with the reason.
void write_output_file(const std::string& path, const std::string& text,
                       const OutputFileRules& rules, const std::string& option = "--out");

}  // namespace sweep::results
