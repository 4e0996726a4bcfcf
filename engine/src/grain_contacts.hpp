#pragma once
// Which grains touch something: the slurry observables tell grains in free flight from
// grains in the bed by whether another particle (grain or wall) lies within reach.

#include <vector>

#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// A grain counts as touching when another centre lies within kContactReach d: a little
/// beyond d, so that grains of a settled bed or a jittered lattice, whose gaps are a few
/// per cent of d, are not taken for grains in flight.
constexpr double kContactReach = 1.2;

/// Per agent (index < n_agents): the number of other particles, agents or walls, whose
/// centre lies within `reach` of its own.
std::vector<int> touching_counts(const ParticleState& state, double reach);

}  // namespace sweep::engine
