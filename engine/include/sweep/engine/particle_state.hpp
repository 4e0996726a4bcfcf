#pragma once
// The state of all particles at one instant: what a state file or a checkpoint holds.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sweep::engine {

using Vec2 = Eigen::Vector2d;

/// The tangential spring of one contact of the grain contact law (ModelParams::friction):
/// particles i < j (original indices) and the spring's stretch [m].
struct TangentialSpring {
  std::uint32_t i = 0, j = 0;
  Vec2 stretch = Vec2::Zero();
  bool operator==(const TangentialSpring&) const = default;
};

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
  /// With the grain contact law (ModelParams::grain_contacts()): each particle's angular
  /// velocity [rad/s, counter-clockwise +] and acceleration, and the tangential springs of the
  /// contacts, in (i, j) order; empty otherwise. A resumed run carries them on bit for bit.
  std::vector<double> w;
  std::vector<double> alpha;  ///< angular accelerations of the last force evaluation [rad/s^2]
  std::vector<TangentialSpring> springs;
  std::size_t n_agents = 0;
  double time = 0.0;      ///< simulated time [s]
  std::int64_t step = 0;  ///< steps taken since the run started

  std::size_t size() const { return r.size(); }
  std::size_t n_walls() const { return r.size() - n_agents; }
  bool operator==(const ParticleState&) const = default;
};

}  // namespace sweep::engine
