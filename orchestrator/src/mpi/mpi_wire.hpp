#pragma once
// The messages between rank 0 (MpiDispatcher) and the worker ranks (mpi_worker.cpp): a tag
// says what a message is, its body is CBOR (nlohmann::json's binary form: doubles travel as
// IEEE 754 doubles, blobs as bytes, so nothing is rounded on the way).
//
//   rank 0 -> worker: task (a run to execute), stop (checkpoint it and return), threads (a
//                     new thread count), exit (no more work: finalize)
//   worker -> rank 0: checkpoint (store it), progress (fraction, simulated time), outcome
//                     (done with the finished run's checkpoint, failed, or interrupted),
//                     signalled (this rank got SIGINT/SIGTERM: stop the study)
//
// Every call here is made from the thread that initialised MPI (MPI_THREAD_FUNNELED).

#include <nlohmann/json.hpp>
#include <optional>

#include "sweep/orchestrator/graph/run_graph.hpp"

namespace sweep::orchestrator::mpi_wire {

enum class Tag : int {
  task = 1,
  stop = 2,
  threads = 3,
  exit = 4,
  checkpoint = 11,
  progress = 12,
  outcome = 13,
  signalled = 14,
};

struct Message {
  int source = -1;
  Tag tag = Tag::exit;
  nlohmann::json body;
};

void send(int rank, Tag tag, const nlohmann::json& body);
/// A message waiting from `source` (MPI_ANY_SOURCE: any rank), received; nullopt if none.
std::optional<Message> poll(int source);

/// nlohmann's binary value from bytes and back.
nlohmann::json bytes(const std::vector<std::uint8_t>& data);
std::vector<std::uint8_t> bytes_of(const nlohmann::json& value);

/// Every field of an impulse (impulse_json, which makes identities, leaves some out).
nlohmann::json impulse_message(const engine::ImpulseSpec& spec);
engine::ImpulseSpec impulse_from_message(const nlohmann::json& message);

}  // namespace sweep::orchestrator::mpi_wire
