#pragma once
// What `sweep export` does: a run's final state, or the frames its config's frame_interval
// kept, from the database into one file that OVITO, ParaView, ASE or HOOMD's gsd read.
//
// The box of every format: centred at the origin (the arena's centre), Lx = 2 (max |x| + d)
// and Ly = 2 (max |y| + d) over every particle of every exported frame, walls included.
//
// Extended XYZ: per frame a count line, then a comment line of key=value pairs (Lattice =
// the box, Lz = d, with Origin its corner; pbc "F F F"; Properties names the columns; Time,
// Step, Frame, run_id) and one line per particle:
//   species:S:1 (H agent, Si grain, Fe wall: symbols ASE accepts)  pos:R:3 [m] (z = 0)
//   velo:R:3 [m/s] (z = 0)  radius:R:1 [m]  type:S:1 (agent | grain | wall)
//   masses:R:1 [kg] (m; walls too)  momenta:R:3 [kg m/s] (m v: ASE's get_velocities() is v)
//   vc:R:2 [m/s] (the crowd velocity v_c on that state)  panic:R:1 (m beta /
//   (m beta + Cv d |v_c|))
// Slurry runs have no crowd: vc and panic are left out. Walls have vc 0 and panic 0.
// CSV: a final state as the state file `sweep simulate --initial` reads (kind,x,y,vx,vy);
// frames as one table, frame,t_s,kind,x,y,vx,vy,vcx,vcy,panic (kind, vc and panic as in
// XYZ).
// GSD (HOOMD's schema 1.4 in a GSD 2.0 file; docs/database.md): per frame
// configuration/step, /dimensions = 2, /box = [Lx, Ly, 0, 0, 0, 0]; particles/N, /types
// (agent or grain, then wall), /typeid, /mass, /diameter, /position, /velocity (float32, z
// = 0); log/time [s], log/frame (the stored frame index, -1 for a final state), and for
// crowds log/particles/vc (N x 2) and log/particles/panic (float64).
//
// Exit codes, as the rest of sweep: 0 written; 2 bad input (no such run, nothing to export,
// an unusable database or output), nothing written.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"
#include "sweep/orchestrator/store/database_path.hpp"

namespace sweep::results {

enum class TrajectoryFormat { xyz, csv, gsd };

struct ExportOptions {
  std::string run;  ///< run id or a unique start of one
  bool frames = false;
  TrajectoryFormat format = TrajectoryFormat::xyz;
  std::string out;
  bool force = false;  ///< --force: an existing --out file may be replaced
  std::string db_path = orchestrator::kDefaultDatabasePath;
};

int export_run(const ExportOptions& options, std::ostream& out, std::ostream& err);

/// The export's box: centred at the origin, the particles' largest |x| and |y| over all
/// `states`, plus d, on each side.
struct ExportBox {
  double Lx = 0, Ly = 0;
};
ExportBox export_box(const std::vector<const engine::ParticleState*>& states, double d);

/// The symbol of a particle type in extended XYZ's species column.
const char* species_symbol(const std::string& type);

/// One frame in extended XYZ. `crowd`: the state is a crowd's (vc and panic columns, from
/// `model`); `frame` < 0 leaves Frame out. Without `box`, the state's own.
std::string extended_xyz_frame(const engine::ParticleState& state, const engine::ModelParams& model,
                               bool crowd, const std::string& run_id, long frame);
std::string extended_xyz_frame(const engine::ParticleState& state, const engine::ModelParams& model,
                               bool crowd, const std::string& run_id, long frame,
                               const ExportBox& box);

/// The frames (index, state; index -1: a final state) as a GSD file's bytes.
struct ExportFrame {
  long frame = -1;
  const engine::ParticleState* state = nullptr;
};
std::vector<std::uint8_t> gsd_trajectory(const std::vector<ExportFrame>& frames,
                                         const engine::ModelParams& model, bool crowd);

}  // namespace sweep::results
