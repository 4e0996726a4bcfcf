#pragma once
// Checks on what the engine reads: input files (a regular file of a bounded size), state
// files that an arena run can start from, and the checksum seal of stored blobs.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Largest state file read (1e6 particles take about 90 MB).
inline constexpr std::size_t kMaxStateFileBytes = std::size_t{1} << 30;

/// The bytes of an input file: a regular file (not a folder or a device) of at most
/// `max_bytes`; StateFileError naming the file otherwise.
std::vector<std::uint8_t> read_input_file(const std::string& path, std::size_t max_bytes);

/// read_state_csv, and each particle's line number in the file (for messages).
ParticleState read_state_csv(const std::string& path, std::vector<int>& file_lines);

/// Refuses (StateFileError naming the rows) a state that no arena run can start from: fewer
/// than 3 wall rows, walls that do not form one ring about the origin (within d), an agent
/// outside the ring, two particles at the same position; and one whose walls contradict the
/// model's diameter d: two neighbouring wall particles more than d apart (an agent passes
/// between them: the engine's wall_spacing is in (0, d]), an agent's centre nearer than d/2
/// to the ring (half of it inside the wall).
void check_arena_state(const ParticleState& state, const std::vector<int>& file_lines, double d,
                       const std::string& path);

/// A stored blob (a checkpoint, a final state) with its checksum in front: "SWEEPSUM", the
/// payload's length and its 64-bit FNV-1a hash, then the payload unchanged. What the store
/// writes; the payload's own format and version are untouched, and decode_checkpoint reads
/// sealed and unsealed bytes alike.
std::vector<std::uint8_t> seal_blob(const std::vector<std::uint8_t>& payload);
/// Whether `blob` starts with a seal.
bool is_sealed(const std::vector<std::uint8_t>& blob);
/// The payload of a sealed blob, after checking its length and checksum (StateFileError
/// "stored blob is damaged" on a mismatch); a blob without a seal (written before seals)
/// is returned as it is.
std::vector<std::uint8_t> unseal_blob(const std::vector<std::uint8_t>& blob);

}  // namespace sweep::engine
