// Passive slurries: drum and incline geometry, the drum's energy balance with moving walls,
// the regime classifier, depth and free-surface profiles on hand-built fields, resumable
// runs and validation at the door.

#include "sweep/engine/slurry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "small_slurries.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/state_io.hpp"

namespace {

using namespace sweep::engine;

// Largest overlap d - |r_ij| of a grain with any other particle (negative: none touch).
double largest_overlap(const ParticleState& s, double d) {
  double worst = -d;
  for (std::size_t i = 0; i < s.n_agents; ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      if (j != i) worst = std::max(worst, d - (s.r[i] - s.r[j]).norm());
  return worst;
}

// A hand-built drum of inner radius R: grains on a touching triangular lattice filling the
// disk below y = 0 (or the whole disk), velocities from `velocity`, then the wall ring.
ParticleState hand_bed(double R, double d, double omega, bool lower_half_only,
                       const std::function<Vec2(const Vec2&)>& velocity) {
  ParticleState s;
  const double row = d * std::numbers::sqrt3 / 2;
  for (int j = -100; j <= 100; ++j)
    for (int i = -100; i <= 100; ++i) {
      const Vec2 p((i + 0.5 * (j & 1)) * d, j * row - (lower_half_only ? d / 2 : 0.0));
      if (p.norm() > R - d / 2 || (lower_half_only && p.y() > 0)) continue;
      s.r.push_back(p);
      s.v.push_back(velocity(p));
    }
  s.n_agents = s.r.size();
  const double radius = R + d / 2;
  const int walls = static_cast<int>(std::ceil(2 * std::numbers::pi * radius / (d / 2)));
  for (int k = 0; k < walls; ++k) {
    const double phi = 2 * std::numbers::pi * k / walls;
    const Vec2 p(radius * std::cos(phi), radius * std::sin(phi));
    s.r.push_back(p);
    s.v.push_back(omega * Vec2(-p.y(), p.x()));
  }
  s.a.assign(s.size(), Vec2::Zero());
  return s;
}

Vec2 solid_body(double omega, const Vec2& r) {
  return omega * Vec2(-r.y(), r.x());
}

// --- parameters --------------------------------------------------------------------------

TEST(SlurryParams, DefaultsAndDerivedQuantities) {
  const ModelParams model = slurry_model();
  EXPECT_NEAR(model.m, 1.636e-4, 1e-7);
  EXPECT_EQ(model.beta, 0.0);
  EXPECT_NO_THROW(validate(model));
  DrumParams drum;
  drum.rpm = 2.3;
  EXPECT_NEAR(drum.omega(model), 2.3 * 2 * std::numbers::pi / 60, 1e-12);
  EXPECT_EQ(drum.grain_count(model), 656);  // 0.5 * 0.82 * (0.2 / 0.005)^2
  drum.rpm = 0;
  drum.Fr = 0.3;
  const double w = drum.omega(model);
  EXPECT_NEAR(w * w * (drum.D / 2) / 9.81, 0.3, 1e-12);
  EXPECT_NO_THROW(validate(drum, model));
  EXPECT_NO_THROW(validate(InclineDamParams{}, model));
  EXPECT_NO_THROW(validate(SlurryControl{}, model));
}

TEST(SlurryParams, ValidationNamesFieldValueAndRange) {
  const ModelParams model = slurry_model();
  auto field_of = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const ParameterError& e) {
      return e.parameter() + " | " + e.what();
    }
    return "no error";
  };
  DrumParams drum;
  drum.fill = 1.2;
  EXPECT_EQ(field_of([&] { validate(drum, model); }), "fill | fill = 1.2: must be in (0, 0.9]");
  drum = DrumParams{};
  drum.rpm = 2;
  drum.Fr = 0.1;
  EXPECT_EQ(field_of([&] { validate(drum, model); }).substr(0, 4), "Fr |");
  drum = DrumParams{};
  drum.D = 0.02;
  EXPECT_EQ(field_of([&] { validate(drum, model); }).substr(0, 3), "D |");
  drum = DrumParams{};
  drum.N = 100000;
  EXPECT_EQ(field_of([&] { validate(drum, model); }).substr(0, 3), "N |");
  InclineDamParams dam;
  dam.angle_deg = 95;
  EXPECT_EQ(field_of([&] { validate(dam, model); }).substr(0, 11), "angle_deg |");
  dam = InclineDamParams{};
  dam.H_over_h = 0;
  EXPECT_EQ(field_of([&] { validate(dam, model); }).substr(0, 10), "H_over_h |");
  SlurryControl control;
  control.dt = 1e-3;  // t_contact = 0.9 ms
  EXPECT_EQ(field_of([&] { validate(control, model); }).substr(0, 4), "dt |");
  control = SlurryControl{};
  control.measurement_time = 0.01;
  EXPECT_EQ(field_of([&] { validate(control, model); }).substr(0, 18), "measurement_time |");
  // SlurryRun checks everything at the door.
  drum = DrumParams{};
  drum.fill = 0;
  EXPECT_THROW(SlurryRun(model, drum, SlurryControl{}), ParameterError);
}

