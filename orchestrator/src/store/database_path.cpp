#include "sweep/orchestrator/store/database_path.hpp"

#include <sys/stat.h>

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
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
    throw StoreError(path + ": " + option + " names " +
                     (S_ISDIR(info.st_mode) ? "a folder" : "a device or other special file") +
                     ", not a database file" + plain);
}

std::string resolved_database_path(const std::string& path) {
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
  return error ? std::filesystem::absolute(path).lexically_normal().string() : resolved.string();
}

}  // namespace sweep::orchestrator
