#pragma once
// Geometry and initial state of the circular arena (docs/model.md "Agents and walls").

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Wall particle centres: evenly on radius R + d/2, spaced at most wall_spacing (d/2 by
/// default) so that no agent can slip between two of them.
std::vector<Vec2> wall_ring(const ModelParams& model, const ArenaParams& arena);

/// Agents placed without overlap on a jittered triangular lattice cut to the disk (random
/// sequential placement cannot reach area fraction 0.785), in random order, each with speed
/// v0 in a uniformly random direction; then the wall ring. Fully determined by the seed.
/// Throws ParameterError if the agents do not fit.
ParticleState initial_state(const SimulationParams& params);

/// Radius of the free disk implied by a state's wall ring (mean wall radius - d/2).
double arena_radius(const ParticleState& state, double d);

}  // namespace sweep::engine