// --- drum geometry and energy -------------------------------------------------------------

TEST(DrumState, SettledBedInsideTheRingWithMovingWalls) {
  const ModelParams model = slurry_model();
  DrumParams drum;
  drum.D = 0.1;
  drum.rpm = 10;
  const ParticleState s = drum_state(model, drum);
  const double d = model.d, R = drum.D / 2, omega = drum.omega(model);
  ASSERT_EQ(s.n_agents, static_cast<std::size_t>(drum.grain_count(model)));
  // Settled under gravity: contacts carry the bed's weight by overlapping, a few % of d at
  // most with kn = 1000 N/m, and nothing moves.
  EXPECT_LT(largest_overlap(s, d), 0.06 * d);
  double top = -1, kinetic = 0;
  for (std::size_t k = 0; k < s.n_agents; ++k) {
    // In the pockets between touching wall particles: sqrt(3)/2 d inside their circle.
    EXPECT_LT(s.r[k].norm(), R + d / 2 - std::sqrt(3.0) / 2 * d + 0.06 * d);
    top = std::max(top, s.r[k].y());
    kinetic += s.v[k].squaredNorm();
  }
  EXPECT_EQ(kinetic, 0.0);
  // Half full: the level surface lies near the centre (bed packs denser than 0.82).
  EXPECT_LT(top, 0.1 * R);
  EXPECT_GT(top, -0.3 * R);
  double largest_gap = 0;
  for (std::size_t k = s.n_agents; k < s.size(); ++k) {
    EXPECT_NEAR(s.r[k].norm(), R + d / 2, 1e-12);
    EXPECT_NEAR((s.v[k] - solid_body(omega, s.r[k])).norm(), 0.0, 1e-15);
    const std::size_t next = k + 1 < s.size() ? k + 1 : s.n_agents;
    largest_gap = std::max(largest_gap, (s.r[next] - s.r[k]).norm());
  }
  // The slurry default: a ring of touching wall particles (spacing d, a hair less so that
  // a whole number of them closes the ring).
  EXPECT_LE(largest_gap, d + 1e-12);
  EXPECT_GT(largest_gap, 0.99 * d);
}

// Kinetic, contact and gravitational potential energy of the grains.
double grain_energy(const ParticleState& s, const ModelParams& m) {
  double e = 0;
  for (std::size_t i = 0; i < s.n_agents; ++i) {
    e += 0.5 * m.m * s.v[i].squaredNorm() - m.m * (m.gx * s.r[i].x() + m.gy * s.r[i].y());
    for (std::size_t j = i + 1; j < s.size(); ++j) {  // grain pairs once, grain-wall pairs
      const double overlap = m.d - (s.r[i] - s.r[j]).norm();
      if (overlap > 0) e += 0.5 * m.kn * overlap * overlap;
    }
  }
  return e;
}

// Power of the walls on the grains: sum over grain-wall contacts of F_wall->grain . v_wall.
double wall_power(const ParticleState& s, const ModelParams& m) {
  double p = 0;
  for (std::size_t i = 0; i < s.n_agents; ++i)
    for (std::size_t w = s.n_agents; w < s.size(); ++w) {
      const Vec2 delta = s.r[i] - s.r[w];
      const double r = delta.norm();
      if (r < m.d) p += m.kn * (m.d - r) / r * delta.dot(s.v[w]);
    }
  return p;
}

