#pragma once
// Impulse perturbation of docs/model.md "Studies": a fraction f of the agents, chosen by a mode,
// gets a tangential velocity of magnitude u * sqrt(beta R).

#include <cstdint>
#include <string>
#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

enum class ImpulseMode { dispersed, stripe, centre, offcentre };
/// Parses "dispersed", "stripe", "centre" or "offcentre"; throws std::invalid_argument.
ImpulseMode impulse_mode_from_name(const std::string& name);
std::string impulse_mode_name(ImpulseMode mode);

struct ImpulseSpec {
  ImpulseMode mode = ImpulseMode::dispersed;
  double fraction = 0.1;   ///< fraction of agents kicked, in [0, 1]
  double u = 1.0;          ///< kick speed in units of U = sqrt(beta R)
  double r0_over_R = 0.7;  ///< stripe: radius of the annulus
  double x0_over_R = 0.5;  ///< offcentre: pocket centre
  double y0_over_R = 0.0;
  int sense = 0;           ///< +1 counter-clockwise, -1 clockwise, 0 against the rotation
  std::uint64_t seed = 1;  ///< draws of the dispersed mode
};

/// Indices of the round(f N) agents the mode picks: dispersed at random; stripe nearest to
/// radius r0; centre nearest to the centre; offcentre nearest to (x0, y0).
std::vector<std::size_t> select_impulse_agents(const ParticleState& state, const ImpulseSpec& spec,
                                               double R);

/// Rotation sense of a state: sign of the summed angular velocity (0 if exactly none).
int rotation_sense(const ParticleState& state);

/// Sets the chosen agents' velocities tangential with magnitude u U; returns their indices.
/// With sense 0 the kick opposes the current rotation (counter-clockwise if there is none).
std::vector<std::size_t> apply_impulse(ParticleState& state, const ImpulseSpec& spec,
                                       const ModelParams& model, double R);

}  // namespace sweep::engine
