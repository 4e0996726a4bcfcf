#include "sweep/orchestrator/config/parameter_table.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::orchestrator {
namespace {

using engine::SimulationParams;
using nlohmann::json;

// Accessors for a field of the model, of the arena or of the simulation itself.
template <typename T>
Parameter model_field(T engine::ModelParams::*field) {
  Parameter p;
  p.get = [field](const SimulationParams& s) { return json(s.model.*field); };
  p.set = [field](SimulationParams& s, const json& v) { s.model.*field = v.get<T>(); };
  p.canonical = p.get;
  return p;
}
template <typename T>
Parameter arena_field(T engine::ArenaParams::*field) {
  Parameter p;
  p.get = [field](const SimulationParams& s) { return json(s.arena.*field); };
  p.set = [field](SimulationParams& s, const json& v) { s.arena.*field = v.get<T>(); };
  p.canonical = p.get;
  return p;
}
template <typename T>
Parameter sim_field(T SimulationParams::*field) {
  Parameter p;
  p.get = [field](const SimulationParams& s) { return json(s.*field); };
  p.set = [field](SimulationParams& s, const json& v) { s.*field = v.get<T>(); };
  p.canonical = p.get;
  return p;
}

// A slurry run has no arena: R is the drum's radius (none on the incline).
ColumnValue radius(const RunConfig& c) {
  if (const std::optional<double> R = c.radius()) return *R;
  return std::monostate{};
}

std::vector<Parameter> build_table() {
  std::vector<Parameter> t;
  const auto add = [&t](Parameter p, std::string name, std::string unit, std::string allowed) {
    p.name = std::move(name);
    p.unit = std::move(unit);
    p.allowed = std::move(allowed);
    t.push_back(std::move(p));
    return &t.back();
  };
  const auto model_column = [](double engine::ModelParams::*field) {
    return [field](const RunConfig& c) -> ColumnValue { return c.sim.model.*field; };
  };
  // The force law (thesis eq. 2.1-2.4): grid axes, stored, shared with slurry runs.
  struct Law {
    const char* name;
    double engine::ModelParams::*field;
    const char* unit;
    const char* allowed;
    bool chainable;
  };
  for (const Law& law : {Law{"d", &engine::ModelParams::d, "m", "> 0", false},
                         Law{"m", &engine::ModelParams::m, "kg", "> 0", true},
                         Law{"kn", &engine::ModelParams::kn, "N/m", "> 0", true},
                         Law{"alpha", &engine::ModelParams::alpha, "1/s", ">= 0", true},
                         Law{"beta", &engine::ModelParams::beta, "m/s^2", ">= 0", true},
                         Law{"Cv", &engine::ModelParams::Cv, "Pa s", ">= 0", true},
                         Law{"eta", &engine::ModelParams::eta, "", "in [0, 700]", true}}) {
    Parameter* p = add(model_field(law.field), law.name, law.unit, law.allowed);
    p->stored = p->axis = p->slurry = true;
    p->chainable = law.chainable;
    p->column = model_column(law.field);
  }
  {
    Parameter* h = add(model_field(&engine::ModelParams::h), "h", "m", ">= d");
    h->per_d = "h_over_d";
    h->default_scales_with_d = true;
    h->stored = h->axis = h->chainable = h->slurry = true;
    h->column = model_column(&engine::ModelParams::h);
  }
  {
    Parameter* w = add(model_field(&engine::ModelParams::walls_in_average), "walls_in_average", "",
                       "true or false");
    w->type = ParameterType::boolean;
    w->slurry = true;
  }
  // The grain contact law beyond the thesis (slurries only, off by default): left out of
  // the canonical JSON at the values that switch it off, so that such runs keep their ids.
  for (const Law& law :
       {Law{"restitution", &engine::ModelParams::restitution, "", "in (0, 1]", false},
        Law{"friction", &engine::ModelParams::friction, "", ">= 0", false},
        Law{"wall_friction", &engine::ModelParams::wall_friction, "",
            ">= 0, or < 0 for friction's value", false},
        Law{"kt_over_kn", &engine::ModelParams::kt_over_kn, "", "in (0, 10]", false}}) {
    Parameter* p = add(model_field(law.field), law.name, law.unit, law.allowed);
    p->axis = p->slurry = true;
    p->crowd = false;
    const double off = engine::ModelParams{}.*law.field;
    const bool spring = law.field == &engine::ModelParams::kt_over_kn;
    p->canonical = [field = law.field, off, spring](const SimulationParams& s) {
      // kt matters only with friction; the others only away from their default.
      const bool used =
          spring ? s.model.friction > 0 || s.model.wall_friction > 0 : s.model.*field != off;
      return used ? json(s.model.*field) : json();
    };
  }
  {
    Parameter g;
    g.get = [](const SimulationParams& s) { return json{s.model.gx, s.model.gy}; };
    g.set = [](SimulationParams& s, const json& v) {
      s.model.gx = v[0].get<double>();
      s.model.gy = v[1].get<double>();
    };
    g.canonical = g.get;
    Parameter* p = add(std::move(g), "g", "m/s^2", "[gx, gy], finite");
    p->type = ParameterType::vector2;
    p->slurry = true;
  }
  {
    Parameter* R = add(arena_field(&engine::ArenaParams::R), "R", "m", "> 0 and >= d");
    R->per_d = "R_over_d";
    R->per_d_column = "R_over_d";
    R->stored = R->axis = true;
    R->column = radius;
  }
  {
    Parameter* N = add(arena_field(&engine::ArenaParams::N), "N", "agents", ">= 1");
    N->type = ParameterType::whole;
    N->min_whole = 1;
    N->max_whole = INT32_MAX;
    N->exclusive_with = "density";
    N->stored = N->axis = true;
    N->canonical = [](const SimulationParams& s) { return json(s.arena.agent_count()); };
    N->column = [](const RunConfig& c) -> ColumnValue { return std::int64_t{c.particle_count()}; };
  }
  {
    Parameter* rho = add(arena_field(&engine::ArenaParams::density), "density", "agents/m^2",
                         "> 0 (used when N is not given)");
    rho->stored = rho->axis = true;
    rho->canonical = [](const SimulationParams&) { return json(); };  // resolved into N
    rho->column = [](const RunConfig& c) -> ColumnValue {
      if (c.is_slurry()) return std::monostate{};
      const engine::ArenaParams& a = c.sim.arena;
      return a.N == 0 ? a.density : a.agent_count() / (M_PI * a.R * a.R);
    };
  }
  {
    Parameter* w = add(arena_field(&engine::ArenaParams::wall_spacing), "wall_spacing", "m",
                       "in (0, d], or 0 for d/2");
    w->axis = true;
    w->set = [](SimulationParams& s, const json& v) { s.arena.wall_spacing = v.get<double>(); };
    w->canonical = [](const SimulationParams& s) {
      return json(s.arena.wall_spacing > 0 ? s.arena.wall_spacing : s.model.d / 2);
    };
  }
  add(arena_field(&engine::ArenaParams::v0), "v0", "m/s", ">= 0")->axis = true;
  {
    Parameter* seed = add(arena_field(&engine::ArenaParams::seed), "seed", "", ">= 0");
    seed->type = ParameterType::whole;
    seed->min_whole = 0;
    seed->max_whole = kMaxSeed;  // every seed exact as a double, in JSON and in SQLite
    seed->stored = true;
    seed->column = [](const RunConfig& c) -> ColumnValue {
      return static_cast<std::int64_t>(c.seed());
    };
  }
  // Run numerics: they change the trajectory, not the model.
  {
    Parameter* dt = add(sim_field(&SimulationParams::dt), "dt", "s",
                        "> 0 and <= t_contact/10 (absent: t_contact / dt_per_contact)");
    dt->positive_when_given = true;
    dt->exclusive_with = "dt_per_contact";
    dt->stored = dt->axis = dt->chainable = true;
    dt->canonical = [](const SimulationParams& s) { return json(s.time_step()); };
    dt->column = [](const RunConfig& c) -> ColumnValue { return c.sim.time_step(); };
  }
  {
    Parameter* per =
        add(sim_field(&SimulationParams::dt_per_contact), "dt_per_contact", "", ">= 10");
    per->axis = per->chainable = true;
    per->canonical = [](const SimulationParams&) { return json(); };  // resolved into dt
  }
  {
    Parameter* skin = add(sim_field(&SimulationParams::skin), "skin", "m", "in (0, h]");
    skin->axis = skin->chainable = true;
  }
  {
    Parameter* ci = add(sim_field(&SimulationParams::crowd_interval), "crowd_interval", "steps",
                        "in [1, " + std::to_string(engine::kMaxCrowdInterval) + "]");
    ci->type = ParameterType::whole;
    ci->min_whole = 1;
    ci->max_whole = engine::kMaxCrowdInterval;
    ci->stored = ci->axis = ci->chainable = true;
    // Only when not 1, so that the ids of runs with v_c refreshed every step stay as they are.
    ci->canonical = [](const SimulationParams& s) {
      return s.crowd_interval == 1 ? json() : json(s.crowd_interval);
    };
    ci->column = [](const RunConfig& c) -> ColumnValue {
      // NULL for a slurry on the exact engine (slurry runs had no second clock before).
      if (c.is_slurry() && c.crowd_interval() == 1) return std::monostate{};
      return std::int64_t{c.crowd_interval()};
    };
  }
  return t;
}

template <typename T>
RunControlParameter control_field(T engine::RunControl::*field) {
  RunControlParameter p;
  p.get = [field](const engine::RunControl& c) { return json(c.*field); };
  p.set = [field](engine::RunControl& c, const json& v) { c.*field = v.get<T>(); };
  p.canonical = p.get;
  return p;
}
RunControlParameter steady_field(double engine::SteadyStateRule::*field) {
  RunControlParameter p;
  p.group = "steady_state";
  p.get = [field](const engine::RunControl& c) { return json(c.steady.*field); };
  p.set = [field](engine::RunControl& c, const json& v) { c.steady.*field = v.get<double>(); };
  p.canonical = p.get;
  return p;
}

std::vector<RunControlParameter> build_run_control_table() {
  std::vector<RunControlParameter> t;
  const auto add = [&t](RunControlParameter p, std::string key, std::string unit,
                        std::string allowed) {
    p.key = std::move(key);
    p.path = p.group.empty() ? p.key : p.group + "/" + p.key;
    p.engine_name = (p.group.empty() ? "run." : "steady.") + p.key;
    p.unit = std::move(unit);
    p.allowed = std::move(allowed);
    t.push_back(std::move(p));
    return &t.back();
  };
  // Counts of bins and frames: bounded, so that a typo cannot ask for gigabytes per run.
  const auto whole = [](RunControlParameter* p, std::int64_t min, std::int64_t max) {
    p->type = ParameterType::whole;
    p->min_whole = min;
    p->max_whole = max;
  };
  using engine::RunControl;
  using engine::SteadyStateRule;
  add(control_field(&RunControl::sample_interval), "sample_interval", "s", "> 0 s");
  add(steady_field(&SteadyStateRule::min_time), "min_time", "s", ">= 0 s");
  add(steady_field(&SteadyStateRule::window), "window", "s", ">= 4 sample intervals");
  add(steady_field(&SteadyStateRule::z), "z", "", "> 0");
  add(steady_field(&SteadyStateRule::abs_tol), "abs_tol", "U", ">= 0");
  add(steady_field(&SteadyStateRule::max_time), "max_time", "s", ">= min_time");
  {
    RunControlParameter* eq =
        add(control_field(&RunControl::equilibration_time), "equilibration_time", "s", ">= 0 s");
    // Only a run that does not wait for a steady state equilibrates for a fixed time.
    eq->canonical = [](const RunControl& c) {
      return json(c.wait_for_steady ? 0.0 : c.equilibration_time);
    };
  }
  add(control_field(&RunControl::measurement_time), "measurement_time", "s", ">= sample_interval");
  whole(add(control_field(&RunControl::profile_bins), "profile_bins", "bins",
            "a whole number in [1, " + std::to_string(kMaxBins) + "]"),
        1, kMaxBins);
  whole(add(control_field(&RunControl::histogram_bins), "histogram_bins", "bins",
            "a whole number in [1, " + std::to_string(kMaxBins) + "]"),
        1, kMaxBins);
  add(control_field(&RunControl::histogram_range), "histogram_range", "U", "> 0");
  whole(add(control_field(&RunControl::msd_frames), "msd_frames", "frames",
            "a whole number in [2, " + std::to_string(kMaxMsdFrames) + "]"),
        2, kMaxMsdFrames);
  // Frames change no result; left out at 0 so that runs without them keep their ids.
  add(control_field(&RunControl::frame_interval), "frame_interval", "s", ">= 0 s (0: no frames)")
      ->canonical = [](const RunControl& c) {
    return c.frame_interval == 0 ? json() : json(c.frame_interval);
  };
  return t;
}

template <typename T>
SlurryControlParameter slurry_field(T engine::SlurryControl::*field) {
  SlurryControlParameter p;
  p.get = [field](const engine::SlurryControl& c) { return json(c.*field); };
  p.set = [field](engine::SlurryControl& c, const json& v) { c.*field = v.get<T>(); };
  p.canonical = [field](const RunConfig& config) { return json(config.slurry()->control.*field); };
  return p;
}

std::vector<SlurryControlParameter> build_slurry_control_table() {
  std::vector<SlurryControlParameter> t;
  const auto add = [&t](SlurryControlParameter p, std::string key, std::string unit,
                        std::string allowed, std::string scenario = "") {
    p.key = std::move(key);
    p.unit = std::move(unit);
    p.allowed = std::move(allowed);
    p.scenario = std::move(scenario);
    t.push_back(std::move(p));
    return &t.back();
  };
  const auto whole = [](SlurryControlParameter* p, std::int64_t min) {
    p->type = ParameterType::whole;
    p->min_whole = min;
  };
  using engine::SlurryControl;
  {
    SlurryControlParameter* dt =
        add(slurry_field(&SlurryControl::dt), "dt", "s",
            "<= t_contact/10");  // and > 0 when given; absent: t_contact / dt_per_contact
    dt->positive_when_given = true;
    dt->exclusive_with = "dt_per_contact";
    dt->canonical = [](const RunConfig& c) { return json(c.sim.time_step()); };
  }
  add(slurry_field(&SlurryControl::dt_per_contact), "dt_per_contact", "", ">= 10")->canonical =
      [](const RunConfig&) { return json(); };  // resolved into dt
  // The incline's windows in seconds.
  const std::string dam = "incline_dam", drum = "drum";
  add(slurry_field(&SlurryControl::equilibration_time), "equilibration_time", "s", ">= 0 s", dam);
  add(slurry_field(&SlurryControl::measurement_time), "measurement_time", "s", ">= sample_interval",
      dam);
  add(slurry_field(&SlurryControl::sample_interval), "sample_interval", "s", ">= dt", dam);
  whole(
      add(slurry_field(&SlurryControl::surface_bins), "surface_bins", "bins", "in [2, 10000]", dam),
      1);
  // A drum's in turns: its steady-state rule (engine::DrumSteadyRule), then the window.
  add(slurry_field(&SlurryControl::steady_state), "steady_state", "", "true or false", drum)->type =
      ParameterType::boolean;
  const auto steady = [](double engine::DrumSteadyRule::*field) {
    SlurryControlParameter p;
    p.get = [field](const SlurryControl& c) { return json(c.steady.*field); };
    p.set = [field](SlurryControl& c, const json& v) { c.steady.*field = v.get<double>(); };
    // Only while the run waits for its steady state (min_turns is its equilibration else).
    p.canonical = [field](const RunConfig& c) {
      const SlurryControl& control = c.slurry()->control;
      return control.steady_state || field == &engine::DrumSteadyRule::min_turns
                 ? json(control.steady.*field)
                 : json();
    };
    return p;
  };
  add(steady(&engine::DrumSteadyRule::min_turns), "min_turns", "turns", ">= 0 turns", drum);
  add(steady(&engine::DrumSteadyRule::window_turns), "window_turns", "turns", "> 0 turns", drum);
  add(steady(&engine::DrumSteadyRule::z), "steady_z", "", "> 0", drum);
  add(steady(&engine::DrumSteadyRule::abs_tol), "steady_abs_tol", "", ">= 0", drum);
  add(steady(&engine::DrumSteadyRule::max_turns), "max_turns", "turns", ">= min_turns", drum);
  add(slurry_field(&SlurryControl::measurement_turns), "measurement_turns", "turns", ">= 1", drum);
  whole(add(slurry_field(&SlurryControl::samples_per_turn), "samples_per_turn", "samples",
            "in [20, 100000]", drum),
        1);
  whole(add(slurry_field(&SlurryControl::delta_blocks), "delta_blocks", "blocks", "in [1, 1000]",
            drum),
        1);
  whole(add(slurry_field(&SlurryControl::depth_bins), "depth_bins", "bins", "in [2, 10000]", drum),
        1);
  // The second clock, opt-in for slurries: left out at 1 so that exact runs keep their ids.
  {
    SlurryControlParameter* k =
        add(slurry_field(&SlurryControl::crowd_interval), "crowd_interval", "steps",
            "a whole number in [1, " + std::to_string(engine::kMaxCrowdInterval) + "]");
    whole(k, 1);
    k->max_whole = engine::kMaxCrowdInterval;
    k->canonical = [](const RunConfig& c) {
      const int interval = c.slurry()->control.crowd_interval;
      return interval == 1 ? json() : json(interval);
    };
  }
  // Frames change no result; left out at 0 so that runs without them keep their ids.
  add(slurry_field(&SlurryControl::frame_interval), "frame_interval", "s", ">= 0 s (0: no frames)")
      ->canonical = [](const RunConfig& c) {
    const double interval = c.slurry()->control.frame_interval;
    return interval == 0 ? json() : json(interval);
  };
  // A key of one scenario kind is in that kind's canonical JSON only.
  for (SlurryControlParameter& p : t) {
    if (p.scenario.empty()) continue;
    const auto field = p.canonical;
    const ScenarioKind kind = *scenario_kind_named(p.scenario);
    p.canonical = [field, kind](const RunConfig& c) {
      return c.kind() == kind ? field(c) : json();
    };
  }
  return t;
}

template <typename Scenario, typename T>
ScenarioParameter<Scenario> scenario_field(T Scenario::*field, std::string key, std::string unit,
                                           std::string allowed) {
  ScenarioParameter<Scenario> p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.allowed = std::move(allowed);
  if constexpr (std::is_integral_v<T>) {
    p.type = ParameterType::whole;
    p.max_whole = std::is_same_v<T, int> ? INT32_MAX : INT64_MAX;
    if (p.key == "seed") p.max_whole = kMaxSeed;
  }
  p.get = [field](const Scenario& s) { return json(s.*field); };
  p.set = [field](Scenario& s, const json& v) { s.*field = v.get<T>(); };
  p.canonical = [field](const Scenario& s, const engine::ModelParams&) { return json(s.*field); };
  return p;
}

// wall_spacing 0 means d (engine::slurry_wall_spacing); the canonical JSON holds the
// spacing the run uses.
template <typename Scenario>
ScenarioParameter<Scenario> wall_spacing_of() {
  ScenarioParameter<Scenario> w =
      scenario_field(&Scenario::wall_spacing, "wall_spacing", "m", "in (0, d");
  w.canonical = [](const Scenario& s, const engine::ModelParams& m) {
    return json(s.wall_spacing > 0 ? s.wall_spacing : engine::slurry_wall_spacing(m));
  };
  return w;
}

std::vector<ScenarioParameter<engine::DrumParams>> build_drum_table() {
  using engine::DrumParams;
  std::vector<ScenarioParameter<DrumParams>> t;
  t.push_back(scenario_field(&DrumParams::D, "D", "m", ">= 10 d"));
  t.push_back(scenario_field(&DrumParams::fill, "fill", "", "in (0, 0.9]"));
  t.push_back(scenario_field(&DrumParams::packing, "packing", "", "in (0, "));
  ScenarioParameter<DrumParams> N = scenario_field(&DrumParams::N, "N", "grains", ">= 1");
  N.min_whole = 1;
  N.canonical = [](const DrumParams& d, const engine::ModelParams& m) {
    return json(d.grain_count(m));
  };
  t.push_back(std::move(N));
  // The speed as given (rpm or Fr): either parses back to the same omega.
  ScenarioParameter<DrumParams> rpm =
      scenario_field(&DrumParams::rpm, "rpm", "rev/min", "in [0, 600] rev/min");
  rpm.positive_when_given = true;
  rpm.exclusive_with = "Fr";
  rpm.canonical = [](const DrumParams& d, const engine::ModelParams&) {
    return d.rpm > 0 ? json(d.rpm) : json();
  };
  t.push_back(std::move(rpm));
  ScenarioParameter<DrumParams> Fr = scenario_field(&DrumParams::Fr, "Fr", "", "in [0, 50]");
  Fr.positive_when_given = true;
  Fr.canonical = [](const DrumParams& d, const engine::ModelParams&) {
    return d.rpm > 0 ? json() : json(d.Fr);
  };
  t.push_back(std::move(Fr));
  t.push_back(wall_spacing_of<DrumParams>());
  t.push_back(scenario_field(&DrumParams::seed, "seed", "", ">= 0"));
  return t;
}

std::vector<ScenarioParameter<engine::InclineDamParams>> build_incline_dam_table() {
  using engine::InclineDamParams;
  std::vector<ScenarioParameter<InclineDamParams>> t;
  t.push_back(scenario_field(&InclineDamParams::angle_deg, "angle_deg", "deg", "in [0, 90) deg"));
  t.push_back(scenario_field(&InclineDamParams::flow_height, "flow_height", "m", ">= 2 d"));
  t.push_back(scenario_field(&InclineDamParams::release_length, "release_length", "m", ">= 4 d"));
  t.push_back(scenario_field(&InclineDamParams::run_length, "run_length", "m", ">= 4 d"));
  t.push_back(scenario_field(&InclineDamParams::H_over_h, "H_over_h", "", "in (0, 10]"));
  t.push_back(scenario_field(&InclineDamParams::runout_length, "runout_length", "m", ">= 4 d"));
  t.push_back(wall_spacing_of<InclineDamParams>());
  t.push_back(scenario_field(&InclineDamParams::seed, "seed", "", ">= 0"));
  // Left out at 0 (one release, no feed).
  ScenarioParameter<InclineDamParams> feed =
      scenario_field(&InclineDamParams::feed_length, "feed_length", "m", "in [0, release_length");
  feed.canonical = [](const InclineDamParams& d, const engine::ModelParams&) {
    return d.feed_length > 0 ? json(d.feed_length) : json();
  };
  t.push_back(std::move(feed));
  return t;
}

}  // namespace

