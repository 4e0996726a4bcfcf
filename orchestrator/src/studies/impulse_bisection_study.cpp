#include "sweep/orchestrator/studies/impulse_bisection_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/config/value_list.hpp"
#include "sweep/orchestrator/studies/hysteresis_study.hpp"
#include "sweep/orchestrator/studies/study_size.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

double number_in(const json& object, const std::string& key, double fallback,
                 const std::string& file, const std::string& path) {
  if (!object.contains(key)) return fallback;
  const json& v = object.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    fail(file, path + "/" + key, "expected a number, got " + v.dump());
  return v.get<double>();
}

const json& object_at(const json& document, const std::string& key, const std::string& file) {
  const json& v = document.at(key);
  if (!v.is_object())
    fail(file, "/" + key,
         std::string("expected a JSON object, got ") + v.type_name() + " " + v.dump());
  return v;
}

std::string run_id_at(const json& base, const std::string& key, const std::string& file) {
  if (!base.contains(key)) return "";
  const json& v = base.at(key);
  const std::string id = v.is_string() ? v.get<std::string>() : "";
  const bool ok = id.size() == 16 && std::all_of(id.begin(), id.end(), [](char c) {
                    return std::isxdigit(static_cast<unsigned char>(c));
                  });
  if (!ok)
    fail(file, "/base/" + key,
         "= " + v.dump() +
             ": expected the run_id (16 hex digits) of a finished run; "
             "`sweep query \"SELECT run_id, study, Cv FROM runs\"` lists them");
  return v.get<std::string>();
}

ImpulseBisectionStudy::Mode parse_mode(const json& spec, const std::string& file,
                                       const std::string& path) {
  static const std::vector<std::string> names = {"dispersed", "stripe", "centre", "offcentre"};
  const json& name_value = spec.is_object() && spec.contains("mode") ? spec.at("mode") : spec;
  if (spec.is_object() && !spec.contains("mode"))
    fail(file, path + "/mode", "missing; allowed values: dispersed, stripe, centre, offcentre");
  const std::string name_path = spec.is_object() ? path + "/mode" : path;
  if (!name_value.is_string())
    fail(file, name_path,
         "expected a mode name or {\"mode\": ..., position}, got " + name_value.dump());
  const std::string name = name_value.get<std::string>();
  ImpulseBisectionStudy::Mode mode;
  try {
    mode.spec.mode = engine::impulse_mode_from_name(name);
  } catch (const std::invalid_argument&) {
    const std::string near = closest_key(name, names);
    fail(file, name_path,
         "unknown impulse mode \"" + name + "\"" +
             (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
             "; allowed values: dispersed, stripe, centre, offcentre");
  }
  mode.label = name;
  if (spec.is_object()) {
    std::vector<std::string> known = {"mode"};
    if (mode.spec.mode == engine::ImpulseMode::stripe) known.push_back("r0_over_R");
    if (mode.spec.mode == engine::ImpulseMode::offcentre) {
      known.push_back("x0_over_R");
      known.push_back("y0_over_R");
    }
    reject_unknown_keys(spec, known, file, path);
    mode.spec.r0_over_R = number_in(spec, "r0_over_R", mode.spec.r0_over_R, file, path);
    mode.spec.x0_over_R = number_in(spec, "x0_over_R", mode.spec.x0_over_R, file, path);
    mode.spec.y0_over_R = number_in(spec, "y0_over_R", mode.spec.y0_over_R, file, path);
  }
  if (mode.spec.mode == engine::ImpulseMode::stripe) {
    if (mode.spec.r0_over_R <= 0 || mode.spec.r0_over_R >= 1)
      fail(file, path + "/r0_over_R",
           "= " + format_value(mode.spec.r0_over_R) + ": must be in (0, 1)");
    mode.label += "(r0=" + format_value(mode.spec.r0_over_R) + ")";
  }
  if (mode.spec.mode == engine::ImpulseMode::offcentre) {
    if (std::hypot(mode.spec.x0_over_R, mode.spec.y0_over_R) >= 1)
      fail(file, path, "the pocket centre (x0_over_R, y0_over_R) must lie inside the arena");
    mode.label += "(x0=" + format_value(mode.spec.x0_over_R) +
                  ",y0=" + format_value(mode.spec.y0_over_R) + ")";
  }
  return mode;
}

std::string three_digits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", x);
  return text;
}

}  // namespace

