#pragma once
// State files (CSV, for people) and checkpoints (binary, for machines).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Malformed input file; what() names the file and the line.
class StateFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// CSV with header `kind,x,y,vx,vy`, one row per particle, kind `agent` or `wall`, SI units.
/// Walls are included: a state file fully defines the geometry.
/// The state as the CSV that write_state_csv writes and read_state_csv reads (17 digits).
std::string state_csv(const ParticleState& state);
void write_state_csv(const std::string& path, const ParticleState& state);
/// Reads a state file; agents keep their file order, walls follow.
ParticleState read_state_csv(const std::string& path);

/// Little-endian binary stream for checkpoints.
class BinaryWriter {
 public:
  void u32(std::uint32_t x);
  void u64(std::uint64_t x);
  void i64(std::int64_t x);
  void f64(double x);
  void str(const std::string& s);
  void f64s(const std::vector<double>& xs);
  void vec2s(const std::vector<Vec2>& xs);
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class BinaryReader {
 public:
  explicit BinaryReader(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  std::uint32_t u32();
  std::uint64_t u64();
  std::int64_t i64();
  double f64();
  std::string str();
  std::vector<double> f64s();
  std::vector<Vec2> vec2s();
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  void take(void* out, std::size_t n);
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
};

/// Versioned checkpoint of a particle state: magic "SWEEPCKP", format version, particles
/// (r, v, a, the binning positions and, from version 2 on, the held crowd velocity), step,
/// time. Round trip is bitwise. It holds no random-number state because none exists during
/// a run: the dynamics are deterministic, and the seed that drew the initial state is part
/// of the run's configuration. Version 1 (no crowd velocity) is still read.
constexpr std::uint32_t kCheckpointVersion = 2;
/// The oldest checkpoint format this build reads: a run's identity names it, since a stored
/// state of any format from it on still works as a parent.
constexpr std::uint32_t kOldestCheckpointVersion = 1;
void write_particles(BinaryWriter& out, const ParticleState& state);
/// `with_crowd_velocity`: false for particle blocks written before the crowd velocity was
/// (checkpoint version 1, run and slurry checkpoint version 1).
ParticleState read_particles(BinaryReader& in, bool with_crowd_velocity = true);
std::vector<std::uint8_t> encode_checkpoint(const ParticleState& state);
ParticleState decode_checkpoint(const std::vector<std::uint8_t>& bytes);

/// Writes bytes to `path` atomically (temporary file, fsync, rename).
void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes);
std::vector<std::uint8_t> read_file_bytes(const std::string& path);

}  // namespace sweep::engine
