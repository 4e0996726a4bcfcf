// `sweep bench`: particle-steps per second of the full crowd model (contact, thrust,
// Gaussian alignment with walls, integration, bin upkeep, sampling) from a disordered state.

#include <sched.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "commands.hpp"
#include "crowd_interval_accuracy.hpp"
#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/observables.hpp"
#include "sweep/engine/simulation.hpp"

namespace sweep::apps {
namespace {

struct BenchOptions {
  int N = 0;  // 0: the thesis configuration, R/d = 45.1
  int threads = 1;
  long steps = 2000;
  long warmup = 2000;
  bool json = false;
  bool scan = false;
  bool no_pin = false;
  bool accuracy = false;
  AccuracyOptions accuracy_options;
  int crowd_interval = engine::SimulationParams{}.crowd_interval;  // the default
};

struct BenchResult {
  int N = 0;
  double R = 0;
  int threads = 1;
  int crowd_interval = 1;
  double particle_steps_per_s = 0;
  double neighbours = 0;
  long rebuilds = 0;
};

// Restricts the process to `threads` of the CPUs it was given (like `mpirun --bind-to
// core`): an unpinned single-threaded run that the kernel moves between cores loses its
// cache and ran 25% slower in one run out of two on the 2-core machine.
void pin_to_cpus(int threads) {
  static cpu_set_t given;
  static const bool known = sched_getaffinity(0, sizeof(given), &given) == 0;
  if (!known) return;
  cpu_set_t chosen;
  CPU_ZERO(&chosen);
  int taken = 0;
  for (int cpu = 0; cpu < CPU_SETSIZE && taken < threads; ++cpu)
    if (CPU_ISSET(cpu, &given)) CPU_SET(cpu, &chosen), ++taken;
  sched_setaffinity(0, sizeof(chosen), &chosen);
}

BenchResult measure(int N, int threads, long steps, long warmup, bool pin, int crowd_interval) {
  if (pin) pin_to_cpus(threads);
  engine::SimulationParams params;
  params.model.Cv = 0.34;  // thesis hysteresis point, disordered branch
  params.arena.density = 4.0;
  params.arena.R =
      N > 0 ? std::sqrt(N / (params.arena.density * std::numbers::pi)) : 45.1 * params.model.d;
  params.arena.v0 = 0.3;
  params.crowd_interval = crowd_interval;
  engine::validate(params);
  engine::Simulation simulation(params.model, params.time_step(), engine::initial_state(params),
                                threads, params.skin, crowd_interval);
  simulation.advance(warmup);
  const double U = params.model.characteristic_speed(params.arena.R);
  const long per_sample = std::lround(0.5 / params.time_step());  // the default 0.5 s
  const long rebuilds_before = simulation.rebuilds();
  const auto start = std::chrono::steady_clock::now();
  for (long done = 0; done < steps;) {
    const long chunk = std::min(per_sample, steps - done);
    simulation.advance(chunk);
    done += chunk;
    if (chunk == per_sample) engine::measure_sample(simulation.state(), U);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  BenchResult r;
  r.N = static_cast<int>(simulation.n_agents());
  r.R = params.arena.R;
  r.threads = threads;
  r.crowd_interval = crowd_interval;
  r.particle_steps_per_s = static_cast<double>(r.N) * static_cast<double>(steps) / wall;
  double total = 0;
  for (int n : simulation.last_forces().neighbours) total += n;
  r.neighbours = total / r.N;
  r.rebuilds = simulation.rebuilds() - rebuilds_before;
  return r;
}

void print(const BenchResult& r) {
  std::cout << std::setw(8) << r.N << std::setw(10) << std::fixed << std::setprecision(2) << r.R
            << std::setw(9) << r.threads << std::setw(7) << r.crowd_interval << std::setw(14)
            << std::scientific << std::setprecision(3) << r.particle_steps_per_s << std::setw(12)
            << std::fixed << std::setprecision(1) << r.neighbours << std::setw(10) << r.rebuilds
            << '\n';
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Measure particle-steps/s of the crowd model (thesis size by default)");
  // Every count is checked: 0 or a negative never falls back to a default in silence.
  cmd->add_option("--N", options->N, "Agents at density 4/m^2 (default: R/d = 45.1, N ~ 6400)")
      ->check(whole_in(1, 100000000));
  cmd->add_option("--threads", options->threads, "Threads inside the run")
      ->check(whole_in(1, kMaxThreads))
      ->capture_default_str();
  cmd->add_option("--steps", options->steps, "Timed steps")
      ->check(whole_in(1, 1000000000))
      ->capture_default_str();
  cmd->add_option("--warmup", options->warmup, "Untimed steps first")
      ->check(whole_in(0, 1000000000))
      ->capture_default_str();
  cmd->add_option("--crowd-interval", options->crowd_interval,
                  "Steps between refreshes of v_c for the main figure (1: exact; the exact "
                  "figure is always measured too)")
      ->check(CLI::Range(1, engine::kMaxCrowdInterval))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "Print one JSON object");
  cmd->add_flag("--scan", options->scan, "Also N = 1e3 .. 1e5 at 1 and 2 threads");
  cmd->add_flag("--accuracy", options->accuracy,
                "Instead: observables and 1 s divergence for crowd_interval 1..200 at R/d 12 "
                "(Cv 3, 20) and 24 (Cv 10), from common states (minutes, all CPUs)");
  cmd->add_option("--equilibration", options->accuracy_options.equilibration_s,
                  "With --accuracy: simulated seconds at k = 1 to each common state")
      ->check(positive_seconds())
      ->capture_default_str();
  cmd->add_option("--window", options->accuracy_options.measurement_s,
                  "With --accuracy: simulated seconds of each measurement (>= 10)")
      ->check(CLI::Range(10.0, 1e6))
      ->capture_default_str();
  cmd->add_flag("--no-pin", options->no_pin,
                "Let the threads roam over all CPUs (default: as many CPUs as threads)");
  cmd->callback([options] {
    try {
      if (options->accuracy) {
        options->accuracy_options.json = options->json;
        print_crowd_interval_accuracy(options->accuracy_options);
        return;
      }
      const auto run = [&](int k) {
        return measure(options->N, options->threads, options->steps, options->warmup,
                       !options->no_pin, k);
      };
      const BenchResult main = run(options->crowd_interval);
      const BenchResult exact = options->crowd_interval == 1 ? main : run(1);
      if (options->json) {
        std::cout << nlohmann::json{{"N", main.N},
                                    {"R_m", main.R},
                                    {"threads", main.threads},
                                    {"steps", options->steps},
                                    {"crowd_interval", main.crowd_interval},
                                    {"particle_steps_per_s", main.particle_steps_per_s},
                                    {"exact_particle_steps_per_s", exact.particle_steps_per_s},
                                    {"neighbours_per_agent", main.neighbours}}
                         .dump()
                  << '\n';
        return;
      }
      std::cout << "       N       R_m  threads      k  p-steps/s    neighbours  rebuilds\n";
      print(main);
      if (options->crowd_interval != 1) print(exact);
      if (!options->scan) return;
      for (int N : {1000, 3000, 10000, 30000, 100000})
        for (int threads : {1, 2}) {
          const long steps = std::max(50L, options->steps * 6000 / N);
          print(measure(N, threads, steps, std::max(50L, options->warmup * 6000 / N),
                        !options->no_pin, options->crowd_interval));
        }
    } catch (const std::exception& error) {
      std::cerr << "sweep bench: " << error.what() << '\n';
      throw CLI::RuntimeError(kExitBadInput);
    }
  });
}

}  // namespace sweep::apps
