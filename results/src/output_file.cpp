#include "sweep/results/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace sweep::results {
namespace {

enum class Target { create, replace, write_through };

std::string reason() {
  return std::strerror(errno);
}

// The descriptor a path names that is this process's own stream (/dev/stdout, /dev/fd/3),
// or -1: such a path is written to through its descriptor, at its offset, whatever it is.
int stream_descriptor(const std::string& path) {
  if (path == "/dev/stdout") return STDOUT_FILENO;
  if (path == "/dev/stderr") return STDERR_FILENO;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::string p(prefix);
    if (path.size() > p.size() && path.size() < p.size() + 6 && path.compare(0, p.size(), p) == 0 &&
        path.find_first_not_of("0123456789", p.size()) == std::string::npos)
      return std::stoi(path.substr(p.size()));
  }
  return -1;
}

bool stream_alias(const std::string& path) {
  return stream_descriptor(path) >= 0;
}

Target classify(const std::string& path, const OutputFileRules& rules, const std::string& option) {
  const std::string name = option + " " + path;
  if (path.empty()) throw OutputFileError(option + " is empty");
  struct stat target {};
  if (::stat(path.c_str(), &target) != 0) {
    if (errno != ENOENT) throw OutputFileError(name + ": " + reason());
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0)
      throw OutputFileError(name + ": a symlink to a file that does not exist");
    return Target::create;
  }
  for (const std::string& file : rules.protected_files) {
    struct stat kept {};
    if (::stat(file.c_str(), &kept) == 0 && kept.st_dev == target.st_dev &&
        kept.st_ino == target.st_ino)
      throw OutputFileError(name + ": is " + file +
                            ", a file of the database being read; write elsewhere");
  }
  if (S_ISDIR(target.st_mode)) throw OutputFileError(name + ": is a folder");
  if (S_ISFIFO(target.st_mode)) return Target::write_through;
  if (stream_alias(path) && (S_ISCHR(target.st_mode) || S_ISREG(target.st_mode)))
    return Target::write_through;
  if (S_ISCHR(target.st_mode) || S_ISBLK(target.st_mode))
    throw OutputFileError(name +
                          ": is a device, not a file (a FIFO or /dev/stdout is "
                          "written to; a device is refused)");
  if (!S_ISREG(target.st_mode))
    throw OutputFileError(name + ": is not a regular file, a FIFO or /dev/stdout");
  if (!rules.force) throw OutputFileError(name + ": exists; --force replaces it");
  return Target::replace;
}

void write_all(int fd, const std::string& text, const std::string& name) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw OutputFileError(name + ": write failed: " + reason());
    done += static_cast<std::size_t>(n);
  }
}

void write_through(const std::string& path, const std::string& text, const std::string& name) {
  if (const int own = stream_descriptor(path); own >= 0) {
    std::cout.flush();  // what this process wrote there before comes first
    write_all(own, text, name);
    return;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw OutputFileError(name + ": cannot open for writing: " + reason());
  try {
    write_all(fd, text, name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputFileError(name + ": write failed: " + reason());
}

// A temporary beside the file (the file a symlink names), then a rename over it.
void write_by_rename(const std::string& path, const std::string& text, const std::string& name) {
  std::error_code error;
  const std::filesystem::path target = std::filesystem::is_symlink(path, error)
                                           ? std::filesystem::canonical(path)
                                           : std::filesystem::path(path);
  const std::string temporary = target.string() + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputFileError(name + ": cannot write: " + reason());
  try {
    write_all(fd, text, name);
    if (::fsync(fd) != 0 && errno != EINVAL)
      throw OutputFileError(name + ": write failed: " + reason());
  } catch (...) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const std::string why = reason();
    ::unlink(temporary.c_str());
    throw OutputFileError(name + ": write failed: " + why);
  }
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const std::string why = reason();
    ::unlink(temporary.c_str());
    throw OutputFileError(name + ": cannot move the written file into place: " + why);
  }
}

}  // namespace

std::vector<std::string> database_files(const std::string& db_path) {
  return {db_path, db_path + "-wal", db_path + "-shm", db_path + "-journal", db_path + ".lock"};
}

void check_output_file(const std::string& path, const OutputFileRules& rules,
                       const std::string& option) {
  classify(path, rules, option);
}

void write_output_file(const std::string& path, const std::string& text,
                       const OutputFileRules& rules, const std::string& option) {
  const std::string name = option + " " + path;
  if (classify(path, rules, option) == Target::write_through)
    write_through(path, text, name);
  else
    write_by_rename(path, text, name);
}

}  // namespace sweep::results