TEST(DrumEnergy, WithoutDragTheWallsWorkEqualsTheEnergyGained) {
  ModelParams model = slurry_model();
  model.Cv = 0;  // contacts and gravity only: nothing dissipates
  DrumParams drum;
  drum.D = 0.06;
  drum.Fr = 1;
  model.wall_omega = drum.omega(model);  // 18 rad/s, the wall at 0.54 m/s
  const double dt = model.contact_time() / 20;
  Simulation sim(model, dt, drum_state(model, drum), 1, model.d);
  ParticleState s = sim.state();
  const double e0 = grain_energy(s, model);
  double power = wall_power(s, model), work = 0, kinetic_peak = 0;
  const int steps = 4000;  // 0.18 s, half a turn
  for (int k = 0; k < steps; ++k) {
    sim.advance(1);
    s = sim.state();
    const double next = wall_power(s, model);
    work += 0.5 * (power + next) * dt;  // trapezoid over the step
    power = next;
    double kinetic = 0;
    for (std::size_t i = 0; i < s.n_agents; ++i) kinetic += 0.5 * model.m * s.v[i].squaredNorm();
    kinetic_peak = std::max(kinetic_peak, kinetic);
  }
  const double gained = grain_energy(s, model) - e0;
  // The walls stir the bed hard enough for the test to mean something...
  ASSERT_GT(work, 1e-4);
  ASSERT_GT(kinetic_peak, 0.3 * work);
  // ...and the balance holds to 0.3% of the work: velocity Verlet's energy error, O(dt^2),
  // is 0.05% here at dt = t_c/20 and 0.009% at t_c/40.
  EXPECT_NEAR(gained, work, 0.003 * work);
}

// --- regimes --------------------------------------------------------------------------------

TEST(DrumRegimeClassifier, SolidBodyRingAllAroundTheWallIsCentrifuging) {
  const ModelParams model = slurry_model();
  const double R = 0.1, d = model.d, omega = 10;
  ParticleState s;
  const double r = R - d / 2;
  const int count = static_cast<int>(2 * std::numbers::pi * r / d);
  for (int k = 0; k < count; ++k) {
    const double phi = 2 * std::numbers::pi * k / count;
    s.r.emplace_back(r * std::cos(phi), r * std::sin(phi));
    s.v.push_back(solid_body(omega, s.r.back()));
  }
  s.n_agents = s.r.size();
  const DrumMetrics m = measure_drum(s, model, R, omega);
  EXPECT_NEAR(m.wall_follow, r / R, 1e-9);
  EXPECT_EQ(m.coverage, 1.0);
  EXPECT_EQ(m.airborne, 0.0);
  EXPECT_EQ(classify_drum(m), DrumRegime::centrifuging);
  EXPECT_EQ(regime_name(classify_drum(m)), "centrifuging");
}

TEST(DrumRegimeClassifier, BedAtRestWhileTheWallsTurnIsSlipping) {
  const ModelParams model = slurry_model();
  const double R = 0.1, omega = 0.5;
  const ParticleState s = hand_bed(R, model.d, omega, true, [](const Vec2&) { return Vec2(0, 0); });
  const DrumMetrics m = measure_drum(s, model, R, omega);
  EXPECT_EQ(m.wall_follow, 0.0);
  EXPECT_EQ(m.airborne, 0.0);
  EXPECT_NEAR(m.coverage, 0.5, 0.06);
  EXPECT_NEAR(m.bed_angle, 0.0, 0.02);
  EXPECT_EQ(classify_drum(m), DrumRegime::slipping);
}

