#include "sweep/engine/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_list.hpp"
#include "crowd_kernel.hpp"
#include "grain_friction.hpp"
#include "held_step.hpp"
#include "kernel_clones.hpp"
#include "parameter_checks.hpp"
#include "worker_team.hpp"

namespace sweep::engine {
namespace {

// Velocity Verlet on slots [begin, end): if `second_kick`, the second half kick of the step
// just evaluated; if `drift`, the next step's first half kick and drift (walls, mobile 0,
// move only by rotation) and the momenta m v. Returns the largest squared distance from the
// binning positions (NaN if a position is NaN, so that it triggers the blow-up check).
// Branch-free and cloned like the pair loop, so that it vectorizes.
SWEEP_KERNEL_CLONES double integrate(CrowdParticles& p, std::size_t begin, std::size_t end,
                                     double dt, bool second_kick, bool drift) {
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict mvx = p.mvx.data();
  double* __restrict mvy = p.mvy.data();
  const double* __restrict ax = p.ax.data();
  const double* __restrict ay = p.ay.data();
  const double* __restrict x0 = p.bx.data();
  const double* __restrict y0 = p.by.data();
  const double* __restrict mobile = p.mobile.data();
  const double* __restrict weight = p.weight.data();
  const double half = 0.5 * dt;
  if (second_kick) {
#pragma omp simd
    for (std::size_t s = begin; s < end; ++s) {
      vx[s] += half * ax[s];
      vy[s] += half * ay[s];
    }
  }
  if (!drift) return 0;
  double largest = 0, total = 0;
#pragma omp simd reduction(max : largest) reduction(+ : total)
  for (std::size_t s = begin; s < end; ++s) {
    vx[s] += half * ax[s];
    vy[s] += half * ay[s];
    x[s] += mobile[s] * dt * vx[s];
    y[s] += mobile[s] * dt * vy[s];
    mvx[s] = weight[s] * vx[s];
    mvy[s] = weight[s] * vy[s];
    const double dx = x[s] - x0[s], dy = y[s] - y0[s];
    const double moved = dx * dx + dy * dy;
    largest = largest > moved ? largest : moved;
    total += moved;  // NaN if any is
  }
  return total == total ? largest : total;
}

// Equal cumulative shares of `threads` threads in `split`, unless it has them already (a
// split kept from earlier evaluations, moved toward equal times).
void even_split_unless_sized(std::vector<double>& split, std::size_t threads) {
  if (split.size() == threads + 1) return;
  split.resize(threads + 1);
  for (std::size_t k = 0; k <= threads; ++k) split[k] = static_cast<double>(k) / threads;
}

// Moves the cumulative shares `split` (0 .. 1 over the threads) toward equal busy times,
// share by share as each thread's measured speed (its work over its busy seconds) says,
// smoothed over hand-offs. A split decides only which thread computes which particles,
// never any particle's numbers.
void move_toward_equal_times(std::vector<double>& split, const std::vector<double>& work,
                             const std::vector<double>& busy) {
  const std::size_t threads = busy.size();
  std::vector<double> speed(threads);
  double all = 0;
  for (std::size_t k = 0; k < threads; ++k) {
    if (!(busy[k] > 0) || !(work[k] > 0)) return;
    speed[k] = work[k] / busy[k];
    all += speed[k];
  }
  for (std::size_t k = 0; k < threads; ++k) {
    const double share = split[k + 1] - split[k];
    split[k + 1] = split[k] + 0.9 * share + 0.1 * speed[k] / all;
  }
  split[threads] = 1.0;
}

}  // namespace

struct Simulation::Impl {
  ModelParams model;
  double dt;
  double skin;
  int crowd_interval;  // v_c is refreshed in the steps whose count is a multiple of it
  std::size_t n_agents;
  double time;
  long step_count;
  long rebuild_count = 0;
  // Radius of the wall ring when the walls form one (a circular arena or drum), else 0:
  // agents beyond it have broken out.
  double ring_radius = 0;
  double wall_cos = 1, wall_sin = 0;  // rotation of the walls per step (wall_omega dt)
  CrowdParticles particles;
  CellGrid grid;
  ContactList contacts;                // used between refreshes of v_c (crowd_interval > 1)
  std::vector<double> next_x, next_y;  // positions the contact pass drifts into
  // held_steps() gives each thread a contiguous run of slots by its share of the contact
  // list's work: cumulative shares over the threads (0 .. 1).
  std::vector<double> held_split;
  std::unique_ptr<WorkerTeam> team;
  // The grain contact law (damping, friction, spins), when the model asks for it.
  std::unique_ptr<GrainContacts> grains;
  std::vector<double> tile_load[2];  // work of each phase's tiles, cumulative
  // Tiles finished in this evaluation, by their index along the grid (phase-0 tile t is
  // 2t, phase-1 tile t is 2t + 1).
  std::vector<std::atomic<bool>> tile_done;
  std::vector<double> split;  // cumulative share of the pair work per thread, 0 .. 1
  std::vector<double> busy;   // seconds each thread worked in the last hand-off

