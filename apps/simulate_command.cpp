// `sweep simulate CONFIG.json [--initial STATE.csv] [--out DIR]`: one run, written to files
// (a crowd run, or a slurry run when the config has a "scenario").

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/file_checks.hpp"
#include "sweep/engine/run_protocol.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/config/config_overrides.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/results/output_file.hpp"

namespace sweep::apps {
namespace {

namespace fs = std::filesystem;
using engine::RunResult;

struct SimulateOptions {
  std::string config;
  std::string initial;
  std::string out = "out";
  int threads = 1;
  bool force = false;                  // --force: files already in --out may be replaced
  std::vector<std::string> overrides;  // --set key=value
};

// The files each kind of run writes in --out.
const std::vector<std::string> kCrowdFiles = {"state.csv",      "series.csv", "profiles.csv",
                                              "histograms.csv", "msd.csv",    "summary.json"};
const std::vector<std::string> kSlurryFiles = {"state.csv", "profile.csv", "summary.json"};

// The config as read, with --set applied; a study file is refused with the command it needs.
orchestrator::RunConfig read_config(const SimulateOptions& options) {
  nlohmann::json document = orchestrator::read_json_file(options.config);
  if (document.is_object() && document.contains("kind") && document.contains("name"))
    throw std::invalid_argument(
        options.config + ": a study file (\"kind\": " + document.at("kind").dump() +
        "); run a study with `sweep run " + options.config +
        "`. `sweep simulate` takes one run's config: {\"model\": {...}, \"run\": {...}}");
  if (options.overrides.empty()) return orchestrator::parse_run_config(document, options.config);
  orchestrator::apply_overrides(document, options.overrides);
  return orchestrator::parse_run_config(document, options.config + " (with --set)");
}

// One output file, under the rules of output_file.hpp (a FIFO is written to, a device or
// a file from an earlier run without --force refused).
void write_text(const SimulateOptions& options, const std::string& file, const std::string& text) {
  results::write_output_file((fs::path(options.out) / file).string(), text,
                             results::OutputFileRules{options.force, {}});
}

std::string series_csv(const RunResult& r) {
  std::ostringstream out;
  out.precision(10);
  out << "t,V,vr_over_U,vtheta_over_U,speed_over_U,polarization\n";
  for (const engine::Sample& s : r.series)
    out << s.t << ',' << s.V << ',' << s.vr << ',' << s.vtheta << ',' << s.speed << ','
        << s.polarization << '\n';
  return out.str();
}

std::string profiles_csv(const RunResult& r) {
  std::ostringstream out;
  out.precision(10);
  out << "r_over_R,vr_over_U,vtheta_over_U,speed_over_U,density_over_mean,panic\n";
  const engine::RadialProfile& p = r.profile;
  for (std::size_t k = 0; k < p.r_over_R.size(); ++k)
    out << p.r_over_R[k] << ',' << p.vr[k] << ',' << p.vtheta[k] << ',' << p.speed[k] << ','
        << p.density[k] << ',' << p.panic[k] << '\n';
  return out.str();
}

std::string histograms_csv(const RunResult& r) {
  std::ostringstream out;
  out.precision(10);
  out << "v_over_U,pdf_vr,pdf_vtheta\n";
  for (std::size_t k = 0; k < r.hist_vr.density.size(); ++k)
    out << r.hist_vr.bin_centre(k) << ',' << r.hist_vr.density[k] << ',' << r.hist_vtheta.density[k]
        << '\n';
  return out.str();
}

std::string msd_csv(const RunResult& r) {
  std::ostringstream out;
  out.precision(10);
  out << "lag_s,msd_m2\n";
  for (std::size_t k = 0; k < r.msd.lag.size(); ++k)
    out << r.msd.lag[k] << ',' << r.msd.msd[k] << '\n';
  return out.str();
}

nlohmann::json summary_json(const RunResult& r, const orchestrator::RunConfig& config,
                            double wall_seconds) {
  return {{"Vavg", r.Vavg},
          {"Vavg_err", r.Vavg_err},
          {"G", r.G},
          {"speed_over_U", r.speed},
          {"vtheta_over_U", r.vtheta},
          {"polarization", r.polarization},
          {"rotation_sense", r.rotation_sense},
          {"phase", engine::phase_name(r.phase)},
          {"converged", r.converged},
          {"steady_time_s", r.steady_time},
          {"measure_start_s", r.measure_start},
          {"measure_end_s", r.measure_end},
          {"steps", r.steps},
          {"wall_seconds", wall_seconds},
          {"N", r.final_state.n_agents},
          {"particle_steps_per_s",
           wall_seconds > 0 ? static_cast<double>(r.steps) *
                                  static_cast<double>(r.final_state.n_agents) / wall_seconds
                            : 0.0},
          {"config", orchestrator::canonical_json(config)}};
}

// A slurry scenario: its own run, observables and files.
int simulate_slurry(const SimulateOptions& options, const orchestrator::RunConfig& config) {
  if (!options.initial.empty())
    throw std::invalid_argument(
        "--initial is for crowd configs; a slurry run starts from its "
        "scenario's own initial state");
  const orchestrator::SlurryConfig& slurry = *config.slurry();
  engine::SlurryRun run(config.sim.model, slurry.scenario, slurry.control, {}, options.threads);
  const auto start = std::chrono::steady_clock::now();
  while (!run.advance(1)) {
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const engine::SlurryResult r = run.result();
  const fs::path out(options.out);
  fs::create_directories(out);
  write_text(options, "state.csv", engine::state_csv(r.final_state));
  std::ostringstream profile;
  profile.precision(10);
  nlohmann::json summary = {{"scenario", r.scenario},
                            {"grains", r.grains},
                            {"steps", r.steps},
                            {"wall_seconds", wall},
                            {"Fr", r.Fr},
                            {"config", orchestrator::canonical_json(config)}};
  const bool drum = config.kind() == orchestrator::ScenarioKind::drum;
  if (drum) {
    profile << "depth_m,velocity_m_s,count\n";
    for (std::size_t k = 0; k < r.depth.depth.size(); ++k)
      profile << r.depth.depth[k] << ',' << r.depth.velocity[k] << ',' << r.depth.count[k] << '\n';
    summary["regime"] = engine::regime_name(r.regime);
    summary["omega"] = r.omega;
    summary["wall_follow"] = r.drum_metrics.wall_follow;
    summary["airborne"] = r.drum_metrics.airborne;
    summary["coverage"] = r.drum_metrics.coverage;
    summary["V_s"] = r.depth.surface_velocity;
    summary["fluidized_depth"] = r.depth.fluidized_depth;
  } else {
    profile << "x_m,height_m,nfs,L_star\n";
    for (std::size_t k = 0; k < r.surface.x.size(); ++k)
      profile << r.surface.x[k] << ',' << r.surface.height[k] << ',' << r.surface.nfs[k] << ','
              << r.surface.L_star[k] << '\n';
    summary["incoming_height"] = r.surface.incoming_height;
    summary["incoming_speed"] = r.surface.incoming_speed;
    summary["dead_zone"] = r.surface.dead_zone;
    summary["dead_zone_length"] = r.surface.dead_zone_length;
  }
  write_text(options, "profile.csv", profile.str());
  write_text(options, "summary.json", summary.dump(2) + "\n");
  std::cout << r.scenario << ": " << (drum ? "regime " + engine::regime_name(r.regime) + ", " : "")
            << "Fr = " << r.Fr << "; wrote " << out.string()
            << "/{state,profile}.csv and summary.json\n";
  return 0;
}

// The output folder, made (or found) writable before the run: a long run must not end in
// an error about where to write. The files it will write are checked too.
void prepare_output_folder(const SimulateOptions& options, const std::vector<std::string>& files) {
  const std::string& folder = options.out;
  std::error_code error;
  if (fs::exists(folder, error) && !fs::is_directory(folder, error))
    throw std::invalid_argument("--out " + folder + ": exists and is not a folder");
  fs::create_directories(folder, error);
  if (error) throw std::invalid_argument("--out " + folder + ": cannot create: " + error.message());
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw std::invalid_argument("--out " + folder + ": not writable");
  for (const std::string& file : files)
    results::check_output_file((fs::path(folder) / file).string(),
                               results::OutputFileRules{options.force, {}});
}

int simulate(const SimulateOptions& options) {
  const orchestrator::RunConfig config = read_config(options);
  if (config.is_slurry()) {
    if (options.initial.empty()) prepare_output_folder(options, kSlurryFiles);
    return simulate_slurry(options, config);
  }
  engine::ParticleState initial;
  if (options.initial.empty()) {
    initial = engine::initial_state(config.sim);
  } else {
    std::vector<int> lines;
    initial = engine::read_state_csv(options.initial, lines);
    engine::check_arena_state(initial, lines, config.sim.model.d, options.initial);
  }
  prepare_output_folder(options, kCrowdFiles);
  engine::SimulationParams sim = config.sim;
  if (!options.initial.empty()) sim.arena.R = engine::arena_radius(initial, sim.model.d);
  engine::RunProtocol run(sim, config.control(), std::move(initial), options.threads);

  const bool terminal = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  while (!run.advance(1)) {
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_report).count();
    if (since < (terminal ? 0.5 : 10.0)) continue;
    last_report = now;
    const engine::RunProgress p = run.progress();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double eta = p.fraction > 0 ? elapsed * (1 - p.fraction) / p.fraction : 0;
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "t = " << p.time << " s ("
         << (p.measuring ? "measuring" : "reaching steady state") << "), " << std::setprecision(0)
         << static_cast<double>(p.steps) / elapsed << " steps/s, ETA <= " << eta << " s";
    if (terminal)
      std::cerr << '\r' << line.str() << "\033[K" << std::flush;
    else
      std::cerr << line.str() << '\n';
  }
  if (terminal) std::cerr << '\r' << "\033[K";
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const RunResult result = run.result();

  const fs::path out(options.out);
  fs::create_directories(out);
  write_text(options, "state.csv", engine::state_csv(result.final_state));
  write_text(options, "series.csv", series_csv(result));
  write_text(options, "profiles.csv", profiles_csv(result));
  write_text(options, "histograms.csv", histograms_csv(result));
  write_text(options, "msd.csv", msd_csv(result));
  write_text(options, "summary.json", summary_json(result, config, wall).dump(2) + "\n");
  std::cout << std::setprecision(4) << "Vavg = " << result.Vavg << " +- " << result.Vavg_err
            << ", G = " << result.G << ", speed/U = " << result.speed
            << ", phase = " << engine::phase_name(result.phase)
            << (result.converged ? ", steady at t = " + std::to_string(result.steady_time) + " s"
                                 : ", NOT converged (cap reached)")
            << "; wrote " << out.string()
            << "/{state,series,profiles,histograms,msd}.csv and summary.json\n";
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one simulation from a run config (JSON)");
  cmd->add_option("config", options->config, "Run config: {\"model\": {...}, \"run\": {...}}")
      ->required();
  cmd->add_option("--initial", options->initial,
                  "Start from this state file (CSV kind,x,y,vx,vy; walls define the arena)");
  cmd->add_option("--out", options->out,
                  "Output folder; files of an earlier run in it are replaced only with --force")
      ->capture_default_str();
  cmd->add_flag("--force", options->force, "Replace the files of an earlier run in --out");
  cmd->add_option("--set", options->overrides,
                  "Change the config as read: key=value, e.g. --set model.Cv=12 --set "
                  "run.measurement_time=10 (JSON values; checked like the file's)")
      ->allow_extra_args(false);
  cmd->add_option("--threads", options->threads, "Threads inside the run")
      ->check(whole_in(1, kMaxThreads))
      ->capture_default_str();
  cmd->callback([options] {
    try {
      simulate(*options);
    } catch (const engine::BlowUpError& error) {
      std::cerr << "sweep simulate: the run failed: " << error.what() << '\n';
      throw CLI::RuntimeError(kExitRunFailed);
    } catch (const std::exception& error) {
      std::cerr << "sweep simulate: " << error.what() << '\n';
      throw CLI::RuntimeError(kExitBadInput);
    }
  });
}

}  // namespace sweep::apps