TEST(DrumRegimeClassifier, GrainsInFreeFlightAreCataracting) {
  const ModelParams model = slurry_model();
  const double R = 0.1, d = model.d, omega = 2;
  ParticleState s =
      hand_bed(R, d, omega, true, [&](const Vec2& r) { return solid_body(omega, r); });
  // Grains 3 d apart in the upper half, away from the wall: about 8% of all.
  std::vector<Vec2> flying;
  for (double x = -0.07; x <= 0.07; x += 3 * d)
    for (double y = 0.01; y <= 0.08; y += 3 * d)
      if (Vec2(x, y).norm() < R - 3 * d) flying.emplace_back(x, y);
  s.r.insert(s.r.begin() + static_cast<long>(s.n_agents), flying.begin(), flying.end());
  s.v.insert(s.v.begin() + static_cast<long>(s.n_agents), flying.size(), Vec2(0.3, -0.5));
  s.n_agents += flying.size();
  s.a.assign(s.size(), Vec2::Zero());
  const DrumMetrics m = measure_drum(s, model, R, omega);
  EXPECT_NEAR(m.airborne, static_cast<double>(flying.size()) / s.n_agents, 1e-12);
  EXPECT_GT(m.airborne, 0.05);
  EXPECT_GT(m.wall_follow, 0.9);
  EXPECT_LT(m.coverage, 0.9);
  EXPECT_EQ(classify_drum(m), DrumRegime::cataracting);
}

TEST(DrumRegimeClassifier, RotatingBedWithAFlowingSurfaceIsRolling) {
  const ModelParams model = slurry_model();
  const double R = 0.1, omega = 1;
  // Below 20 mm the bed turns with the drum; above, it flows downhill (-x for omega > 0).
  const ParticleState s = hand_bed(R, model.d, omega, true, [&](const Vec2& r) {
    return r.y() < -0.02 ? solid_body(omega, r) : Vec2(-0.05, 0);
  });
  const DrumMetrics m = measure_drum(s, model, R, omega);
  EXPECT_GT(m.wall_follow, 0.7);  // the surface layer's grains at the wall flow downhill
  EXPECT_EQ(m.airborne, 0.0);
  EXPECT_NEAR(m.surface_speed, 0.05 / (omega * R), 1e-9);
  EXPECT_EQ(classify_drum(m), DrumRegime::rolling);
  // The thresholds are parameters.
  DrumRegimeThresholds strict;
  strict.slipping_follow = 0.99;
  EXPECT_EQ(classify_drum(m, strict), DrumRegime::slipping);
}

TEST(DrumDepthProfile, LinearShearRecoversSurfaceVelocityAndFluidizedDepth) {
  const ModelParams model = slurry_model();
  const double R = 0.1, d = model.d, omega = 1, Vs = 0.04, delta = 0.03;
  double top = -1;
  hand_bed(R, d, omega, true, [&](const Vec2& r) {
    top = std::max(top, r.y() + d / 2);
    return Vec2::Zero();
  });
  // Downhill is -x (the tangent sign(omega) z x n with the normal n = +y).
  const ParticleState s = hand_bed(
      R, d, omega, true, [&](const Vec2& r) { return Vec2(-Vs * (1 - (top - r.y()) / delta), 0); });
  const BedSurface surface = find_bed_surface(s, model, R, omega);
  ASSERT_TRUE(surface.found);
  EXPECT_NEAR(surface.normal.y(), 1.0, 1e-9);
  EXPECT_NEAR(surface.downhill.x(), -1.0, 1e-9);
  EXPECT_NEAR(surface.top, top, 1e-12);
  DepthProfileSums sums;
  for (int k = 0; k < 3; ++k) accumulate_depth_profile(sums, s, model, R, omega, 50);
  const DepthProfile p = depth_profile(sums, R);
  ASSERT_EQ(p.depth.size(), 50u);
  // The top row sits d/2 below the surface: V_s is the velocity there.
  EXPECT_NEAR(p.surface_velocity, Vs * (1 - d / 2 / delta), 1e-9);
  EXPECT_NEAR(p.fluidized_depth, delta, 0.05 * delta);
  EXPECT_LT(p.velocity[40], 0.0);  // deep down the bed moves against the surface flow
  EXPECT_EQ(p.blocks, 1);
  EXPECT_EQ(p.fluidized_depth_err, 0.0);  // one block: no spread to tell
}