  Impl(const ModelParams& model_in, double dt_in, const ParticleState& state, int threads,
       double skin_in, int crowd_interval_in)
      : model(model_in),
        dt(dt_in),
        skin(skin_in),
        crowd_interval(crowd_interval_in),
        n_agents(state.n_agents),
        time(state.time),
        step_count(state.step),
        team(std::make_unique<WorkerTeam>(useful_threads(threads, state.size()))) {
    particles.load(state, model);
    if (model.grain_contacts()) {
      require(crowd_interval == 1, "crowd_interval", crowd_interval,
              "must be 1 with damped or frictional grain contacts");
      grains = std::make_unique<GrainContacts>(model, state);
    }
    ring_radius = wall_ring_radius(state);
    wall_cos = std::cos(model.wall_omega * dt);
    wall_sin = std::sin(model.wall_omega * dt);
    if (model.wall_omega != 0) set_wall_velocities();
    bin();  // by the state's binning positions, if it has them
    const bool has_accelerations =
        std::any_of(state.a.begin(), state.a.begin() + static_cast<long>(state.n_agents),
                    [](const Vec2& a) { return a.x() != 0 || a.y() != 0; });
    // v_c of a state from a run with a second clock is the one it held; a state without
    // one gets v_c from itself (the accelerations it carries are kept).
    const bool holds_crowd_velocity = state.vc.size() == state.n_agents;
    if (!has_accelerations) {
      evaluate_forces();
    } else if (crowd_interval > 1 && !holds_crowd_velocity) {
      const std::vector<double> ax = particles.ax, ay = particles.ay;
      evaluate_forces();
      particles.ax = ax, particles.ay = ay;
    }
  }

  // Below a few thousand particles per thread a step is shorter than a thread hand-off costs
  // on a busy machine (a descheduled worker stalls the whole step), so small systems run on
  // fewer threads than asked. Results do not depend on the thread count.
  static int useful_threads(int requested, std::size_t particles) {
    constexpr std::size_t kParticlesPerThread = 1000;
    const auto most = static_cast<int>(std::max<std::size_t>(1, particles / kParticlesPerThread));
    return std::clamp(requested, 1, most);
  }

  // The walls' common distance from the origin if they all lie on one circle, else 0.
  static double wall_ring_radius(const ParticleState& state) {
    double lo = std::numeric_limits<double>::max(), hi = 0;
    for (std::size_t k = state.n_agents; k < state.size(); ++k) {
      lo = std::min(lo, state.r[k].norm());
      hi = std::max(hi, state.r[k].norm());
    }
    return state.n_walls() > 0 && hi - lo <= 1e-6 * hi ? hi : 0.0;
  }

  // A rotating wall moves with the drum: v = omega z x r.
  void set_wall_velocities() {
    for (std::size_t s = 0; s < particles.size(); ++s)
      if (!particles.is_agent(s)) set_wall_velocity(s, particles.x.data(), particles.y.data());
  }

  // v = omega z x r, and the momentum the crowd average sees.
  void set_wall_velocity(std::size_t s, const double* x, const double* y) {
    particles.vx[s] = -model.wall_omega * y[s];
    particles.vy[s] = model.wall_omega * x[s];
    particles.update_momenta(s, s + 1);
  }

