#include "damage_warning.hpp"

#include <algorithm>
#include <ostream>

#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {

void warn_if_damaged(Store& store, const std::string& db_path, std::ostream& err) {
  std::string check = store.quick_check();
  if (check == "ok") return;
  std::replace(check.begin(), check.end(), '\n', ' ');
  err << "warning: " << db_path << " is damaged (quick_check: " << check.substr(0, 300)
      << "); what it reports may be wrong or incomplete; recover it with `sqlite3 " << db_path
      << " .recover | sqlite3 recovered.db`\n";
}

}  // namespace sweep::orchestrator