// V_s and delta per block of the window, their errors from the blocks' spread: four blocks
// of beds sheared to delta 20, 25, 30 and 35 mm.
TEST(DrumDepthProfile, ErrorsOfVsAndDeltaComeFromTheBlocks) {
  const ModelParams model = slurry_model();
  const double R = 0.1, d = model.d, omega = 1, Vs = 0.04;
  double top = -1;
  hand_bed(R, d, omega, true, [&](const Vec2& r) {
    top = std::max(top, r.y() + d / 2);
    return Vec2::Zero();
  });
  DepthProfileSums sums;
  std::vector<double> deltas, surface;
  for (int block = 0; block < 4; ++block) {
    const double delta = 0.02 + 0.005 * block;
    const ParticleState s = hand_bed(R, d, omega, true, [&](const Vec2& r) {
      return Vec2(-Vs * (1 - (top - r.y()) / delta), 0);
    });
    accumulate_depth_profile(sums, s, model, R, omega, 50, block, 4);
    const DepthProfile alone = [&] {
      DepthProfileSums one;
      accumulate_depth_profile(one, s, model, R, omega, 50);
      return depth_profile(one, R);
    }();
    deltas.push_back(alone.fluidized_depth);
    surface.push_back(alone.surface_velocity);
  }
  const DepthProfile p = depth_profile(sums, R);
  EXPECT_EQ(p.blocks, 4);
  EXPECT_EQ(p.delta_blocks, 4);
  double mean = 0, square = 0;
  for (double x : deltas) mean += x / 4;
  for (double x : deltas) square += (x - mean) * (x - mean);
  EXPECT_NEAR(p.fluidized_depth_err, std::sqrt(square / 3 / 4), 1e-12);
  EXPECT_NEAR(p.fluidized_depth_err, 0.00645 / 2, 0.0005);  // sd of 20 .. 35 mm over 2
  EXPECT_GT(p.surface_velocity_err, 0.0);
  EXPECT_NEAR(p.fluidized_depth, 0.0275, 0.003);  // the mean profile's crossing
}

// --- incline with a dam ---------------------------------------------------------------------

TEST(DamState, GeometryOfLayerFloorDamAndEndWall) {
  const ModelParams model = slurry_model();
  InclineDamParams dam;
  dam.flow_height = 0.02;
  dam.release_length = 0.2;
  dam.run_length = 0.2;
  dam.runout_length = 0.1;
  dam.H_over_h = 1.5;
  const ParticleState s = incline_dam_state(model, dam);
  const double d = model.d, H = dam.dam_height();
  ASSERT_GT(s.n_agents, 100u);
  EXPECT_LT(largest_overlap(s, d), 0.02 * d);
  for (std::size_t k = 0; k < s.n_agents; ++k) {
    EXPECT_GE(s.r[k].x(), d / 2 - 0.02 * d);
    EXPECT_LE(s.r[k].x(), dam.release_length);
    // The bottom row sits in the pockets between the touching floor particles, sqrt(3)/2 d
    // above them.
    EXPECT_GE(s.r[k].y(), (std::sqrt(3.0) / 2 - 0.5 - 0.02) * d);
    EXPECT_LE(s.r[k].y(), dam.flow_height);
    EXPECT_EQ(s.v[k].norm(), 0.0);
  }
  int floor = 0, dam_column = 0;
  double floor_end = 0, dam_top = 0, end_top = 0;
  for (std::size_t k = s.n_agents; k < s.size(); ++k) {
    const Vec2& r = s.r[k];
    if (std::abs(r.y() + d / 2) < 1e-12) ++floor, floor_end = std::max(floor_end, r.x());
    if (std::abs(r.x() - dam.dam_position() - d / 2) < 1e-12 && r.y() < H)
      ++dam_column, dam_top = std::max(dam_top, r.y());
    if (std::abs(r.x() - dam.end_position() - d / 2) < 1e-12) end_top = std::max(end_top, r.y());
  }
  EXPECT_GE(floor, static_cast<int>((dam.end_position() + d) / d));  // touching
  EXPECT_NEAR(floor_end, dam.end_position() + d / 2, 1e-12);
  EXPECT_GE(dam_column, static_cast<int>(H / d));
  EXPECT_NEAR(dam_top, H - d / 2, 1e-12);  // the dam's body reaches y = H
  EXPECT_GT(end_top, 1.5 * std::tan(35 * std::numbers::pi / 180) * dam.end_position());
  int roof = 0, back = 0;  // a closed box: the back wall and a roof as high as the end wall
  for (std::size_t k = s.n_agents; k < s.size(); ++k) {
    if (std::abs(s.r[k].y() - end_top) < 1e-12) ++roof;
    if (std::abs(s.r[k].x() + d / 2) < 1e-12) ++back;
  }
  EXPECT_GE(roof, static_cast<int>(dam.end_position() / d));
  EXPECT_GE(back, static_cast<int>(end_top / d));
  ModelParams tilted = model;
  set_incline_gravity(tilted, 35);
  EXPECT_NEAR(tilted.gx, 9.81 * std::sin(35 * std::numbers::pi / 180), 1e-12);
  EXPECT_NEAR(tilted.gy, -9.81 * std::cos(35 * std::numbers::pi / 180), 1e-12);
}

