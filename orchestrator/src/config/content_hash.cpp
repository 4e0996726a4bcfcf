#include "sweep/orchestrator/config/content_hash.hpp"

#include <cstdio>

namespace sweep::orchestrator {

std::uint64_t fnv1a_64(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char byte : bytes) {
    hash ^= byte;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string content_hash(const nlohmann::json& value) {
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx",
                static_cast<unsigned long long>(fnv1a_64(value.dump())));
  return digits;
}

}  // namespace sweep::orchestrator