  // Rotates the walls among slots [begin, end) by wall_omega dt exactly (a rigid rotation,
  // not a drift along the tangent, which would spiral them outwards), in the position
  // buffer (x, y) that the step's drift wrote, after it; returns the larger of `largest`
  // and their largest squared displacement since the last rebuild. Nothing without
  // rotating walls.
  double rotate_walls(std::size_t begin, std::size_t end, double* x, double* y, double largest) {
    if (model.wall_omega == 0) return largest;
    for (std::size_t s = begin; s < end; ++s) {
      if (particles.is_agent(s)) continue;
      const double x_before = x[s], y_before = y[s];
      x[s] = wall_cos * x_before - wall_sin * y_before;
      y[s] = wall_sin * x_before + wall_cos * y_before;
      set_wall_velocity(s, x, y);
      const double dx = x[s] - particles.bx[s], dy = y[s] - particles.by[s];
      largest = max_or_nan(largest, dx * dx + dy * dy);
    }
    return largest;
  }

  void bin() {
    check_arena();
    // The margin keeps every pair within h + skin inside two cells despite round-off.
    const double reach = CrowdKernel::reach(model, skin);
    grid.build(particles, reach / 2, reach, *team);
    if (crowd_interval > 1 || grains)
      contacts.build(particles, grid, (model.d + skin) * (1 + 1e-9), *team);
    share_tiles();
    ++rebuild_count;
  }

  void rebuild() {
    particles.bx = particles.x;
    particles.by = particles.y;
    bin();
  }

  void check_arena() const {
    const std::size_t n = particles.size();
    for (std::size_t s = 0; s < n; ++s) {
      const double x = particles.x[s], y = particles.y[s];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(particles.vx[s]) ||
          !std::isfinite(particles.vy[s]))
        throw BlowUpError("blow-up at t = " + std::to_string(time) + " s: particle " +
                          std::to_string(particles.id[s]) +
                          " has a non-finite position or velocity (is dt too large?)");
      if (ring_radius > 0 && particles.id[s] < n_agents &&
          x * x + y * y > std::pow(ring_radius + model.d / 2, 2))
        throw BlowUpError("agent " + std::to_string(particles.id[s]) + " left the arena at t = " +
                          std::to_string(time) + " s (r = " + std::to_string(std::hypot(x, y)) +
                          " m): contacts too soft for its speed, or dt too large");
    }
  }

  // Each thread takes a contiguous run of a phase's tiles holding about its share of the
  // work (an arena's edge rows are nearly empty, so equal tile counts would not do). The
  // shares depend on the bins alone, so they are set when the bins are built.
  void share_tiles() {
    for (int phase : {0, 1}) {
      std::vector<double>& load = tile_load[phase];
      const std::size_t tiles = CrowdKernel::tiles(grid, phase);
      load.assign(tiles + 1, 0.0);
      for (std::size_t t = 0; t < tiles; ++t)
        load[t + 1] = load[t] + CrowdKernel::tile_cost(grid, phase, t);
    }
    tile_done = std::vector<std::atomic<bool>>(tile_load[0].size() + tile_load[1].size() - 2);
  }

