#include "crowd_interval_accuracy.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/observables.hpp"
#include "sweep/engine/simulation.hpp"

namespace sweep::apps {
namespace {

constexpr int kIntervals[] = {1, 2, 5, 10, 20, 50, 100, 200};
constexpr double kSampleInterval = 0.5;  // [s], the run protocol's default
constexpr int kBlocks = 10;              // block averages for the standard errors

struct Case {
  double R_over_d, Cv;
};
constexpr Case kCases[] = {{12, 3}, {12, 20}, {24, 10}};

// The studies' numerics: dt = t_contact/10, the default skin.
engine::SimulationParams case_params(const Case& c) {
  engine::SimulationParams p;
  p.model.Cv = c.Cv;
  p.arena.R = c.R_over_d * p.model.d;
  p.dt_per_contact = 10;
  engine::validate(p);
  return p;
}

struct Observable {
  double mean = 0, error = 0;
};

struct Measured {
  int k = 1;
  bool half_dt = false;  // the reference row: k = 1 at dt/2, what a change of numerics gives
  Observable Vavg, G, speed;
  double divergence_m = 0;  // RMS distance of the agents from the k = 1 run after 1 s
  double seconds = 0;       // wall time of the measurement
};

// The observable over the whole window, and its standard error by the jackknife over
// kBlocks contiguous blocks (left out one at a time): for a mean this is the block
// standard error; for the Binder cumulant, a ratio of moments, it is not biased by the
// blocks' length as the spread of per-block values would be.
template <typename Of>
Observable jackknifed(const std::vector<double>& x, const Of& of) {
  const std::size_t per = x.size() / kBlocks;
  std::vector<double> left_out;
  for (int b = 0; b < kBlocks; ++b) {
    std::vector<double> rest(x.begin(), x.begin() + b * per);
    rest.insert(rest.end(), x.begin() + (b + 1) * per, x.end());
    left_out.push_back(of(rest));
  }
  double mean = 0, sum = 0;
  for (double v : left_out) mean += v / kBlocks;
  for (double v : left_out) sum += (v - mean) * (v - mean);
  return {of(x), std::sqrt((kBlocks - 1.0) / kBlocks * sum)};
}

double rms_distance(const engine::ParticleState& a, const engine::ParticleState& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.n_agents; ++i) sum += (a.r[i] - b.r[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.n_agents));
}

engine::ParticleState after(const engine::SimulationParams& p, const engine::ParticleState& s,
                            double dt, int k, double seconds) {
  engine::Simulation sim(p.model, dt, s, 1, p.skin, k);
  sim.advance(std::lround(seconds / dt));
  return sim.state();
}

Measured measure(const engine::SimulationParams& p, const engine::ParticleState& start, int k,
                 bool half_dt, double window_s, const engine::ParticleState& exact_after_1s) {
  const auto t0 = std::chrono::steady_clock::now();
  Measured m;
  m.k = k;
  m.half_dt = half_dt;
  const double dt = half_dt ? p.time_step() / 2 : p.time_step();
  m.divergence_m = rms_distance(after(p, start, dt, k, 1.0), exact_after_1s);
  engine::Simulation sim(p.model, dt, start, 1, p.skin, k);
  const double U = p.model.characteristic_speed(p.arena.R);
  const long per_sample = std::lround(kSampleInterval / dt);
  std::vector<double> V, speed;
  for (long n = std::lround(window_s / kSampleInterval); n > 0; --n) {
    sim.advance(per_sample);
    const engine::Sample s = engine::measure_sample(sim.state(), U);
    V.push_back(s.V), speed.push_back(s.speed);
  }
  const auto mean = [](const std::vector<double>& x) {
    double sum = 0;
    for (double v : x) sum += v;
    return sum / static_cast<double>(x.size());
  };
  m.Vavg = jackknifed(V, mean);
  m.speed = jackknifed(speed, mean);
  m.G = jackknifed(V, engine::binder_cumulant);
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

struct CaseResult {
  Case c;
  int N = 0;
  double dt_halving_divergence_m = 0;  // RMS distance after 1 s between dt and dt/2, k = 1
  std::vector<Measured> rows;
};

// Every (case, k) is independent once the case's common state exists: run them on all CPUs.
std::vector<CaseResult> run_all(const AccuracyOptions& options) {
  std::vector<CaseResult> results;
  std::vector<engine::ParticleState> starts, exact_1s;
  for (const Case& c : kCases) {
    const engine::SimulationParams p = case_params(c);
    std::cerr << "R/d " << c.R_over_d << ", Cv " << c.Cv << ": " << options.equilibration_s
              << " s with k = 1 to the common state\n";
    const engine::ParticleState start =
        after(p, engine::initial_state(p), p.time_step(), 1, options.equilibration_s);
    CaseResult r;
    r.c = c;
    r.N = static_cast<int>(start.n_agents);
    const engine::ParticleState ref = after(p, start, p.time_step(), 1, 1.0);
    r.rows.resize(std::size(kIntervals) + 1);
    results.push_back(r);
    starts.push_back(start);
    exact_1s.push_back(ref);
  }
  std::atomic<std::size_t> next{0};
  // Per case: each k, then k = 1 at dt/2 (the last row).
  const std::size_t rows = std::size(kIntervals) + 1, jobs = results.size() * rows;
  std::mutex error_mutex;
  std::exception_ptr error;  // the first a thread threw, rethrown once all have joined
  const auto work = [&] {
    try {
      for (std::size_t job; (job = next++) < jobs;) {
        const std::size_t c = job / rows, i = job % rows;
        const bool half_dt = i + 1 == rows;
        Measured& m = results[c].rows[i];
        m = measure(case_params(kCases[c]), starts[c], half_dt ? 1 : kIntervals[i], half_dt,
                    options.measurement_s, exact_1s[c]);
        std::cerr << "  R/d " << kCases[c].R_over_d << ", Cv " << kCases[c].Cv << ", k = " << m.k
                  << (half_dt ? " at dt/2" : "") << " done in " << m.seconds << " s\n";
      }
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      next = jobs;  // the others stop at their next job
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < std::max(1u, std::thread::hardware_concurrency()); ++t)
    threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  for (CaseResult& r : results) r.dt_halving_divergence_m = r.rows.back().divergence_m;
  return results;
}

// Agrees with k = 1 when each observable differs by at most 2 combined standard errors.
bool agrees(const Measured& a, const Measured& exact) {
  const auto within = [](const Observable& x, const Observable& y) {
    return std::abs(x.mean - y.mean) <= 2 * std::hypot(x.error, y.error);
  };
  return within(a.Vavg, exact.Vavg) && within(a.G, exact.G) && within(a.speed, exact.speed);
}

}  // namespace

void print_crowd_interval_accuracy(const AccuracyOptions& options) {
  const std::vector<CaseResult> results = run_all(options);
  nlohmann::json out = nlohmann::json::array();
  for (const CaseResult& r : results) {
    const Measured& exact = r.rows.front();
    if (!options.json) {
      std::printf("\nR/d %g, Cv %g Pa s, N %d; 1 s divergence of dt/2 from dt: %.3g m\n",
                  r.c.R_over_d, r.c.Cv, r.N, r.dt_halving_divergence_m);
      std::printf("| k | Vavg | G | speed/U | 1 s divergence [m] | agrees |\n");
      std::printf("| --- | --- | --- | --- | --- | --- |\n");
    }
    for (const Measured& m : r.rows) {
      const bool ok = agrees(m, exact), close = m.divergence_m <= r.dt_halving_divergence_m;
      if (options.json) {
        out.push_back({{"R_over_d", r.c.R_over_d},
                       {"Cv", r.c.Cv},
                       {"N", r.N},
                       {"crowd_interval", m.k},
                       {"half_dt", m.half_dt},
                       {"Vavg", m.Vavg.mean},
                       {"Vavg_err", m.Vavg.error},
                       {"G", m.G.mean},
                       {"G_err", m.G.error},
                       {"speed", m.speed.mean},
                       {"speed_err", m.speed.error},
                       {"divergence_1s_m", m.divergence_m},
                       {"dt_halving_divergence_1s_m", r.dt_halving_divergence_m},
                       {"agrees_with_exact", ok},
                       {"divergence_within_dt_halving", close}});
        continue;
      }
      std::printf("| %d%s | %.4f +- %.4f | %.3f +- %.3f | %.4f +- %.4f | %.3g%s | %s |\n", m.k,
                  m.half_dt ? " at dt/2" : "", m.Vavg.mean, m.Vavg.error, m.G.mean, m.G.error,
                  m.speed.mean, m.speed.error, m.divergence_m, close ? "" : " (> dt/2)",
                  ok ? "yes" : "no");
    }
  }
  if (options.json) std::cout << out.dump(1) << '\n';
}

}  // namespace sweep::apps
