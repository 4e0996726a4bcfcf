#include "sweep/orchestrator/config/parameter_schema.hpp"

#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <utility>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::orchestrator {
namespace {

// Bounds: the engine's validate() (engine/src/parameters.cpp, run_protocol.cpp,
// slurry_scenarios.cpp, slurry_run.cpp) and the parser's for keys given explicitly.
KeySchema above(double lo, std::string description) {  // > lo
  KeySchema k;
  k.description = std::move(description);
  k.minimum = lo;
  k.exclusive_minimum = true;
  return k;
}
KeySchema at_least(double lo, std::string description) {  // >= lo
  KeySchema k;
  k.description = std::move(description);
  k.minimum = lo;
  return k;
}
KeySchema within(double lo, bool open_lo, double hi, bool open_hi, std::string description) {
  KeySchema k;
  k.description = std::move(description);
  k.minimum = lo;
  k.exclusive_minimum = open_lo;
  k.maximum = hi;
  k.exclusive_maximum = open_hi;
  return k;
}
KeySchema words(std::string description) {  // no number bound (booleans, vectors)
  KeySchema k;
  k.description = std::move(description);
  return k;
}

KeySchema relative(KeySchema k, std::vector<std::pair<std::string, std::string>> bounds) {
  k.relative = std::move(bounds);
  return k;
}

using Block = std::map<std::string, KeySchema>;

// The engine's relative bounds (parameters.cpp, run_protocol.cpp, slurry_run.cpp,
// slurry_scenarios.cpp), as relative() expressions. A count rounded by lround (agents from
// density, grains from fill) is >= 1 from x = 0.5 on, and at most c while x < floor(c) + 0.5.
void add_relative_bounds(std::map<std::string, Block>& b) {
  const auto add = [&](const std::string& block, const std::string& key,
                       std::vector<std::pair<std::string, std::string>> bounds) {
    KeySchema& k = b.at(block).at(key);
    k = relative(k, std::move(bounds));
  };
  add("model", "h", {{"minimum", "d"}});
  add("model", "R", {{"minimum", "d"}});
  add("model", "N", {{"maximum", "0.9 * R**2 / (d / 2)**2"}});
  add("model", "density",
      {{"minimum", "0.5 / (pi * R**2)"},
       {"exclusiveMaximum", "(floor(0.9 * R**2 / (d / 2)**2) + 0.5) / (pi * R**2)"}});
  add("model", "wall_spacing", {{"maximum", "d"}});
  add("model", "dt", {{"maximum", "t_contact / 10"}});
  add("model", "skin", {{"maximum", "h"}});
  add("run", "measurement_time", {{"minimum", "sample_interval"}});
  add("steady_state", "window", {{"minimum", "4 * run.sample_interval"}});
  add("steady_state", "max_time", {{"minimum", "min_time"}});
  add("slurry_run", "dt", {{"maximum", "t_contact / 10"}});
  add("slurry_run", "sample_interval", {{"minimum", "time_step"}});
  add("slurry_run", "measurement_time", {{"minimum", "sample_interval"}});
  add("slurry_run", "window_turns", {{"minimum", "4 / samples_per_turn"}});
  add("slurry_run", "max_turns", {{"minimum", "min_turns"}});
  // The hold k dt at most kMaxHoldOverRelaxation of m/(Cv d); k = 1 always (slurry_run.cpp).
  add("slurry_run", "crowd_interval",
      {{"maximum", std::to_string(engine::kMaxCrowdInterval) +
                       " if model.Cv == 0 else max(1, floor(" +
                       nlohmann::json(engine::kMaxHoldOverRelaxation).dump() +
                       " * model.m / (model.Cv * model.d) / time_step))"}});
  add("drum", "D", {{"minimum", "10 * model.d"}});
  add("drum", "fill",
      {{"minimum", "0.5 * model.d**2 / (packing * D**2)"},
       {"exclusiveMaximum",
        "(floor(0.72 * D**2 / model.d**2) + 0.5) * model.d**2 / (packing * D**2)"}});
  add("drum", "N", {{"maximum", "0.72 * D**2 / model.d**2"}});
  add("drum", "wall_spacing", {{"maximum", "model.d"}});
  add("incline_dam", "flow_height", {{"minimum", "2 * model.d"}});
  for (const char* key : {"release_length", "run_length", "runout_length"})
    add("incline_dam", key, {{"minimum", "4 * model.d"}});
  add("incline_dam", "H_over_h", {{"minimum", "model.d / flow_height"}});
  add("incline_dam", "wall_spacing", {{"maximum", "model.d"}});
  add("incline_dam", "feed_length", {{"maximum", "release_length"}});
}

std::map<std::string, Block> build() {
  std::map<std::string, Block> b;
  b["model"] = {
      {"d", above(0, "diameter of agents, grains and wall particles")},
      {"m", above(0, "mass of a particle; wall particles weigh m in the crowd average")},
      {"kn", above(0, "contact stiffness")},
      {"alpha", at_least(0, "loss of thrust with speed")},
      {"beta", at_least(0, "thrust per unit mass")},
      {"Cv", at_least(0, "coordination (crowd) or fluid (slurry) coefficient; Cv d is in kg/s")},
      {"eta", within(0, false, 700, false, "exponent of the Gaussian weight of the average")},
      {"h", above(0, "radius of the crowd average")},
      {"h_over_d", at_least(1, "radius of the crowd average in units of d (h = h_over_d d)")},
      {"walls_in_average", words("whether wall particles enter the crowd average v_c")},
      {"g", words("body force per unit mass [gx, gy]")},
      {"R", above(0, "radius of the arena's free disk")},
      {"R_over_d", at_least(1, "radius of the arena's free disk in units of d (R = R_over_d d)")},
      {"N", at_least(1, "number of agents (instead of density)")},
      {"density", above(0, "number density of agents")},
      {"wall_spacing", at_least(0, "largest centre spacing of wall particles")},
      {"v0", at_least(0, "initial speed of every agent")},
      {"seed", at_least(0, "seed of the initial positions and directions")},
      {"dt", above(0, "time step; t_contact = pi sqrt(m/(2 kn))")},
      {"dt_per_contact", at_least(10, "time steps per contact time, when dt is not given")},
      {"skin", above(0, "cell-list skin")},
      {"restitution",
       within(0, true, 1, false, "coefficient of restitution of a grain contact (slurry)")},
      {"friction", at_least(0, "Coulomb friction coefficient mu of grain contacts (slurry)")},
      {"wall_friction",
       at_least(
           -1, "friction coefficient of wall contacts; in [-1, 0): the grains' friction (slurry)")},
      {"kt_over_kn",
       within(0, true, 10, false, "tangential over normal contact stiffness (slurry)")},
      {"crowd_interval",
       within(1, false, engine::kMaxCrowdInterval, false,
              "steps between refreshes of the crowd average v_c (docs/model.md, \"Two clocks\")")},
  };
  b["run"] = {
      {"sample_interval", above(0, "time between samples of the observables")},
      {"equilibration_time",
       at_least(0, "time run before measuring, when not waiting for a steady state")},
      {"measurement_time", above(0, "time measured after equilibration")},
      {"profile_bins", at_least(1, "radial bins of the profiles")},
      {"histogram_bins", at_least(1, "bins of the speed histograms")},
      {"histogram_range", above(0, "upper end of the speed histograms, in units of U")},
      {"msd_frames", at_least(2, "frames kept for the mean squared displacement")},
      {"frame_interval", at_least(0, "time between stored trajectory frames")},
  };
  b["steady_state"] = {
      {"min_time", at_least(0, "time before the steady-state rule is first tried")},
      {"window", above(0, "length of the windows compared")},
      {"z", above(0, "how many standard errors the windows' means may differ")},
      {"abs_tol", at_least(0, "difference of the windows' means always accepted, in units of U")},
      {"max_time", at_least(0, "time after which the run measures anyway")},
  };
  b["slurry_run"] = {
      {"dt", above(0, "time step, > 0 when given (absent: t_contact / dt_per_contact)")},
      {"dt_per_contact", at_least(10, "time steps per contact time, when dt is not given")},
      {"equilibration_time", at_least(0, "time run before measuring")},
      {"measurement_time", above(0, "time measured after equilibration")},
      {"sample_interval", above(0, "time between samples")},
      {"depth_bins", within(2, false, 10000, false, "bins of the drum's depth profiles")},
      {"surface_bins", within(2, false, 10000, false, "bins of the dam's free-surface profile")},
      {"frame_interval", at_least(0, "time between stored trajectory frames")},
      {"crowd_interval",
       within(1, false, engine::kMaxCrowdInterval, false,
              "steps between refreshes of the fluid velocity v_c (docs/model.md, \"Two clocks\"); "
              "1 with damped or frictional grains")},
      {"delta_blocks",
       within(1, false, 1000, false, "blocks of the window for the error of delta")},
      {"samples_per_turn",
       at_least(20, "samples per drum turn (at most 100000, and one per time step)")},
      {"min_turns", at_least(0, "turns before the drum's steady-state test is first tried")},
      {"max_turns", at_least(0, "turns after which the drum measures anyway")},
      {"window_turns",
       above(0, "length of the windows the drum's steady-state test compares, in turns")},
      {"measurement_turns", at_least(1, "turns measured after the bed is steady")},
      {"steady_z", above(0, "how many standard errors the drum's windows may differ")},
      {"steady_abs_tol", at_least(0, "difference of the drum's windows always accepted")},
      {"steady_state", words("whether the drum waits for a steady bed before measuring")},
  };
  KeySchema packing = within(0, true, std::numbers::pi / (2 * std::numbers::sqrt3), false,
                             "area fraction of the settled bed, to turn fill into grains");
  packing.range = "in (0, pi/(2 sqrt 3) = 0.9069] (hexagonal packing)";
  KeySchema wall_spacing = at_least(0, "largest centre spacing of wall particles");
  wall_spacing.range = "in (0, d], or 0 for d/2";
  b["drum"] = {
      {"D", above(0, "inner diameter of the drum")},
      {"fill", within(0, true, 0.9, false, "fraction of the drum's area the settled bed fills")},
      {"packing", packing},
      {"N", at_least(1, "grains, instead of fill")},
      {"rpm", within(0, true, 600, false, "drum speed (or Fr)")},
      {"Fr", within(0, true, 50, false, "Froude number omega^2 (D/2)/|g| (or rpm)")},
      {"wall_spacing", wall_spacing},
      {"seed", at_least(0, "seed of the initial placement")},
  };
  b["incline_dam"] = {
      {"angle_deg", within(0, false, 90, true, "incline angle")},
      {"flow_height", above(0, "height h of the released layer")},
      {"release_length", above(0, "length of the layer along the incline")},
      {"run_length", above(0, "distance from the layer's front to the dam")},
      {"H_over_h", within(0, true, 10, false, "dam height over h")},
      {"runout_length", above(0, "floor beyond the dam, closed by an end wall")},
      {"feed_length",
       at_least(0, "upstream part of the layer kept topped up to h (0: one release)")},
      {"wall_spacing", wall_spacing},
      {"seed", at_least(0, "seed of the initial placement")},
  };
  add_relative_bounds(b);
  return b;
}

const std::map<std::string, Block>& blocks() {
  static const std::map<std::string, Block> table = build();
  return table;
}

}  // namespace

const KeySchema* key_schema(const std::string& block, const std::string& key) {
  const auto b = blocks().find(block);
  if (b == blocks().end()) return nullptr;
  const auto k = b->second.find(key);
  return k == b->second.end() ? nullptr : &k->second;
}

const std::vector<std::string>& key_schema_blocks() {
  static const std::vector<std::string> names = {"model",      "run",  "steady_state",
                                                 "slurry_run", "drum", "incline_dam"};
  return names;
}

}  // namespace sweep::orchestrator
