#include "sweep/orchestrator/store/provenance.hpp"

#include <unistd.h>

#include <climits>
#include <fstream>
#include <sstream>

#include "sweep/engine/kernel_variant.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep_build_flags.hpp"   // generated at configure time (orchestrator/CMakeLists.txt)
#include "sweep_git_revision.hpp"  // generated at build time (cmake/git_revision.cmake)

namespace sweep::orchestrator {
namespace {

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : "unknown";
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const std::size_t start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? "unknown" : line.substr(start);
  }
  return "unknown";
}

Provenance measure() {
  Provenance p;
  p.sweep_version = std::string("sweep ") + SWEEP_VERSION + " (" + engine_version() + ")";
  p.git_revision = SWEEP_GIT_REVISION;
  p.git_dirty = SWEEP_GIT_DIRTY;
  p.compiler = SWEEP_COMPILER;
  p.flags = SWEEP_COMPILE_FLAGS;
  p.kernel = engine::kernel_variant();
  p.host = host_name();
  p.cpu = cpu_model();
  return p;
}

}  // namespace

const Provenance& this_provenance() {
  static const Provenance provenance = measure();
  return provenance;
}

std::string provenance_text(const Provenance& p) {
  std::ostringstream out;
  out << p.sweep_version << "\n"
      << "git revision: " << p.git_revision
      << (p.git_dirty == 1   ? " (dirty: tracked files differed from it)"
          : p.git_dirty == 0 ? ""
                             : " (clean or dirty: unknown)")
      << "\n"
      << "compiler: " << p.compiler << "\n"
      << "flags: " << p.flags << "\n"
      << "crowd kernel: " << p.kernel << "\n"
      << "host: " << p.host << "\n"
      << "cpu: " << p.cpu << "\n";
  return out.str();
}

}  // namespace sweep::orchestrator
