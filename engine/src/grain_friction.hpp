#pragma once
// The grain contact law's pass (grain_force_law.hpp) over the contacts of one force
// evaluation, and what it carries from step to step: each particle's spin and the
// tangential springs of the touching pairs, keyed by the pair's particle ids, so that a
// rebuild of the bins (which reorders the slots) keeps them, and a state or checkpoint
// holds them (ParticleState::w, alpha, springs).

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "contact_list.hpp"
#include "crowd_kernel.hpp"
#include "grain_force_law.hpp"
#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

class GrainContacts {
 public:
  /// Spins, angular accelerations and springs from `state` (none: at rest, unstretched);
  /// wall particles turn with the walls, at model.wall_omega.
  GrainContacts(const ModelParams& model, const ParticleState& state);

  /// Half a kick of the grains' spins by their angular accelerations: w += alpha dt/2.
  void kick(double dt);
  /// Adds the law's forces (to the accelerations of the particles' slots) and torques of
  /// every pair within d among the contact list's partners, slot by slot in list order;
  /// advances each touching pair's spring by dt and forgets those of pairs that parted.
  void add(CrowdParticles& particles, const ContactList& list, double dt);
  /// Spins, angular accelerations and the springs in (i, j) order into `state`.
  void store(ParticleState& state) const;

 private:
  struct Spring {
    double sx = 0, sy = 0;
    long touched = 0;  // the evaluation that last found the pair touching
  };
  GrainForceLaw law_;
  double mass_;
  std::size_t n_agents_;
  std::vector<double> w_, alpha_;  // by particle id
  std::unordered_map<std::uint64_t, Spring> springs_;
  long evaluation_ = 0;
};

}  // namespace sweep::engine