  // Both phases in one hand-off: a thread runs its phase-0 tiles, then its phase-1 tiles,
  // each of which waits only for the two phase-0 tiles whose rows it shares (t and t + 1).
  // Every row still gets its phase-0 sums before its phase-1 sums, so the order of each
  // particle's sums is fixed; and a thread's share is balanced over both phases together.
  // Then, in the same hand-off, rows_done(thread, begin, end) on the slots of each of its
  // tiles' rows as soon as no tile reads or adds to them any more (that tile and the one
  // below): a thread that finishes its pair sums first goes on with its particles.
  template <typename RowsDone>
  void accumulate_pairs(const CrowdKernel& kernel, const RowsDone& rows_done) {
    using clock = std::chrono::steady_clock;
    const auto threads = static_cast<std::size_t>(team->size());
    even_split_unless_sized(split, threads);
    const std::vector<double>&load0 = tile_load[0], &load1 = tile_load[1];
    const std::size_t tiles0 = load0.size() - 1, tiles1 = load1.size() - 1;
    for (std::atomic<bool>& done : tile_done) done.store(false, std::memory_order_relaxed);
    const auto wait = [&](std::size_t tile) {
      while (!tile_done[tile].load(std::memory_order_acquire)) __builtin_ia32_pause();
    };
    const double total = load0.back() + load1.back();
    // Tile boundaries of each thread's share: in phase 0 by its share of phase 0; in phase 1
    // such that the thread's work over both phases is its share of the whole.
    // The tile boundary whose cumulative load is nearest `target` (not the first above it:
    // rounding one way in both phases would give one thread up to two tiles more).
    const auto nearest = [](const std::vector<double>& load, double target) {
      const auto above = std::lower_bound(load.begin(), load.end() - 1, target);
      const auto b = static_cast<std::size_t>(above - load.begin());
      return b > 0 && target - load[b - 1] < load[b] - target ? b - 1 : b;
    };
    const auto boundary0 = [&](std::size_t share) {
      if (share == threads) return tiles0;
      return nearest(load0, load0.back() * split[share]);
    };
    const auto boundary1 = [&](std::size_t share) {
      if (share == 0) return std::size_t{0};
      if (share == threads) return tiles1;
      return nearest(load1, total * split[share] - load0[boundary0(share)]);
    };
    busy.assign(threads, 0.0);
    team->run(threads, [&](int thread, std::size_t, std::size_t) {
      const auto share = static_cast<std::size_t>(thread);
      double& seconds = busy[share];
      const auto timed = [&](int phase, std::size_t t) {
        const auto start = clock::now();
        kernel.accumulate(particles, grid, phase, t);
        seconds += std::chrono::duration<double>(clock::now() - start).count();
      };
      // Top tile first (the next thread's phase 1 starts on it), except on the last thread.
      const std::size_t begin0 = boundary0(share), end0 = boundary0(share + 1);
      const bool downwards = share + 1 < threads;
      for (std::size_t k = begin0; k < end0; ++k) {
        const std::size_t t = downwards ? end0 - 1 - (k - begin0) : k;
        timed(0, t);
        tile_done[2 * t].store(true, std::memory_order_release);
      }
      const std::size_t begin1 = boundary1(share), end1 = boundary1(share + 1);
      for (std::size_t t = begin1; t < end1; ++t) {
        for (std::size_t below : {t, t + 1})
          if (below < tiles0) wait(2 * below);
        timed(1, t);
        tile_done[2 * t + 1].store(true, std::memory_order_release);
      }
      // Its tiles' rows, away from the other threads' tiles first (the last thread's from
      // the top down).
      const auto owns = [&](std::size_t tile) {
        const std::size_t t = tile / 2;
        return tile % 2 == 0 ? t >= begin0 && t < end0 : t >= begin1 && t < end1;
      };
      for (std::size_t k = 0; k < tile_done.size(); ++k) {
        const std::size_t tile = share + 1 == threads ? tile_done.size() - 1 - k : k;
        if (!owns(tile)) continue;
        if (tile > 0) wait(tile - 1);
        const auto row = static_cast<std::size_t>(tile * CrowdKernel::kTileRows);
        const auto end = std::min(row + CrowdKernel::kTileRows, static_cast<std::size_t>(grid.ny));
        rows_done(thread, grid.start[row * grid.nx], grid.start[end * grid.nx]);
      }
    });
    if (threads > 1) rebalance(boundary0, boundary1);
  }

  // The cost model misses cache and memory effects: move the split toward equal busy times.
  template <typename Boundary0, typename Boundary1>
  void rebalance(const Boundary0& boundary0, const Boundary1& boundary1) {
    std::vector<double> work(busy.size());
    for (std::size_t k = 0; k < work.size(); ++k)
      work[k] = tile_load[0][boundary0(k + 1)] - tile_load[0][boundary0(k)] +
                tile_load[1][boundary1(k + 1)] - tile_load[1][boundary1(k)];
    move_toward_equal_times(split, work, busy);
  }

  void evaluate_forces() {
    const CrowdKernel kernel(model);
    particles.update_momenta(0, particles.size());
    accumulate_pairs(kernel, [&](int, std::size_t begin, std::size_t end) {
      kernel.finish(particles, begin, end);
    });
    if (grains) grains->add(particles, contacts, 0.0);
  }