const std::vector<std::string>& ImpulseBisectionStudy::keys() {
  static const std::vector<std::string> keys = {"Cv", "directions", "base",     "modes",
                                                "u",  "probe",      "fraction", "verify_bracket"};
  return keys;
}

RunConfig ImpulseBisectionStudy::base_config_at(double Cv, std::size_t seed_index,
                                                const std::string& path) const {
  const StudyDefinition& def = definition();
  std::vector<ModelOverride> overrides = seed_override(def, def.seeds[seed_index], seed_index);
  overrides.push_back({"Cv", Cv, path});
  return derive_config(def, overrides);
}

void ImpulseBisectionStudy::parse_Cv(const json& document, const std::string& file) {
  Cv_forward_ = Cv_backward_ = definition().base_config.sim.model.Cv;
  if (!document.contains("Cv")) return;
  const json& Cv = document.at("Cv");
  if (Cv.is_object()) {
    reject_unknown_keys(Cv, {"forward", "backward"}, file, "/Cv");
    // Each direction the study runs has its Cv given: a missing one would run at the
    // model's default in silence.
    for (const auto& [key, runs] :
         {std::pair{"forward", forward_}, std::pair{"backward", backward_}})
      if (runs && !Cv.contains(key))
        fail(file, std::string("/Cv/") + key,
             "missing: the study runs the " + std::string(key) +
                 " direction; give its Cv, or one number for both");
    Cv_forward_ = number_in(Cv, "forward", Cv_forward_, file, "/Cv");
    Cv_backward_ = number_in(Cv, "backward", Cv_backward_, file, "/Cv");
  } else if (Cv.is_number()) {
    Cv_forward_ = Cv_backward_ = Cv.get<double>();
  } else {
    fail(file, "/Cv",
         "expected one number (the Cv inside the hysteresis loop) or {\"forward\": Cv, "
         "\"backward\": Cv}, got " +
             Cv.dump());
  }
}

void ImpulseBisectionStudy::parse_base(const json& document, const std::string& file) {
  if (document.contains("base")) {
    const json& base = object_at(document, "base", file);
    reject_unknown_keys(base, {"forward_run", "backward_run", "backward_from_Cv"}, file, "/base");
    forward_run_ = run_id_at(base, "forward_run", file);
    backward_run_ = run_id_at(base, "backward_run", file);
    backward_from_Cv_ = number_in(base, "backward_from_Cv", 0, file, "/base");
    if (base.contains("backward_from_Cv") && !backward_run_.empty())
      fail(file, "/base/backward_from_Cv", "give either 'backward_run' or 'backward_from_Cv'");
  }
  if (!backward_ || !backward_run_.empty()) return;
  if (backward_from_Cv_ == 0)
    fail(file, "/base/backward_from_Cv",
         "missing: the backward direction starts from a rotary state, prepared at this "
         "Cv and brought to Cv from there (or give 'backward_run')");
  if (backward_from_Cv_ == Cv_backward_)
    fail(file, "/base/backward_from_Cv",
         "= " + format_value(backward_from_Cv_) +
             ": must differ from the backward Cv (it "
             "is a Cv where the crowd rotates, brought to Cv = " +
             format_value(Cv_backward_) + " from there)");
}

void ImpulseBisectionStudy::parse_modes(const json& document, const std::string& file) {
  if (!document.contains("modes")) {
    for (const char* name : {"dispersed", "stripe", "centre", "offcentre"})
      modes_.push_back(parse_mode(json(name), file, "/modes"));
    return;
  }
  const json& modes = document.at("modes");
  if (!modes.is_array() || modes.empty())
    fail(file, "/modes",
         "expected a non-empty list of modes (dispersed, stripe, centre, "
         "offcentre), got " +
             modes.dump());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string path = "/modes/" + std::to_string(i);
    Mode mode = parse_mode(modes[i], file, path);
    if (!seen.insert(mode.label).second) fail(file, path, "mode " + mode.label + " appears twice");
    modes_.push_back(mode);
  }
}

