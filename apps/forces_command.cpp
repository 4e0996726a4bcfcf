// `sweep forces CONFIG.json --state STATE.csv`: per-agent force and crowd velocity of a state.

#include <iostream>

#include "commands.hpp"
#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/file_checks.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::apps {

void add_forces_command(CLI::App& app) {
  auto config_path = std::make_shared<std::string>();
  auto state_path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "forces",
      "Print each agent's total force [N] and crowd velocity v_c [m/s] for a state, as given "
      "(v_c computed from this state: a refresh, whatever the run's crowd_interval)");
  cmd->add_option("config", *config_path, "Run config (only its \"model\" is used)")->required();
  cmd->add_option("--state", *state_path, "State file (CSV kind,x,y,vx,vy)")->required();
  cmd->callback([config_path, state_path] {
    try {
      const orchestrator::RunConfig config = orchestrator::load_run_config(*config_path);
      std::vector<int> lines;
      const engine::ParticleState state = engine::read_state_csv(*state_path, lines);
      // The same checks as `simulate --initial`: a state without walls, twins or agents
      // outside the ring is refused with its lines, not evaluated.
      engine::check_arena_state(state, lines, config.sim.model.d, *state_path);
      const engine::ForceField field = engine::compute_forces(config.sim.model, state);
      std::cout.precision(17);
      std::cout << "index,fx,fy,vcx,vcy,neighbours\n";
      for (std::size_t k = 0; k < field.force.size(); ++k)
        std::cout << k << ',' << field.force[k].x() << ',' << field.force[k].y() << ','
                  << field.crowd_velocity[k].x() << ',' << field.crowd_velocity[k].y() << ','
                  << field.neighbours[k] << '\n';
    } catch (const std::exception& error) {
      std::cerr << "sweep forces: " << error.what() << '\n';
      throw CLI::RuntimeError(kExitBadInput);
    }
  });
}

}  // namespace sweep::apps
