#pragma once
// One step between refreshes of the crowd velocity (docs/model.md "Two clocks") on a run of
// slots: the contact forces on the contact list, thrust and drag toward the held v_c, and
// the kicks and drift of velocity Verlet. The kernel of those steps, apart from the thread
// hand-off (simulation.cpp) and the rotation of moving walls.

#include <cstddef>

#include "contact_list.hpp"
#include "crowd_force_law.hpp"
#include "crowd_particles.hpp"

namespace sweep::engine {

/// The slots a thread steps and the position buffers: the step reads every particle's
/// position from (x, y) and drifts its own slots into (x_out, y_out).
struct HeldRun {
  std::size_t begin, end;  ///< this thread's slots
  double dt;
  const double* x;
  const double* y;
  double* x_out;
  double* y_out;
};

/// Accelerations of the run's slots (walls get 0), then, if `drift`, the second half kick
/// of this step, the first of the next and the drift into (x_out, y_out) (the momenta m v
/// are left to the caller); returns the largest squared distance from the binning positions (NaN if
/// a position is NaN). Without `drift` (the last step of a call) only the second half kick; returns
/// 0. Runs of different threads may be stepped at once, if together they cover every slot: each
/// writes only its own slots, and adds the pairs with a slot below the run itself.
double held_step(CrowdParticles& particles, const ContactList& contacts, const CrowdForceLaw& law,
                 const HeldRun& run, bool drift);

}  // namespace sweep::engine
