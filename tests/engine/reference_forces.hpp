#pragma once
// docs/model.md's "Force law" written as plainly as possible, O(N^2): the yardstick for the
// engine's cell-sorted, vectorized kernel.

#include "sweep/engine/crowd_force.hpp"

namespace sweep::test {

engine::ForceField brute_force_forces(const engine::ModelParams& model,
                                      const engine::ParticleState& state);

/// Contact potential energy sum over overlapping pairs of kn/2 (d - r)^2 (agents-agents and
/// agents-walls), and kinetic energy of the agents [J].
double contact_energy(const engine::ModelParams& model, const engine::ParticleState& state);
double kinetic_energy(const engine::ModelParams& model, const engine::ParticleState& state);

/// A dense, disordered state: initial_state() of an arena of radius R/d, with random
/// velocities of magnitude up to vmax, then jittered so that many contacts overlap.
engine::ParticleState random_dense_state(double R_over_d, double vmax, unsigned seed,
                                         double jitter = 0.1);

}  // namespace sweep::test