// A layer `height` deep over [0, dam) moving at u along the incline; grains from `rest_from`
// on are at rest.
ParticleState hand_layer(const InclineDamParams& dam, double d, double height, double u,
                         double rest_from) {
  ParticleState s;
  const double row = d * std::numbers::sqrt3 / 2;
  for (int j = 0; d / 2 + j * row <= height - d / 2; ++j)
    for (int i = 0; d / 2 + (i + 0.5 * (j & 1)) * d < dam.dam_position(); ++i) {
      const Vec2 p(d / 2 + (i + 0.5 * (j & 1)) * d, d / 2 + j * row);
      s.r.push_back(p);
      s.v.emplace_back(p.x() >= rest_from ? 0.0 : u, 0.0);
    }
  s.n_agents = s.r.size();
  s.a.assign(s.size(), Vec2::Zero());
  return s;
}

TEST(DamFreeSurface, LayerOfKnownHeightAndSpeedGivesItsFroudeNumber) {
  ModelParams model = slurry_model();
  set_incline_gravity(model, 35);
  InclineDamParams dam;
  dam.release_length = 0.5;
  dam.run_length = 0.5;
  dam.runout_length = 0.2;
  const double d = model.d, u = 2;
  const ParticleState s = hand_layer(dam, d, 0.03, u, 1e9);
  double top = 0;
  for (const Vec2& r : s.r) top = std::max(top, r.y() + d / 2);
  const GaugeReading g = read_gauge(s, model, dam);
  ASSERT_TRUE(g.flowing);
  EXPECT_NEAR(g.height, top, 0.1 * d);
  EXPECT_NEAR(g.speed, u, 1e-12);
  EXPECT_NEAR(g.froude, u / std::sqrt(9.81 * std::cos(35 * std::numbers::pi / 180) * g.height),
              1e-12);
  EXPECT_NEAR(flow_front(s, model), dam.dam_position() - d / 2, d);
  FreeSurfaceSums sums;
  accumulate_free_surface(sums, s, model, dam, 24);  // bins of 0.05 m over [0, 1.2]
  const FreeSurfaceProfile p = free_surface_profile(sums, model, dam);
  ASSERT_EQ(p.x.size(), 24u);
  EXPECT_NEAR(p.froude, g.froude, 1e-12);
  for (std::size_t b = 0; b < p.x.size(); ++b) {
    EXPECT_NEAR(p.L_star[b], (p.x[b] - 0.75) / 0.25, 1e-12);
    if (p.x[b] < dam.dam_position()) {
      EXPECT_NEAR(p.nfs[b], 1.0, 0.1) << "bin " << b;
      EXPECT_NEAR(p.speed[b], u, 1e-12) << "bin " << b;
      EXPECT_NEAR(p.local_froude[b], p.froude * std::sqrt(p.incoming_height / p.height[b]), 1e-9);
    } else {
      EXPECT_EQ(p.height[b], 0.0) << "bin " << b;
    }
  }
  EXPECT_FALSE(p.dead_zone);
  // The last 0.1 m before the dam at rest (the grains at x = 0.9 m too): a dead zone of
  // that length.
  FreeSurfaceSums dead;
  accumulate_free_surface(dead, hand_layer(dam, d, 0.03, u, 0.9 - d / 4), model, dam, 24);
  const FreeSurfaceProfile q = free_surface_profile(dead, model, dam);
  EXPECT_TRUE(q.dead_zone);
  EXPECT_NEAR(q.dead_zone_length, 0.1, 1e-9);
}

