#pragma once
// The shape every run of the engine has, crowd (RunProtocol) or slurry (SlurryRun): advance
// toward done a few samples at a time, say where it is, checkpoint; each kind resumes from
// its checkpoint with a static resume() of its own inputs and gives its own result().

#include <cstdint>
#include <vector>

#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Where a run is: rough fraction done (for an ETA) and simulated time [s].
struct RunPosition {
  double fraction = 0;
  double time = 0;
};

class ResumableRun {
 public:
  virtual ~ResumableRun() = default;
  /// Advances by up to `samples` sample intervals; true once the run is finished.
  virtual bool advance(int samples = 1) = 0;
  virtual bool finished() const = 0;
  virtual RunPosition position() const = 0;
  /// The particles now (frames of a trajectory are taken from it between advances).
  virtual ParticleState state() const = 0;
  /// The whole progress as a versioned blob: resume() continues bit-identically.
  virtual std::vector<std::uint8_t> checkpoint() const = 0;
  virtual void set_threads(int threads) = 0;
  /// Threads the simulation uses: the ones asked for, at most one per 1000 particles.
  virtual int threads() const = 0;

 protected:
  ResumableRun() = default;
  ResumableRun(const ResumableRun&) = default;
  ResumableRun& operator=(const ResumableRun&) = default;
};

}  // namespace sweep::engine
