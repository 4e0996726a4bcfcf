#pragma once
// Typed, validated parameters of one simulation (docs/model.md "Notation and units" names, SI
// units). Validation happens once, at the door; the inner code trusts these values.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "sweep/engine/errors.hpp"

namespace sweep::engine {

/// Force law of docs/model.md "Force law": m dv/dt = F_contact + F_thrust + F_drag + m g.
struct ModelParams {
  double d = 0.5;      ///< particle diameter [m]
  double m = 60.0;     ///< particle mass [kg] (wall particles weigh the same in the average)
  double kn = 2.8e6;   ///< contact stiffness [N/m]: F = kn (d - r) along the line of centres
  double alpha = 0.0;  ///< thrust loss with speed [1/s]: F_sp = m (beta - alpha |v|) v/|v|
  double beta = 0.01;  ///< thrust per unit mass [m/s^2]
  double Cv = 0.3;     ///< coordination coefficient [Pa s]: F_D = -Cv d (v - v_c)
  double eta = 1.0;    ///< Gaussian exponent [-]: W = exp(-eta r^2 / h^2) for r <= h
  double h = 2.5;      ///< radius of the crowd average [m]
  bool walls_in_average = true;  ///< wall particles enter v_c with their own velocity
  double gx = 0.0;               ///< body force per unit mass, x [m/s^2] (slurry; 0 for crowds)
  double gy = 0.0;               ///< body force per unit mass, y [m/s^2]
  /// Angular velocity of the wall particles about the origin [rad/s], counter-clockwise
  /// positive (a rotating drum); 0: walls stay where they are.
  double wall_omega = 0.0;
  // Grain contacts beyond the thesis (docs/model.md "Contact damping and friction"), off by
  // default so that the thesis' equations stay the default: a normal dashpot giving the
  // coefficient of restitution e, and Coulomb friction on a tangential spring with history,
  // which makes the particles turn (spheres' moment of inertia, m d^2 / 10).
  double restitution = 1.0;     ///< e in (0, 1]: 1 = no normal damping
  double friction = 0.0;        ///< mu between two grains (>= 0; 0: frictionless)
  double wall_friction = -1;    ///< mu between a grain and a wall particle; < 0: = friction
  double kt_over_kn = 2.0 / 7;  ///< tangential spring stiffness kt / kn (> 0)

  /// True when the grain contact law (damping or friction) acts besides the thesis' one.
  bool grain_contacts() const { return restitution < 1 || friction > 0 || wall_friction > 0; }

  /// Duration of a head-on agent-agent contact, pi sqrt(m_eff/kn) with m_eff = m/2 [s].
  double contact_time() const;
  /// Characteristic speed U = sqrt(beta R) used to scale velocities [m/s].
  double characteristic_speed(double R) const;
};

/// Circular arena of docs/model.md "Agents and walls": a free disk of radius R for the agents'
/// bodies, closed by a ring of fixed wall particles of diameter d whose centres lie on radius R +
/// d/2.
struct ArenaParams {
  double R = 6.0;             ///< radius of the free disk [m]
  int N = 0;                  ///< number of agents; 0 = round(density * pi R^2)
  double density = 4.0;       ///< agents per m^2, used when N = 0
  double wall_spacing = 0.0;  ///< largest centre spacing of wall particles [m]; 0 = d/2
  double v0 = 0.1;            ///< initial speed of every agent, random direction [m/s]
  std::uint64_t seed = 1;     ///< seed of the initial placement and directions

  /// Agents in the arena after N/density are resolved.
  int agent_count() const;
  /// Area fraction N (d/2)^2 / R^2 of the agents' bodies in the free disk.
  double area_fraction(double d) const;
};

/// Largest crowd_interval accepted [steps].
inline constexpr int kMaxCrowdInterval = 100000;

/// Everything that determines a simulation's trajectory from its initial state.
struct SimulationParams {
  ModelParams model;
  ArenaParams arena;
  double dt = 0.0;               ///< time step [s]; 0 = contact_time() / dt_per_contact
  double dt_per_contact = 20.0;  ///< default steps per contact time when dt = 0
  double skin = 0.1;  ///< cell-list skin [m]: bins are rebuilt when an agent moved skin/2
  /// Steps between refreshes of the crowd velocity v_c (docs/model.md "Two clocks"): contacts,
  /// thrust and drag act every step, the drag toward the v_c of the last refresh. 1: every
  /// step, the exact model. The default 20 is the largest interval whose observables agreed
  /// with the exact model's in docs/results.md, "The crowd velocity's own clock" (sweep bench
  /// --accuracy).
  int crowd_interval = 20;

  /// The time step in force, after the default is applied.
  double time_step() const { return dt > 0 ? dt : model.contact_time() / dt_per_contact; }
};

/// Throws ParameterError for the first value the model cannot run with.
void validate(const SimulationParams& params);

/// Same checks for the force law alone (used when the geometry comes from a state file).
void validate(const ModelParams& model);

}  // namespace sweep::engine