void ImpulseBisectionStudy::parse_u(const json& document, const std::string& file) {
  u_ = document.contains("u") ? parse_value_list(document.at("u"), file, "/u")
                              : std::vector<double>{1.0};
  for (double u : u_)
    if (u <= 0)
      fail(
          file, "/u",
          "u = " + format_value(u) + ": impulse magnitudes (in units of sqrt(beta R)) must be > 0");
  // Each search takes a handful of probes; their number is bounded by the searches'.
  check_study_runs(static_cast<double>(definition().seeds.size()) * 2.0 *
                       static_cast<double>(modes_.size()) * static_cast<double>(u_.size()),
                   std::to_string(definition().seeds.size()) + " seeds x 2 directions x " +
                       std::to_string(modes_.size()) + " modes x " + std::to_string(u_.size()) +
                       " u, counting one probe per search",
                   file, "/u");
}

void ImpulseBisectionStudy::parse_probe(const json& document, const std::string& file) {
  if (!document.contains("probe"))
    fail(file, "/probe",
         "missing: {\"duration\": seconds each probe runs after the impulse, "
         "\"measure\": seconds at its end averaged, \"ordered_V\": 0.2}");
  const json& probe = object_at(document, "probe", file);
  reject_unknown_keys(probe, {"duration", "measure", "ordered_V"}, file, "/probe");
  if (!probe.contains("duration")) fail(file, "/probe/duration", "missing: seconds per probe");
  probe_duration_ = number_in(probe, "duration", 0, file, "/probe");
  if (probe_duration_ <= 0)
    fail(file, "/probe/duration", "= " + format_value(probe_duration_) + ": must be > 0 s");
  probe_measure_ = number_in(probe, "measure", probe_duration_ / 4, file, "/probe");
  if (probe_measure_ <= 0 || probe_measure_ > probe_duration_)
    fail(file, "/probe/measure",
         "= " + format_value(probe_measure_) +
             ": must be in (0, duration = " + format_value(probe_duration_) + "] s");
  ordered_V_ = number_in(probe, "ordered_V", ordered_V_, file, "/probe");
  if (ordered_V_ <= 0 || ordered_V_ >= 1)
    fail(file, "/probe/ordered_V", "= " + format_value(ordered_V_) + ": must be in (0, 1)");
}

void ImpulseBisectionStudy::parse_fraction(const json& document, const std::string& file) {
  if (document.contains("fraction")) {
    const json& fraction = object_at(document, "fraction", file);
    reject_unknown_keys(fraction, {"low", "high", "tolerance"}, file, "/fraction");
    low_ = number_in(fraction, "low", low_, file, "/fraction");
    high_ = number_in(fraction, "high", high_, file, "/fraction");
    tolerance_ = number_in(fraction, "tolerance", tolerance_, file, "/fraction");
  }
  if (low_ < 0 || high_ > 1 || low_ >= high_)
    fail(file, "/fraction",
         "the bracket [low, high] = [" + format_value(low_) + ", " + format_value(high_) +
             "] must satisfy 0 <= low < high <= 1");
  if (tolerance_ <= 0 || tolerance_ >= high_ - low_)
    fail(file, "/fraction/tolerance",
         "= " + format_value(tolerance_) +
             ": must be in (0, high - low = " + format_value(high_ - low_) + ")");
  // A step in the kicked fraction below 1/N agents kicks the same agents: probes past it
  // would rerun one run again and again.
  const double agents = definition().base_config.particle_count();
  if (agents > 0 && tolerance_ * agents < 1)
    fail(file, "/fraction/tolerance",
         "= " + format_value(tolerance_) + ": must be >= 1/N = " + format_value(1 / agents) +
             " (the base config has N = " + format_value(agents) +
             " agents; a finer fraction kicks the same agents)");
  if (document.contains("verify_bracket")) {
    if (!document.at("verify_bracket").is_boolean())
      fail(file, "/verify_bracket", "expected true or false");
    verify_bracket_ = document.at("verify_bracket").get<bool>();
  }
}

// Probes run a fixed time after the kick: no steady-state wait.
void ImpulseBisectionStudy::set_probe_control(const std::string& file) {
  probe_control_ = definition().base_config.control();
  probe_control_.wait_for_steady = false;
  probe_control_.equilibration_time = probe_duration_ - probe_measure_;
  probe_control_.measurement_time = probe_measure_;
  try {
    engine::validate(probe_control_);
  } catch (const engine::ParameterError& error) {
    fail(file, "/probe", error.what());
  }
}