  // advance() with the grain contact law: each step drifts, evaluates the crowd law and
  // then the grain law (which reads every particle's half-step velocity and spin), and
  // kicks, in separate passes (the spins' half kicks around the forces as the velocities').
  void advance_grains(long steps, double trigger, const CrowdKernel& kernel,
                      std::vector<double>& largest) {
    for (long k = 0; k < steps; ++k) {
      team->run(particles.size(), [&](int chunk, std::size_t begin, std::size_t end) {
        const double moved = integrate(particles, begin, end, dt, false, true);
        largest[static_cast<std::size_t>(chunk)] =
            rotate_walls(begin, end, particles.x.data(), particles.y.data(), moved);
      });
      grains->kick(dt);
      double moved = 0;
      for (double chunk : largest) moved = max_or_nan(moved, chunk);
      if (!(moved <= trigger)) rebuild();  // also catches NaN
      std::fill(largest.begin(), largest.end(), 0.0);
      accumulate_pairs(kernel, [&](int, std::size_t begin, std::size_t end) {
        kernel.finish(particles, begin, end);
      });
      grains->add(particles, contacts, dt);
      team->run(particles.size(), [&](int, std::size_t begin, std::size_t end) {
        integrate(particles, begin, end, dt, true, false);
      });
      grains->kick(dt);
      ++step_count;
      time = static_cast<double>(step_count) * dt;
    }
  }

  void advance(long steps) {
    const double trigger = 0.25 * skin * skin;  // (skin/2)^2
    std::vector<double> largest(static_cast<std::size_t>(team->size()));
    const CrowdKernel kernel(model);
    const CrowdForceLaw law(model);
    if (grains) return advance_grains(steps, trigger, kernel, largest);
    const auto drift = [&](int chunk, std::size_t begin, std::size_t end) {
      const double moved = integrate(particles, begin, end, dt, false, true);
      largest[static_cast<std::size_t>(chunk)] =
          rotate_walls(begin, end, particles.x.data(), particles.y.data(), moved);
    };
    bool drifted = false;  // this step's kick and drift done with the last step's kick
    for (long k = 0; k < steps;) {
      // Walls have a = 0: fixed walls keep v = 0; rotating ones get v = omega z x r.
      if (!drifted) team->run(particles.size(), drift);
      double moved = 0;
      for (double chunk : largest) moved = max_or_nan(moved, chunk);
      if (!(moved <= trigger)) rebuild();  // also catches NaN
      std::fill(largest.begin(), largest.end(), 0.0);
      if ((step_count + 1) % crowd_interval == 0) {
        // Each particle's forces and second half kick, and within a call the next step's
        // first half kick and drift, in one pass as its rows' pair sums are complete (the
        // same operations in the same order per particle, so the same numbers).
        drifted = k + 1 < steps;
        accumulate_pairs(kernel, [&](int thread, std::size_t begin, std::size_t end) {
          kernel.finish(particles, begin, end);
          double& most = largest[static_cast<std::size_t>(thread)];
          most = max_or_nan(most, integrate(particles, begin, end, dt, true, drifted));
          if (drifted)
            most = rotate_walls(begin, end, particles.x.data(), particles.y.data(), most);
        });
        ++step_count, ++k;
      } else {
        const long done = held_steps(steps - k, trigger, law, largest, drifted);
        step_count += done, k += done;
      }
      time = static_cast<double>(step_count) * dt;
    }
  }

