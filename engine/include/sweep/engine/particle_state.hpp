#pragma once
// The state of all particles at one instant: what a state file or a checkpoint holds.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sweep::engine {

using Vec2 = Eigen::Vector2d;

/// Agents occupy indices [0, n_agents); wall particles follow. Walls are fixed unless a
/// scenario moves them; their velocity enters the crowd average.
struct ParticleState {
  std::vector<Vec2> r;  ///< positions [m], arena centre at the origin
  std::vector<Vec2> v;  ///< velocities [m/s]
  std::vector<Vec2> a;  ///< accelerations of the last force evaluation [m/s^2] (0 if none)
  /// Positions at the last rebuild of the engine's cell bins (empty: bin from r). Kept in
  /// checkpoints so that a resumed run sums pairs in the same order, bit for bit.
  std::vector<Vec2> r_binned;
  /// Crowd velocity v_c of each agent at the last refresh, for a run whose v_c is refreshed
  /// every crowd_interval > 1 steps (empty otherwise): a resumed run holds the same v_c.
  std::vector<Vec2> vc;
  std::size_t n_agents = 0;
  double time = 0.0;      ///< simulated time [s]
  std::int64_t step = 0;  ///< steps taken since the run started

  std::size_t size() const { return r.size(); }
  std::size_t n_walls() const { return r.size() - n_agents; }
  bool operator==(const ParticleState&) const = default;
};

}  // namespace sweep::engine
