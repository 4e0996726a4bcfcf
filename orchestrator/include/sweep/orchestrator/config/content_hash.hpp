#pragma once
// Stable content hash for run identity: the same bytes give the same id on every machine,
// compiler and run (std::hash promises none of that).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace sweep::orchestrator {

/// 64-bit FNV-1a of `bytes`.
std::uint64_t fnv1a_64(std::string_view bytes);

/// 16 lowercase hex digits of fnv1a_64 over the compact dump of `value` (object keys are
/// sorted by nlohmann::json, so equal values give equal digests).
std::string content_hash(const nlohmann::json& value);

}  // namespace sweep::orchestrator