  // The steps between refreshes from this one (step_count + 1) on, in one hand-off, up to
  // the next refresh, the end of the call (`left` steps) or a step whose drift calls for a
  // rebuild of the bins: each thread takes its run of slots through the contacts on the
  // short list, thrust and drag toward the held v_c, the second half kick and the next
  // step's kick and drift, then waits for the others' largest moves only (every thread
  // decides alike whether to go on). The pass reads every particle's position, so the new
  // ones go to the other of two buffers. Returns the steps done; `largest` gets each thread's
  // largest move of the last drift and `drifted` whether the last step drifted, as in advance().
  long held_steps(long left, double trigger, const CrowdForceLaw& law, std::vector<double>& largest,
                  bool& drifted) {
    const long phase = (step_count % crowd_interval + crowd_interval) % crowd_interval;
    const long to_refresh = crowd_interval - 1 - phase;  // held steps before the next refresh
    const long steps = std::min(left, to_refresh);
    next_x.resize(particles.size()), next_y.resize(particles.size());
    const auto threads = static_cast<std::size_t>(team->size());
    std::vector<std::size_t> runs(threads + 1, particles.size());
    even_split_unless_sized(held_split, threads);
    runs[0] = 0;
    for (std::size_t k = 1; k < threads; ++k) runs[k] = contacts.slot_at_share(held_split[k]);
    long steps_done = 0;  // the same on every thread
    busy.assign(threads, 0.0);
    team->run(threads, [&](int thread, std::size_t, std::size_t) {
      using clock = std::chrono::steady_clock;
      const auto t = static_cast<std::size_t>(thread);
      const std::size_t begin = runs[t], end = runs[t + 1];
      double seconds = 0;  // working, not waiting for the others
      auto start = clock::now();
      double *x = particles.x.data(), *y = particles.y.data();
      double *x_out = next_x.data(), *y_out = next_y.data();
      long step = 0;
      double most = 0;
      for (;;) {
        ++step;
        const bool drift = !(step == steps && step == left);  // the call's last: no drift
        // The momenta m v are read by the next refresh alone: set once, as the stretch's
        // last drift leaves them.
        if (!drift) particles.update_momenta(begin, end);
        const double moved_here =
            held_step(particles, contacts, law, {begin, end, dt, x, y, x_out, y_out}, drift);
        if (!drift) break;
        most = rotate_walls(begin, end, x_out, y_out, moved_here);
        std::swap(x, x_out), std::swap(y, y_out);
        seconds += std::chrono::duration<double>(clock::now() - start).count();
        const double moved = team->largest_of_all(thread, most);
        start = clock::now();
        if (step == steps || !(moved <= trigger)) {  // also on NaN
          particles.update_momenta(begin, end);
          break;
        }
      }
      // Once: the threads' entries share a cache line.
      largest[t] = most;
      if (thread == 0) steps_done = step;
      busy[t] = seconds + std::chrono::duration<double>(clock::now() - start).count();
    });
    if (threads > 1) share_held_work(runs);
    drifted = !(steps_done == steps && steps_done == left);
    const long drifts = drifted ? steps_done : steps_done - 1;
    if (drifts % 2 == 1) particles.x.swap(next_x), particles.y.swap(next_y);
    return steps_done;
  }

  // A thread on a slower CPU (a busy host) gets fewer slots.
  void share_held_work(const std::vector<std::size_t>& runs) {
    std::vector<double> work(busy.size());
    for (std::size_t k = 0; k < work.size(); ++k)
      work[k] = contacts.work_before(runs[k + 1]) - contacts.work_before(runs[k]);
    move_toward_equal_times(held_split, work, busy);
  }
};

Simulation::Simulation(const ModelParams& model, double dt, ParticleState state, int threads,
                       double skin, int crowd_interval)
    : impl_(std::make_unique<Impl>(model, dt, state, threads, skin, crowd_interval)) {}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::advance(long steps) {
  impl_->advance(steps);
}

ParticleState Simulation::state() const {
  ParticleState out;
  impl_->particles.store(out);
  out.n_agents = impl_->n_agents;
  out.time = impl_->time;
  out.step = impl_->step_count;
  if (impl_->crowd_interval > 1) {  // the v_c that the steps up to the next refresh hold
    const CrowdParticles& p = impl_->particles;
    out.vc.resize(impl_->n_agents);
    for (std::size_t s = 0; s < p.size(); ++s)
      if (p.is_agent(s)) out.vc[p.id[s]] = Vec2(p.vcx[s], p.vcy[s]);
  }
  if (impl_->grains) impl_->grains->store(out);
  return out;
}

ForceField Simulation::last_forces() const {
  return impl_->particles.force_field(impl_->n_agents, impl_->model.m);
}

double Simulation::time() const {
  return impl_->time;
}
long Simulation::step() const {
  return impl_->step_count;
}
double Simulation::dt() const {
  return impl_->dt;
}
const ModelParams& Simulation::model() const {
  return impl_->model;
}
std::size_t Simulation::n_agents() const {
  return impl_->n_agents;
}
int Simulation::threads() const {
  return impl_->team->size();
}
void Simulation::set_threads(int threads) {
  threads = Impl::useful_threads(threads, impl_->particles.size());
  if (threads != impl_->team->size()) impl_->team = std::make_unique<WorkerTeam>(threads);
}
long Simulation::rebuilds() const {
  return impl_->rebuild_count;
}

ForceField compute_forces(const ModelParams& model, const ParticleState& state) {
  ParticleState fresh = state;
  fresh.a.assign(state.size(), Vec2::Zero());  // forces at the velocities as given
  Simulation simulation(model, 1.0, fresh, 1);
  return simulation.last_forces();
}

}  // namespace sweep::engine