const std::vector<ScenarioParameter<engine::DrumParams>>& drum_table() {
  static const std::vector<ScenarioParameter<engine::DrumParams>> table = build_drum_table();
  return table;
}

const std::vector<ScenarioParameter<engine::InclineDamParams>>& incline_dam_table() {
  static const std::vector<ScenarioParameter<engine::InclineDamParams>> table =
      build_incline_dam_table();
  return table;
}

const std::vector<SlurryControlParameter>& slurry_control_table() {
  static const std::vector<SlurryControlParameter> table = build_slurry_control_table();
  return table;
}

const std::vector<Parameter>& parameter_table() {
  static const std::vector<Parameter> table = build_table();
  return table;
}

const Parameter* find_parameter(const std::string& key) {
  for (const Parameter& p : parameter_table())
    if (p.name == key || (!p.per_d.empty() && p.per_d == key)) return &p;
  return nullptr;
}

std::vector<std::string> parameter_keys(const std::function<bool(const Parameter&)>& keep) {
  std::vector<std::string> keys;
  for (const Parameter& p : parameter_table()) {
    if (!keep(p)) continue;
    keys.push_back(p.name);
    if (!p.per_d.empty()) keys.push_back(p.per_d);
  }
  return keys;
}

std::string alternative_parameter_key(const std::string& key) {
  for (const Parameter& p : parameter_table()) {
    if (!p.per_d.empty() && key == p.name) return p.per_d;
    if (!p.per_d.empty() && key == p.per_d) return p.name;
    if (!p.exclusive_with.empty() && key == p.name) return p.exclusive_with;
    if (!p.exclusive_with.empty() && key == p.exclusive_with) return p.name;
  }
  return "";
}