// Expanding validates every base run and fixes the base run_ids the searches use.
void ImpulseBisectionStudy::plan_searches() {
  const RunConfig placeholder = definition().base_config;
  const RunGraph graph = expand([&](const std::string&) { return placeholder; });
  for (std::size_t seed = 0; seed < definition().seeds.size(); ++seed) {
    const std::uint64_t seed_value = definition().seeds[seed];
    for (const std::string direction : {"forward", "backward"}) {
      if ((direction == "forward" && !forward_) || (direction == "backward" && !backward_))
        continue;
      std::string base_id = direction == "forward" ? forward_run_ : backward_run_;
      if (base_id.empty()) {
        const std::string branch = "base " + direction + " seed=" + std::to_string(seed_value);
        for (const RunNode& node : graph.nodes())
          if (node.branch == branch && node.config.sim.model.Cv == Cv(direction))
            base_id = node.run_id;
      }
      base_run_ids_[direction].push_back(base_id);
      for (const Mode& mode : modes_)
        for (double u : u_)
          searches_.push_back(Search{
              .key = direction + " " + mode.label + " u=" + format_value(u) +
                     " seed=" + std::to_string(seed_value),
              .direction = direction,
              .mode = mode,
              .u = u,
              .seed = seed_value,
              .base_run_id = base_id,
              .bisection = FractionBisection(low_, high_, tolerance_, verify_bracket_),
              .state = Search::State::waiting_for_base,
              .why = "",
          });
    }
  }
}

std::unique_ptr<ImpulseBisectionStudy> ImpulseBisectionStudy::parse(const json& document,
                                                                    const std::string& file) {
  std::unique_ptr<ImpulseBisectionStudy> study(
      new ImpulseBisectionStudy(parse_study_definition(document, file, keys())));
  parse_directions(document, file, study->forward_, study->backward_);
  study->parse_Cv(document, file);
  study->parse_base(document, file);
  study->parse_modes(document, file);
  study->parse_u(document, file);
  study->parse_probe(document, file);
  study->parse_fraction(document, file);
  study->set_probe_control(file);
  study->plan_searches();
  return study;
}

std::vector<std::string> ImpulseBisectionStudy::external_run_ids() const {
  std::vector<std::string> ids;
  if (forward_ && !forward_run_.empty()) ids.push_back(forward_run_);
  if (backward_ && !backward_run_.empty()) ids.push_back(backward_run_);
  return ids;
}

RunGraph ImpulseBisectionStudy::expand(const ExternalRunLookup& external) const {
  const StudyDefinition& def = definition();
  RunGraph graph;
  const auto add_external = [&](const std::string& run_id, const std::string& path) {
    std::optional<RunConfig> config = external(run_id);
    if (!config)
      fail(def.file, path,
           "run " + run_id + " is not a finished run of this database (or has no final state)");
    RunNode node;
    node.run_id = run_id;
    node.external = true;
    node.config = *config;
    node.branch = "external base";
    node.state_needed = true;
    graph.add(std::move(node));
  };
  if (forward_ && !forward_run_.empty()) add_external(forward_run_, "/base/forward_run");
  if (backward_ && !backward_run_.empty()) add_external(backward_run_, "/base/backward_run");

  for (std::size_t s = 0; s < def.seeds.size(); ++s) {
    const std::string seed_label = " seed=" + std::to_string(def.seeds[s]);
    if (forward_ && forward_run_.empty()) {
      RunNode node;
      node.config = base_config_at(Cv_forward_, s, "/Cv");
      node.direction = "forward";
      node.branch = "base forward" + seed_label;
      node.point = "Cv=" + format_value(Cv_forward_);
      node.state_needed = true;
      graph.add(std::move(node));
    }
    if (backward_ && backward_run_.empty()) {
      RunNode prepare;
      prepare.config = base_config_at(backward_from_Cv_, s, "/base/backward_from_Cv");
      prepare.direction = "backward";
      prepare.branch = "base backward" + seed_label;
      prepare.point = "Cv=" + format_value(backward_from_Cv_);
      prepare.state_needed = true;
      const std::size_t parent = graph.add(std::move(prepare));
      RunNode node;
      node.config = base_config_at(Cv_backward_, s, "/Cv");
      node.parent = parent;
      node.direction = "backward";
      node.branch = "base backward" + seed_label;
      node.point = "Cv=" + format_value(Cv_backward_);
      node.position = 1;
      node.state_needed = true;
      graph.add(std::move(node));
    }
  }
  return graph;
}

