#pragma once
// One simulation: particles in cell-sorted structure-of-arrays form, the crowd force
// kernel and the modified velocity Verlet integrator.

#include <memory>
#include <stdexcept>

#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/errors.hpp"
#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Velocity Verlet with velocity-dependent forces (docs/model.md "Integration"):
///   v(t+dt/2) = v(t) + a(t) dt/2;   r(t+dt) = r(t) + v(t+dt/2) dt
///   a(t+dt)   = F(r(t+dt), v(t+dt/2)) / m       (forces see the half-step velocity)
///   v(t+dt)   = v(t+dt/2) + a(t+dt) dt/2
/// Results are bit-identical for any thread count: each agent's sums run in one fixed order.
class Simulation {
 public:
  /// Starts from `state`; if its accelerations are all zero they are computed from it.
  /// `skin` [m]: the cell bins are rebuilt once an agent has moved skin/2.
  /// `crowd_interval` [steps]: v_c is refreshed at steps that are multiples of it (1: every
  /// step, the exact model).
  Simulation(const ModelParams& model, double dt, ParticleState state, int threads = 1,
             double skin = 0.1, int crowd_interval = 1);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Advances `steps` time steps. Throws BlowUpError if the state blows up.
  void advance(long steps);

  /// Current state, agents and walls in their original order.
  ParticleState state() const;
  /// v_c and neighbour counts of the last force evaluation, agents in original order.
  ForceField last_forces() const;

  double time() const;
  long step() const;
  double dt() const;
  const ModelParams& model() const;
  std::size_t n_agents() const;
  /// Worker threads in use: as asked, but at most one per 1000 particles.
  int threads() const;
  /// Changes the number of worker threads (results do not change).
  void set_threads(int threads);

  /// Rebuilds of the cell bins so far (a cost counter for benchmarks).
  long rebuilds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sweep::engine