// --- resumable runs -------------------------------------------------------------------------

void expect_same_result(const SlurryResult& a, const SlurryResult& b) {
  EXPECT_TRUE(a.final_state == b.final_state);
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    EXPECT_EQ(a.series[k].t, b.series[k].t);
    EXPECT_EQ(a.series[k].kinetic_energy, b.series[k].kinetic_energy);
    EXPECT_EQ(a.series[k].drum.wall_follow, b.series[k].drum.wall_follow);
    EXPECT_EQ(a.series[k].front, b.series[k].front);
    EXPECT_EQ(a.series[k].froude, b.series[k].froude);
  }
  EXPECT_EQ(a.depth.velocity, b.depth.velocity);
  EXPECT_EQ(a.depth.fluidized_depth, b.depth.fluidized_depth);
  EXPECT_EQ(a.drum_metrics.bed_angle, b.drum_metrics.bed_angle);
  EXPECT_EQ(a.surface.height, b.surface.height);
  EXPECT_EQ(a.surface.speed, b.surface.speed);
  EXPECT_EQ(a.surface.froude, b.surface.froude);
  EXPECT_EQ(a.steps, b.steps);
}

SlurryResult run_in_pieces(const ModelParams& model, const SlurryScenario& scenario,
                           const SlurryControl& control, int before_checkpoint) {
  SlurryRun first(model, scenario, control);
  EXPECT_THROW(first.result(), std::logic_error);
  first.advance(before_checkpoint);
  const double fraction = first.fraction_done();
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  SlurryRun second = SlurryRun::resume(model, scenario, control, first.checkpoint(), 2);
  EXPECT_EQ(second.time(), first.time());
  while (!second.advance(1)) {
  }
  EXPECT_EQ(second.fraction_done(), 1.0);
  return second.result();
}

TEST(SlurryRun, DrumCheckpointResumeIsBitIdentical) {
  const ModelParams model = slurry_model();
  DrumParams drum;
  drum.D = 0.06;
  drum.rpm = 30;  // a turn in 2 s
  SlurryControl control;
  control.steady_state = false;  // measure from min_turns on
  control.steady.min_turns = 0.1;
  control.samples_per_turn = 20;
  control.delta_blocks = 4;
  SlurryRun whole(model, drum, control);
  while (!whole.advance(3)) {
  }
  const SlurryResult a = whole.result();
  EXPECT_EQ(a.scenario, "drum");
  EXPECT_EQ(a.grains, drum.grain_count(model));
  EXPECT_EQ(a.series.size(), 22u);  // 2 to min_turns, then one turn of 20
  EXPECT_NEAR(a.measure_start, 0.2, 1e-3);
  EXPECT_NEAR(a.measure_end - a.measure_start, 2.0, 1e-3);  // one full turn
  EXPECT_FALSE(a.converged);
  EXPECT_EQ(a.depth.blocks, 4);
  EXPECT_NEAR(a.omega, std::numbers::pi, 1e-12);
  EXPECT_NEAR(a.Fr, a.omega * a.omega * 0.03 / 9.81, 1e-12);
  expect_same_result(a, run_in_pieces(model, drum, control, 2));
  // The checkpoint belongs to its scenario and its format.
  SlurryRun probe(model, drum, control);
  std::vector<std::uint8_t> blob = probe.checkpoint();
  EXPECT_THROW(SlurryRun::resume(model, InclineDamParams{}, control, blob), StateFileError);
  blob[0] ^= 0xFF;
  EXPECT_THROW(SlurryRun::resume(model, drum, control, blob), StateFileError);
  // Its windows are turns: a drum at rest has none.
  drum.rpm = 0;
  EXPECT_THROW(SlurryRun(model, drum, control), ParameterError);
}

