#include "sweep/results/trajectory_export.hpp"

#include <filesystem>
#include <ostream>
#include <sstream>
#include <vector>

#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/results/output_file.hpp"

namespace sweep::results {
namespace {

using engine::ParticleState;
using engine::Vec2;

// Per agent: v_c on the state as stored, and the panic factor it gives.
struct CrowdColumns {
  std::vector<Vec2> vc;
  std::vector<double> panic;
};

CrowdColumns crowd_columns(const ParticleState& state, const engine::ModelParams& model) {
  const engine::ForceField field = engine::compute_forces(model, state);
  CrowdColumns c;
  c.vc = field.crowd_velocity;
  const double mb = model.m * model.beta, cd = model.Cv * model.d;
  for (const Vec2& vc : c.vc) {
    const double denominator = mb + cd * vc.norm();
    c.panic.push_back(denominator > 0 ? mb / denominator : 1.0);  // as the radial profile's
  }
  return c;
}

// A slurry's moving particles are grains; the state file calls them agents either way.
std::string kind_of(const ParticleState& state, std::size_t k, bool crowd) {
  return k >= state.n_agents ? "wall" : crowd ? "agent" : "grain";
}

std::string frames_csv(const std::vector<orchestrator::StoredFrame>& frames,
                       const engine::ModelParams& model, bool crowd) {
  std::ostringstream out;
  out.precision(17);
  out << "frame,t_s,kind,x,y,vx,vy" << (crowd ? ",vcx,vcy,panic" : "") << "\n";
  for (const orchestrator::StoredFrame& frame : frames) {
    const ParticleState& s = frame.state;
    const CrowdColumns c = crowd ? crowd_columns(s, model) : CrowdColumns{};
    for (std::size_t k = 0; k < s.size(); ++k) {
      out << frame.frame << ',' << s.time << ',' << kind_of(s, k, crowd) << ',' << s.r[k].x() << ','
          << s.r[k].y() << ',' << s.v[k].x() << ',' << s.v[k].y();
      if (crowd) {
        const bool agent = k < s.n_agents;
        out << ',' << (agent ? c.vc[k].x() : 0.0) << ',' << (agent ? c.vc[k].y() : 0.0) << ','
            << (agent ? c.panic[k] : 0.0);
      }
      out << '\n';
    }
  }
  return out.str();
}

}  // namespace

std::string extended_xyz_frame(const ParticleState& s, const engine::ModelParams& model, bool crowd,
                               const std::string& run_id, long frame) {
  const CrowdColumns c = crowd ? crowd_columns(s, model) : CrowdColumns{};
  std::ostringstream out;
  out.precision(17);
  out << s.size() << "\n"
      << "Properties=type:S:1:pos:R:3:velo:R:3:radius:R:1" << (crowd ? ":vc:R:2:panic:R:1" : "")
      << " Time=" << s.time << " Step=" << s.step;
  if (frame >= 0) out << " Frame=" << frame;
  out << " run_id=" << run_id << " pbc=\"F F F\"\n";
  const double radius = model.d / 2;
  for (std::size_t k = 0; k < s.size(); ++k) {
    out << kind_of(s, k, crowd) << ' ' << s.r[k].x() << ' ' << s.r[k].y() << " 0 " << s.v[k].x()
        << ' ' << s.v[k].y() << " 0 " << radius;
    if (crowd) {
      const bool agent = k < s.n_agents;
      out << ' ' << (agent ? c.vc[k].x() : 0.0) << ' ' << (agent ? c.vc[k].y() : 0.0) << ' '
          << (agent ? c.panic[k] : 0.0);
    }
    out << '\n';
  }
  return out.str();
}

int export_run(const ExportOptions& options, std::ostream& out, std::ostream& err) {
  try {
    if (!std::filesystem::exists(options.db_path))
      throw orchestrator::StoreError(options.db_path + ": no such database (--db)");
    // Before anything is read: --out may not name the database (output_file.hpp).
    const OutputFileRules rules{options.force, database_files(options.db_path)};
    check_output_file(options.out, rules);
    orchestrator::Store store(options.db_path, orchestrator::Store::Access::read_only);
    const std::string run_id = store.resolve_run_id(options.run);
    const std::optional<orchestrator::RunConfig> config = store.run_config(run_id);
    if (!config) throw orchestrator::StoreError(options.db_path + ": no run " + run_id);
    const bool crowd = !config->is_slurry();
    const engine::ModelParams& model = config->sim.model;

    std::vector<orchestrator::StoredFrame> frames;
    if (options.frames) {
      frames = store.frames(run_id);
      if (frames.empty()) {
        err << "error: " << options.db_path << ": run " << run_id
            << " kept no frames; set \"frame_interval\" (s) in its config's \"run\" block and "
               "run it again (it is then a new run)\n";
        return 2;
      }
    } else {
      std::optional<ParticleState> final_state = store.final_state(run_id);
      if (!final_state) {
        err << "error: " << options.db_path << ": run " << run_id
            << " has no final state (not done, or its study's \"output\" did not keep "
               "final_states); --frames exports the frames it kept\n";
        return 2;
      }
      frames.push_back({-1, std::move(*final_state)});
    }

    std::string text;
    if (options.format == TrajectoryFormat::xyz) {
      for (const orchestrator::StoredFrame& f : frames)
        text += extended_xyz_frame(f.state, model, crowd, run_id, f.frame);
    } else if (options.frames) {
      text = frames_csv(frames, model, crowd);
    }
    if (options.format == TrajectoryFormat::csv && !options.frames)
      text = engine::state_csv(frames.front().state);
    write_output_file(options.out, text, rules);
    out << "wrote " << options.out << ": run " << run_id << ", "
        << (options.frames ? std::to_string(frames.size()) + " frames" : std::string("final state"))
        << ", " << frames.front().state.n_agents << " " << (crowd ? "agents" : "grains") << " and "
        << frames.front().state.n_walls() << " wall particles\n";
    return 0;
  } catch (const orchestrator::StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  } catch (const OutputFileError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    err << "error: " << options.out << ": " << error.what() << "\n";
    return 2;
  }
}

}  // namespace sweep::results