std::vector<std::pair<std::string, ColumnValue>> parameter_columns(const RunConfig& config) {
  std::vector<std::pair<std::string, ColumnValue>> columns;
  for (const Parameter& p : parameter_table()) {
    if (!p.stored) continue;
    const ColumnValue value = p.column(config);
    columns.emplace_back(p.name, value);
    if (!p.per_d_column.empty()) {
      const double* x = std::get_if<double>(&value);
      columns.emplace_back(
          p.per_d_column, x ? ColumnValue(*x / config.sim.model.d) : ColumnValue(std::monostate{}));
    }
  }
  return columns;
}

const std::vector<RunControlParameter>& run_control_table() {
  static const std::vector<RunControlParameter> table = build_run_control_table();
  return table;
}

std::vector<std::string> run_control_keys(const std::string& group) {
  std::vector<std::string> keys;
  for (const RunControlParameter& p : run_control_table()) {
    const std::string key = group.empty() && !p.group.empty() ? p.group : p.key;
    if (!group.empty() && p.group != group) continue;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

const RunControlParameter* find_run_control_parameter(const std::string& engine_name) {
  for (const RunControlParameter& p : run_control_table())
    if (p.engine_name == engine_name) return &p;
  return nullptr;
}

std::vector<std::string> parameter_column_names() {
  std::vector<std::string> names;
  for (const Parameter& p : parameter_table()) {
    if (!p.stored) continue;
    names.push_back(p.name);
    if (!p.per_d_column.empty()) names.push_back(p.per_d_column);
  }
  return names;
}

}  // namespace sweep::orchestrator