// The drum waits for a steady bed (wall follow and bed angle alike over two windows), then
// measures a full turn; a rule it cannot meet ends at max_turns, not converged.
TEST(SlurryRun, DrumMeasuresAFullTurnOnceTheBedIsSteady) {
  const ModelParams model = slurry_model();
  DrumParams drum;
  drum.D = 0.06;
  drum.rpm = 30;
  SlurryControl control;
  control.samples_per_turn = 40;
  control.steady.min_turns = 0.25;
  control.steady.window_turns = 0.25;
  control.steady.max_turns = 2;
  control.delta_blocks = 4;
  SlurryRun run(model, drum, control);
  while (!run.advance(10)) {
  }
  const SlurryResult a = run.result();
  const double turn = 2.0;
  EXPECT_TRUE(a.converged);
  EXPECT_GE(a.steady_time, 0.5 * turn - 1e-9);  // two windows of a quarter turn, at least
  EXPECT_LE(a.steady_time, 2 * turn);
  EXPECT_NEAR(a.measure_start, a.steady_time, 1e-12);
  EXPECT_GE(a.measure_end - a.measure_start, turn - 1e-9);
  control.steady.abs_tol = 0;
  control.steady.z = 1e-9;  // no two windows agree that closely
  SlurryRun strict(model, drum, control);
  while (!strict.advance(10)) {
  }
  const SlurryResult b = strict.result();
  EXPECT_FALSE(b.converged);
  EXPECT_EQ(b.steady_time, -1);
  EXPECT_NEAR(b.measure_start, control.steady.max_turns * turn, 0.05 * turn);
}

TEST(SlurryRun, DamRunFlowsAndResumesBitIdentically) {
  const ModelParams model = slurry_model();
  const InclineDamParams dam = small_dam();
  const SlurryControl control = dam_control(0.2);
  SlurryRun whole(model, dam, control);
  while (!whole.advance(4)) {
  }
  const SlurryResult a = whole.result();
  EXPECT_EQ(a.scenario, "incline_dam");
  ASSERT_EQ(a.series.size(), 10u);
  EXPECT_GT(a.series.back().front, dam.release_length);  // released down the incline
  EXPECT_GT(a.surface.incoming_speed, 0.1);
  EXPECT_GT(a.Fr, 0.0);
  EXPECT_EQ(a.Fr, a.surface.froude);
  expect_same_result(a, run_in_pieces(model, dam, control, 4));
}

// A steady feed: the inlet is topped up to h after every sample and grains past the dam
// leave, so the gauge still sees the stream long after a single release would have passed.
TEST(SlurryRun, DamFeedKeepsTheStreamFlowing) {
  const ModelParams model = slurry_model();
  InclineDamParams dam = small_dam();
  dam.H_over_h = 0.5;
  const SlurryControl control = dam_control(0.8);
  const auto run = [&](double feed) {
    dam.feed_length = feed;
    SlurryRun r(model, dam, control);
    while (!r.advance(10)) {
    }
    return r.result();
  };
  const SlurryResult once = run(0), fed = run(0.04);
  const std::size_t released = incline_dam_state(model, dam).n_agents;
  EXPECT_GT(static_cast<std::size_t>(fed.grains), 0u);
  double last_fed = 0, last_once = 0;  // the gauge's Fr over the last quarter
  for (std::size_t k = 3 * fed.series.size() / 4; k < fed.series.size(); ++k) {
    last_fed += fed.series[k].froude;
    last_once += once.series[k].froude;
  }
  EXPECT_GT(last_fed, 0.0);
  EXPECT_GT(last_fed, 2 * last_once);
  const ParticleState& s = fed.final_state;
  for (std::size_t k = 0; k < s.n_agents; ++k)
    EXPECT_LE(s.r[k].x(), dam.dam_position() + 2 * model.d) << "grain " << k;
  // The inlet (40% of the release, 28 lattice sites) still holds grains: topped up, though
  // the grains accelerating out of it leave it looser than the lattice.
  int inlet = 0;
  for (std::size_t k = 0; k < s.n_agents; ++k) inlet += s.r[k].x() < dam.feed_length;
  EXPECT_GT(inlet, static_cast<int>(released) / 8);
  // Resumed mid-run, a fed run continues bit for bit.
  dam.feed_length = 0.04;
  expect_same_result(fed, run_in_pieces(model, dam, control, 13));
}

}  // namespace