RunNode ImpulseBisectionStudy::probe_node(const RunGraph& graph, const Search& search,
                                          double fraction) const {
  const std::size_t base = *graph.find(search.base_run_id);
  RunNode node;
  node.config = graph.node(base).config;
  node.config.sim.model.Cv = Cv(search.direction);
  node.config.control() = probe_control_;
  node.parent = base;
  engine::ImpulseSpec impulse = search.mode.spec;
  impulse.fraction = fraction;
  impulse.u = search.u;
  impulse.sense = search.direction == "forward" ? +1 : 0;  // 0: against the rotation
  impulse.seed = search.seed;
  node.impulse = impulse;
  node.direction = search.direction;
  node.branch = search.key;
  node.search = search.key;
  node.point = "f=" + format_value(fraction);
  node.position = static_cast<int>(search.bisection.probes());
  return node;
}

void ImpulseBisectionStudy::restore(RunGraph& graph, const std::vector<ProbeRecord>& probes) {
  for (const ProbeRecord& record : probes) {
    auto search = std::find_if(searches_.begin(), searches_.end(),
                               [&](const Search& s) { return s.key == record.search; });
    if (search == searches_.end() || !graph.find(search->base_run_id)) continue;
    RunNode node = probe_node(graph, *search, record.fraction);
    // A probe of an earlier version of the study file: not ours any more.
    if (run_identity(node.config, search->base_run_id, node.impulse) != record.run_id) continue;
    if (graph.find(record.run_id)) continue;
    graph.add(std::move(node));
    search->bisection.issued(record.fraction);
  }
}

ProbeOutcome ImpulseBisectionStudy::outcome(const Search& search, const RunSummary& summary) const {
  ProbeOutcome o;
  o.ordered = summary.Vavg >= ordered_V_;
  // Forward: did order appear? Backward: was the rotation destroyed or reversed?
  o.transitioned = search.direction == "forward"
                       ? o.ordered
                       : (!o.ordered || summary.rotation_sense != search.base_sense);
  return o;
}

// The study's phase rule (Vavg >= ordered_V: ordered), applied to the base's mean and to
// its smoothed V over the whole measurement window: a base that orders (or disorders)
// inside its window is in neither phase, and a search from it would report a threshold
// at f = 0 or 1 that measures the base, not the kick.
std::string ImpulseBisectionStudy::wrong_phase(const std::string& direction,
                                               const RunSummary& base) const {
  const std::string rule = "ordered_V = " + format_value(ordered_V_);
  const std::string move =
      direction == "forward" ? "pick a Cv below the forward jump, where the crowd stays disordered"
                             : "pick Cv and backward_from_Cv where the crowd keeps rotating";
  const bool ordered = base.Vavg >= ordered_V_;
  if (direction == "forward" && ordered)
    return "the forward base state is already ordered (Vavg = " + three_digits(base.Vavg) +
           " >= " + rule + "); " + move;
  if (direction == "backward" && !ordered)
    return "the backward base state is not rotating (Vavg = " + three_digits(base.Vavg) + " < " +
           rule + "); " + move;
  if (!base.window) return "";
  if (direction == "forward" && base.window->max_V >= ordered_V_)
    return "the forward base state orders inside its measurement window (Vavg = " +
           three_digits(base.Vavg) + ", but its " + format_value(engine::kPhaseSmoothing_s) +
           " s mean of V reaches " + three_digits(base.window->max_V) + " >= " + rule +
           " at t = " + format_value(std::round(base.window->max_t)) + " s); " + move;
  if (direction == "backward" && base.window->min_V < ordered_V_)
    return "the backward base state stops rotating inside its measurement window (Vavg = " +
           three_digits(base.Vavg) + ", but its " + format_value(engine::kPhaseSmoothing_s) +
           " s mean of V falls to " + three_digits(base.window->min_V) + " < " + rule +
           " at t = " + format_value(std::round(base.window->min_t)) + " s); " + move;
  return "";
}

void ImpulseBisectionStudy::on_run_done(const RunGraph& graph, std::size_t index,
                                        const RunSummary& summary) {
  const RunNode& node = graph.node(index);
  if (!node.search.empty()) {
    for (Search& search : searches_)
      if (search.key == node.search && search.state == Search::State::searching)
        search.bisection.record(node.impulse->fraction, outcome(search, summary).transitioned);
    return;
  }
  for (Search& search : searches_) {
    if (search.base_run_id != node.run_id || search.state != Search::State::waiting_for_base)
      continue;
    search.base_sense = summary.rotation_sense;
    search.why = wrong_phase(search.direction, summary);
    search.state = search.why.empty() ? Search::State::searching : Search::State::skipped;
  }
}

