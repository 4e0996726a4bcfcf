#pragma once
// The force law of docs/model.md "Force law" evaluated for every agent: contact with agents and
// walls, self-propulsion, and the drag toward the Gaussian-weighted crowd velocity v_c.

#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Per-agent result of one force evaluation, in the order of the state's agents.
struct ForceField {
  std::vector<Vec2> force;           ///< total force [N]
  std::vector<Vec2> crowd_velocity;  ///< v_c [m/s]; 0 with fewer than 2 neighbours
  std::vector<int> neighbours;       ///< particles within h that enter the average
};

/// Forces on the agents of `state` exactly as given (positions and velocities), by the
/// engine's fast kernel. `sweep forces` prints this.
ForceField compute_forces(const ModelParams& model, const ParticleState& state);

}  // namespace sweep::engine
