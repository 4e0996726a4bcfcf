#include "sweep/results/trajectory_export.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <vector>

#include "gsd_file.hpp"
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

ExportBox export_box(const std::vector<const ParticleState*>& states, double d) {
  double x = 0, y = 0;
  for (const ParticleState* s : states)
    for (const Vec2& r : s->r) {
      x = std::max(x, std::abs(r.x()));
      y = std::max(y, std::abs(r.y()));
    }
  return {2 * (x + d), 2 * (y + d)};
}

const char* species_symbol(const std::string& type) {
  return type == "agent" ? "H" : type == "grain" ? "Si" : "Fe";
}

std::string extended_xyz_frame(const ParticleState& s, const engine::ModelParams& model, bool crowd,
                               const std::string& run_id, long frame) {
  return extended_xyz_frame(s, model, crowd, run_id, frame, export_box({&s}, model.d));
}

std::string extended_xyz_frame(const ParticleState& s, const engine::ModelParams& model, bool crowd,
                               const std::string& run_id, long frame, const ExportBox& box) {
  const CrowdColumns c = crowd ? crowd_columns(s, model) : CrowdColumns{};
  std::ostringstream out;
  out.precision(17);
  const double Lz = model.d;  // a slab one particle thick, for tools that need a 3-D cell
  out << s.size() << "\n"
      << "Lattice=\"" << box.Lx << " 0 0 0 " << box.Ly << " 0 0 0 " << Lz << "\" Origin=\""
      << -box.Lx / 2 << ' ' << -box.Ly / 2 << ' ' << -Lz / 2 << "\" "
      << "Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:type:S:1:masses:R:1:momenta:R:3"
      << (crowd ? ":vc:R:2:panic:R:1" : "") << " Time=" << s.time << " Step=" << s.step;
  if (frame >= 0) out << " Frame=" << frame;
  out << " run_id=" << run_id << " pbc=\"F F F\"\n";
  const double radius = model.d / 2, m = model.m;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::string type = kind_of(s, k, crowd);
    const Vec2& r = s.r[k];
    const Vec2& v = s.v[k];
    out << species_symbol(type) << ' ' << r.x() << ' ' << r.y() << " 0 " << v.x() << ' ' << v.y()
        << " 0 " << radius << ' ' << type << ' ' << m << ' ' << m * v.x() << ' ' << m * v.y()
        << " 0";
    if (crowd) {
      const bool agent = k < s.n_agents;
      out << ' ' << (agent ? c.vc[k].x() : 0.0) << ' ' << (agent ? c.vc[k].y() : 0.0) << ' '
          << (agent ? c.panic[k] : 0.0);
    }
    out << '\n';
  }
  return out.str();
}

std::vector<std::uint8_t> gsd_trajectory(const std::vector<ExportFrame>& frames,
                                         const engine::ModelParams& model, bool crowd) {
  std::vector<const ParticleState*> states;
  for (const ExportFrame& f : frames) states.push_back(f.state);
  const ExportBox box = export_box(states, model.d);
  gsd::Writer file("sweep", "hoomd", gsd::make_version(1, 4));
  for (const ExportFrame& f : frames) {
    const ParticleState& s = *f.state;
    const std::uint64_t N = s.size();
    file.chunk("configuration/step", 1, 1, std::vector<std::uint64_t>{std::uint64_t(s.step)});
    file.chunk("configuration/dimensions", 1, 1, std::vector<std::uint8_t>{2});
    file.chunk("configuration/box", 6, 1,
               std::vector<float>{float(box.Lx), float(box.Ly), 0, 0, 0, 0});
    file.chunk("particles/N", 1, 1, std::vector<std::uint32_t>{std::uint32_t(N)});
    file.strings("particles/types", {crowd ? "agent" : "grain", "wall"});
    std::vector<std::uint32_t> typeid_(N);
    for (std::size_t k = 0; k < N; ++k) typeid_[k] = k < s.n_agents ? 0 : 1;
    file.chunk("particles/typeid", N, 1, typeid_);
    file.chunk("particles/mass", N, 1, std::vector<float>(N, float(model.m)));
    file.chunk("particles/diameter", N, 1, std::vector<float>(N, float(model.d)));
    std::vector<float> position(3 * N, 0), velocity(3 * N, 0);
    for (std::size_t k = 0; k < N; ++k) {
      position[3 * k] = float(s.r[k].x());
      position[3 * k + 1] = float(s.r[k].y());
      velocity[3 * k] = float(s.v[k].x());
      velocity[3 * k + 1] = float(s.v[k].y());
    }
    file.chunk("particles/position", N, 3, position);
    file.chunk("particles/velocity", N, 3, velocity);
    file.chunk("log/time", 1, 1, std::vector<double>{s.time});
    file.chunk("log/frame", 1, 1, std::vector<std::int64_t>{f.frame});
    if (crowd) {
      const CrowdColumns c = crowd_columns(s, model);
      std::vector<double> vc(2 * N, 0), panic(N, 0);
      for (std::size_t k = 0; k < s.n_agents; ++k) {
        vc[2 * k] = c.vc[k].x();
        vc[2 * k + 1] = c.vc[k].y();
        panic[k] = c.panic[k];
      }
      file.chunk("log/particles/vc", N, 2, vc);
      file.chunk("log/particles/panic", N, 1, panic);
    }
    file.end_frame();
  }
  return file.bytes();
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

    std::vector<const ParticleState*> states;
    for (const orchestrator::StoredFrame& f : frames) states.push_back(&f.state);
    std::string text;
    if (options.format == TrajectoryFormat::gsd) {
      std::vector<ExportFrame> exported;
      for (const orchestrator::StoredFrame& f : frames) exported.push_back({f.frame, &f.state});
      const std::vector<std::uint8_t> bytes = gsd_trajectory(exported, model, crowd);
      text.assign(bytes.begin(), bytes.end());
    } else if (options.format == TrajectoryFormat::xyz) {
      const ExportBox box = export_box(states, model.d);
      for (const orchestrator::StoredFrame& f : frames)
        text += extended_xyz_frame(f.state, model, crowd, run_id, f.frame, box);
    } else if (options.frames) {
      text = frames_csv(frames, model, crowd);
    } else {
      text = engine::state_csv(frames.front().state);
    }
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