void ImpulseBisectionStudy::on_run_failed(const RunGraph& graph, std::size_t index) {
  const RunNode& node = graph.node(index);
  for (Search& search : searches_) {
    const bool mine =
        node.search.empty() ? search.base_run_id == node.run_id : search.key == node.search;
    if (mine && search.state != Search::State::skipped) {
      search.state = Search::State::failed;
      search.why = "run " + node.run_id + " failed";
    }
  }
}

std::vector<std::size_t> ImpulseBisectionStudy::propose(RunGraph& graph, int idle) {
  std::vector<Search*> ready;
  for (Search& search : searches_)
    if (search.state == Search::State::searching && !search.bisection.next(1).empty())
      ready.push_back(&search);
  std::vector<std::size_t> added;
  if (ready.empty() || idle <= 0) return added;
  const int n = static_cast<int>(ready.size());
  for (int i = 0; i < n; ++i) {
    // Idle workers shared among the searches that can use them: k-section with k each.
    const int k = idle / n + (i < idle % n ? 1 : 0);
    if (k == 0) continue;
    for (double fraction : ready[i]->bisection.next(k)) {
      RunNode node = probe_node(graph, *ready[i], fraction);
      if (graph.find(run_identity(node.config, ready[i]->base_run_id, node.impulse))) continue;
      added.push_back(graph.add(std::move(node)));
      ready[i]->bisection.issued(fraction);
    }
  }
  return added;
}

std::optional<ProbeOutcome> ImpulseBisectionStudy::probe_outcome(const RunGraph& graph,
                                                                 std::size_t index,
                                                                 const RunSummary& summary) const {
  const RunNode& node = graph.node(index);
  if (node.search.empty()) return std::nullopt;
  for (const Search& search : searches_)
    if (search.key == node.search) return outcome(search, summary);
  return std::nullopt;
}

Study::DynamicEstimate ImpulseBisectionStudy::dynamic_estimate(const RunGraph&) const {
  DynamicEstimate estimate;
  const std::size_t per_search =
      (verify_bracket_ ? 2 : 0) +
      static_cast<std::size_t>(std::ceil(std::log2((high_ - low_) / tolerance_)));
  estimate.runs = per_search * searches_.size();
  RunConfig probe = definition().base_config;
  probe.sim.model.Cv = forward_ ? Cv_forward_ : Cv_backward_;
  probe.control() = probe_control_;
  estimate.configs.assign(estimate.runs, probe);
  estimate.explanation = std::to_string(searches_.size()) + " searches x about " +
                         std::to_string(per_search) +
                         " probes (bisection; k-section uses idle workers for fewer rounds)";
  return estimate;
}

std::vector<std::string> ImpulseBisectionStudy::report() const {
  std::vector<std::string> lines;
  for (const Search& s : searches_) {
    std::string line = s.key + ": ";
    const FractionBisection& b = s.bisection;
    if (s.state == Search::State::skipped || s.state == Search::State::failed) {
      line += (s.state == Search::State::skipped ? "skipped: " : "failed: ") + s.why;
    } else if (s.state == Search::State::waiting_for_base) {
      line += "base state not ready";
    } else {
      switch (b.verdict()) {
        case FractionBisection::Verdict::found:
          line += "f_crit = " + format_value(b.critical()) + " (bracket [" + format_value(b.low()) +
                  ", " + format_value(b.high()) + "])";
          break;
        case FractionBisection::Verdict::above_bracket:
          line += "no transition up to f = " + format_value(high_);
          break;
        case FractionBisection::Verdict::below_bracket:
          line += "transition already at f = " + format_value(low_);
          break;
        case FractionBisection::Verdict::searching:
          line +=
              "unfinished, bracket [" + format_value(b.low()) + ", " + format_value(b.high()) + "]";
          break;
      }
      line += ", " + std::to_string(b.probes()) + " probes";
      if (b.contradictions() > 0)
        line += ", " + std::to_string(b.contradictions()) + " non-monotone outcomes";
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace sweep::orchestrator
