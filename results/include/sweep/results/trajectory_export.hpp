#pragma once
// What `sweep export` does: a run's final state, or the frames its config's frame_interval
// kept, from the database into one file that OVITO, ParaView or ASE read.
//
// Extended XYZ: per frame a count line, then a comment line of key=value pairs (Properties
// names the columns; Time, Step, Frame, run_id) and one line per particle:
//   type:S:1 (agent | grain | wall)  pos:R:3 [m] (z = 0)  velo:R:3 [m/s] (z = 0)  radius:R:1 [m]
//   vc:R:2 [m/s] (the crowd velocity v_c on that state)  panic:R:1 (m beta /
//   (m beta + Cv d |v_c|))
// Slurry runs have no crowd: vc and panic are left out. Walls have vc 0 and panic 0.
// CSV: a final state as the state file `sweep simulate --initial` reads (kind,x,y,vx,vy);
// frames as one table, frame,t_s,kind,x,y,vx,vy,vcx,vcy,panic (kind, vc and panic as in
// XYZ).
//
// Exit codes, as the rest of sweep: 0 written; 2 bad input (no such run, nothing to export,
// an unusable database or output), nothing written.

#include <iosfwd>
#include <string>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"
#include "sweep/orchestrator/store/database_path.hpp"

namespace sweep::results {

enum class TrajectoryFormat { xyz, csv };

struct ExportOptions {
  std::string run;  ///< run id or a unique start of one
  bool frames = false;
  TrajectoryFormat format = TrajectoryFormat::xyz;
  std::string out;
  bool force = false;  ///< --force: an existing --out file may be replaced
  std::string db_path = orchestrator::kDefaultDatabasePath;
};

int export_run(const ExportOptions& options, std::ostream& out, std::ostream& err);

/// One frame in extended XYZ. `crowd`: the state is a crowd's (vc and panic columns, from
/// `model`); `frame` < 0 leaves Frame out.
std::string extended_xyz_frame(const engine::ParticleState& state, const engine::ModelParams& model,
                               bool crowd, const std::string& run_id, long frame);

}  // namespace sweep::results
