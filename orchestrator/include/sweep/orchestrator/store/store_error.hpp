#pragma once
// The database's faults, in a header of their own so that the SQLite wrapper and the path
// checks need not include the whole store.

#include <stdexcept>

namespace sweep::orchestrator {

/// The database cannot be opened, created, read or written; what() names the file.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A stored blob (a final state) whose checksum or format does not hold: not a store
/// fault (the database works), but the state cannot be used.
class DamagedBlobError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sweep::orchestrator
