#include "sweep/orchestrator/store/database_path.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "sweep/orchestrator/store/store_error.hpp"

namespace sweep::orchestrator {

void check_database_path(const std::string& path, const std::string& option) {
  const std::string plain =
      " (give the path of a file, e.g. " + option + " " + kDefaultDatabasePath + ")";
  if (path.empty())
    throw StoreError(option +
                     " is empty (an unset shell variable?); SQLite would use a temporary "
                     "database and lose every result" +
                     plain);
  if (path == ":memory:" || path.rfind("file:", 0) == 0)
    throw StoreError(option + " '" + path +
                     "' is an SQLite in-memory name or URI, not a file; results written "
                     "there would be lost or land elsewhere" +
                     plain);
  if (path.find_first_not_of(" \t\n\r\v\f") == std::string::npos)
    throw StoreError(option + " '" + path + "' is only spaces (a quoting slip?)" + plain);
  if (std::isspace(static_cast<unsigned char>(path.front())) ||
      std::isspace(static_cast<unsigned char>(path.back())))
    throw StoreError(option + " '" + path +
                     "' starts or ends with a space or a line break (a quoting slip?); "
                     "the database would be a file of that odd name" +
                     plain);
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
    throw StoreError(path + ": " + option + " names " +
                     (S_ISDIR(info.st_mode) ? "a folder" : "a device or other special file") +
                     ", not a database file" + plain);
}

void check_single_name(const std::string& path, bool writing) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode) || info.st_nlink <= 1) return;
  if (!writing) {
    // Bytes 18 and 19 of the header are 2 in WAL mode, 1 in rollback-journal mode.
    unsigned char header[20] = {};
    std::FILE* file = std::fopen(path.c_str(), "rb");
    const bool wal =
        file && std::fread(header, 1, sizeof header, file) == sizeof header && header[18] == 2;
    if (file) std::fclose(file);
    if (!wal) return;
  }
  throw StoreError(path + ": the database file has " + std::to_string(info.st_nlink) +
                   " names (hard links); SQLite keeps its WAL beside the name, so writing, or "
                   "reading it in WAL mode, through two names loses commits. Remove the other "
                   "links (find / -samefile " +
                   path + ") or use a copy");
}

std::string resolved_database_path(const std::string& path) {
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
  return error ? std::filesystem::absolute(path).lexically_normal().string() : resolved.string();
}

}  // namespace sweep::orchestrator
