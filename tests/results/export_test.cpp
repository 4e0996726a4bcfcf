// `sweep export` end to end: a tiny study whose runs keep a frame every second
// (tiny-frames.json), exported as extended XYZ and read back with ASE (an independent
// reader), as GSD read back with python3-gsd (HOOMD's reader), and as CSV read back by the
// engine and by `sweep simulate --initial`; SWEEP_DB as the default --db.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/results/trajectory_export.hpp"
#include "sweep_process.hpp"

namespace sweep::results {
namespace {

using testing::Finished;
using testing::run_sweep;
using testing::ScratchDir;

// The Debian python3 (python3-ase): a pyenv python on PATH may lack it.
std::string debian_python() {
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

bool ase_available() {
  return std::system((debian_python() + " -c 'import ase.io' 2>/dev/null").c_str()) == 0;
}

bool gsd_available() {
  return std::system((debian_python() + " -c 'import gsd.hoomd' 2>/dev/null").c_str()) == 0;
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

class Export : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<ScratchDir>();
    db_ = dir_->file("frames.db");
    const Finished f =
        run_sweep(*dir_, {"run", std::string(SWEEP_RESULTS_TEST_DIR) + "/tiny-frames.json", "--db",
                          db_, "--jobs", "2"});
    ASSERT_EQ(f.code, 0) << f.err;
    orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
    const orchestrator::QueryTable runs =
        store.query("SELECT run_id FROM runs WHERE status = 'done' ORDER BY Cv");
    ASSERT_EQ(runs.rows.size(), 2u);
    run_ = *runs.rows[0][0];
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::vector<orchestrator::StoredFrame> stored_frames() {
    orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
    return store.frames(run_);
  }
  static engine::ModelParams model() {
    orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
    return store.run_config(run_)->sim.model;
  }

  // What the XYZ file must hold, written from the database by this test's own arithmetic.
  static std::string reference_table(const std::vector<orchestrator::StoredFrame>& frames,
                                     const std::string& name) {
    const engine::ModelParams m = model();
    std::ostringstream out;
    out.precision(17);
    out << "frame,time,kind,x,y,vx,vy,vcx,vcy,panic\n";
    for (const orchestrator::StoredFrame& f : frames) {
      const engine::ForceField field = engine::compute_forces(m, f.state);
      for (std::size_t k = 0; k < f.state.size(); ++k) {
        const bool agent = k < f.state.n_agents;
        const engine::Vec2 vc = agent ? field.crowd_velocity[k] : engine::Vec2::Zero();
        const double panic = agent ? m.m * m.beta / (m.m * m.beta + m.Cv * m.d * vc.norm()) : 0;
        out << f.frame << ',' << f.state.time << ',' << (agent ? "agent" : "wall") << ','
            << f.state.r[k].x() << ',' << f.state.r[k].y() << ',' << f.state.v[k].x() << ','
            << f.state.v[k].y() << ',' << vc.x() << ',' << vc.y() << ',' << panic << '\n';
      }
    }
    return dir_->write(name, out.str());
  }

  // The command that checks `file` against `reference` with a check_*.py of this folder.
  static std::string check(const std::string& script, const std::string& file,
                           const std::string& reference) {
    const engine::ModelParams m = model();
    std::string command = debian_python();
    for (const std::string& part :
         {std::string(SWEEP_RESULTS_TEST_DIR) + "/" + script, file, reference, number(m.d)})
      command.append(" ").append(part);
    if (script == "check_gsd.py") command.append(" ").append(number(m.m));
    return command;
  }

  static std::unique_ptr<ScratchDir> dir_;
  static std::string db_, run_;
};
std::unique_ptr<ScratchDir> Export::dir_;
std::string Export::db_, Export::run_;

TEST_F(Export, ARunKeepsAFrameAtTheFirstSampleOfEveryInterval) {
  // 2 s equilibration + 2 s measurement, a sample every 0.25 s (a whole number of steps:
  // 0.2498 s), a frame every 1 s: frames 0..4 at the samples nearest t = 0, 1, 2, 3, 4; the
  // last one is the final state.
  const std::vector<orchestrator::StoredFrame> frames = stored_frames();
  ASSERT_EQ(frames.size(), 5u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].frame, static_cast<std::int64_t>(k));
    EXPECT_NEAR(frames[k].state.time, static_cast<double>(k), 0.125) << "frame " << k;
    if (k > 0) {  // every 4 samples, evenly
      EXPECT_NEAR(frames[k].state.time - frames[k - 1].state.time,
                  frames[1].state.time - frames[0].state.time, 1e-9);
    }
  }
  EXPECT_EQ(frames.front().state.step, 0);
  orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
  EXPECT_EQ(frames.back().state, *store.final_state(run_));
  EXPECT_NE(frames[1].state.r, frames[2].state.r);
}

TEST_F(Export, FramesAsExtendedXyzReadBackWithAse) {
  if (!ase_available())
    GTEST_SKIP() << "python3-ase is not installed (apt-get install python3-ase)";
  const std::string xyz = dir_->file("frames.xyz");
  const Finished f = run_sweep(*dir_, {"export", run_.substr(0, 10), "--frames", "--format", "xyz",
                                       "--out", xyz, "--db", db_});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("5 frames"), std::string::npos) << f.out;
  const std::string reference = reference_table(stored_frames(), "frames-reference.csv");
  EXPECT_EQ(std::system(check("check_extxyz.py", xyz, reference).c_str()), 0);
}

TEST_F(Export, TheFinalStateAsExtendedXyzReadsBackWithAse) {
  if (!ase_available())
    GTEST_SKIP() << "python3-ase is not installed (apt-get install python3-ase)";
  const std::string xyz = dir_->file("final.xyz");
  const Finished f = run_sweep(*dir_, {"export", run_, "--out", xyz, "--db", db_});
  ASSERT_EQ(f.code, 0) << f.err;
  orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
  const std::string reference =
      reference_table({{-1, *store.final_state(run_)}}, "final-reference.csv");
  EXPECT_EQ(std::system(check("check_extxyz.py", xyz, reference).c_str()), 0);
}

TEST_F(Export, FramesAsGsdReadBackWithPythonGsd) {
  if (!gsd_available())
    GTEST_SKIP() << "python3-gsd is not installed (apt-get install python3-gsd)";
  const std::string gsd = dir_->file("frames.gsd");
  const Finished f =
      run_sweep(*dir_, {"export", run_, "--frames", "--format", "gsd", "--out", gsd, "--db", db_});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("5 frames"), std::string::npos) << f.out;
  const std::string reference = reference_table(stored_frames(), "gsd-frames-reference.csv");
  EXPECT_EQ(std::system(check("check_gsd.py", gsd, reference).c_str()), 0);
}

TEST_F(Export, TheFinalStateAsGsdReadsBackWithPythonGsd) {
  if (!gsd_available())
    GTEST_SKIP() << "python3-gsd is not installed (apt-get install python3-gsd)";
  const std::string gsd = dir_->file("final.gsd");
  const Finished f =
      run_sweep(*dir_, {"export", run_, "--format", "gsd", "--out", gsd, "--db", db_});
  ASSERT_EQ(f.code, 0) << f.err;
  orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
  const std::string reference =
      reference_table({{-1, *store.final_state(run_)}}, "gsd-final-reference.csv");
  EXPECT_EQ(std::system(check("check_gsd.py", gsd, reference).c_str()), 0);
}

TEST_F(Export, SweepDbIsTheDefaultDatabase) {
  // The help says so, and a command without --db reads $SWEEP_DB.
  const Finished help = run_sweep(*dir_, {"export", "--help"});
  EXPECT_NE(help.out.find("SWEEP_DB"), std::string::npos) << help.out;
  const Finished query_help = run_sweep(*dir_, {"query", "--help"});
  EXPECT_NE(query_help.out.find("SWEEP_DB"), std::string::npos) << query_help.out;
  const std::string csv = dir_->file("from-env.csv"), out = dir_->file("env-query.txt");
  const std::string env = "cd " + dir_->file("") + " && SWEEP_DB='" + db_ + "' " + SWEEP_BINARY;
  EXPECT_EQ(std::system((env + " export " + run_ + " --format csv --out " + csv).c_str()), 0);
  EXPECT_EQ(engine::read_state_csv(csv).r,
            orchestrator::Store(db_, orchestrator::Store::Access::read_only).final_state(run_)->r);
  EXPECT_EQ(std::system((env + " query 'SELECT COUNT(*) AS n FROM runs' > " + out).c_str()), 0);
  EXPECT_NE(testing::slurp(out).find("\n2\n"), std::string::npos) << testing::slurp(out);
  // --db wins over SWEEP_DB.
  const std::string wrong = "cd " + dir_->file("") + " && SWEEP_DB='" + dir_->file("none.db") +
                            "' " + SWEEP_BINARY + " query --db '" + db_ + "' 'SELECT 1' > " + out;
  EXPECT_EQ(std::system(wrong.c_str()), 0) << testing::slurp(out);
  // An empty SWEEP_DB is as if unset: the default, results/sweep.db, which is not here.
  const std::string empty = "cd " + dir_->file("") + " && SWEEP_DB= " + SWEEP_BINARY + " export " +
                            run_ + " --out x.csv 2> " + out;
  EXPECT_NE(std::system(empty.c_str()), 0);
  EXPECT_NE(testing::slurp(out).find("results/sweep.db"), std::string::npos) << testing::slurp(out);
}

TEST_F(Export, TheFinalStateAsCsvIsAStateFileThatSimulateStartsFrom) {
  const std::string csv = dir_->file("final.csv");
  const Finished f =
      run_sweep(*dir_, {"export", run_, "--format", "csv", "--out", csv, "--db", db_});
  ASSERT_EQ(f.code, 0) << f.err;
  orchestrator::Store store(db_, orchestrator::Store::Access::read_only);
  const engine::ParticleState stored = *store.final_state(run_);
  const engine::ParticleState read = engine::read_state_csv(csv);
  EXPECT_EQ(read.r, stored.r);  // 17 digits: bit for bit
  EXPECT_EQ(read.v, stored.v);
  EXPECT_EQ(read.n_agents, stored.n_agents);
  const std::string config =
      dir_->write("config.json", R"({"model": {"density": 3, "beta": 0.01, "Cv": 0.5},
                        "run": {"steady_state": false, "equilibration_time": 0.5,
                                "measurement_time": 0.5, "sample_interval": 0.25}})");
  const Finished simulated =
      run_sweep(*dir_, {"simulate", config, "--initial", csv, "--out", dir_->file("continued")});
  EXPECT_EQ(simulated.code, 0) << simulated.err;
  EXPECT_TRUE(std::filesystem::exists(dir_->file("continued/state.csv")));
}

TEST_F(Export, FramesAsCsvAreOneTableOfEveryFrame) {
  const std::string csv = dir_->file("frames.csv");
  const Finished f =
      run_sweep(*dir_, {"export", run_, "--frames", "--format", "csv", "--out", csv, "--db", db_});
  ASSERT_EQ(f.code, 0) << f.err;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "frame,t_s,kind,x,y,vx,vy,vcx,vcy,panic");
  const std::vector<orchestrator::StoredFrame> frames = stored_frames();
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, frames.size() * frames.front().state.size());
}

TEST_F(Export, BadInputIsNamedAndWritesNothing) {
  const std::string out = dir_->file("never.xyz");
  const Finished unknown = run_sweep(*dir_, {"export", "ffffffff", "--out", out, "--db", db_});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("no run 'ffffffff'"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find(db_), std::string::npos) << unknown.err;
  const Finished missing_db =
      run_sweep(*dir_, {"export", run_, "--out", out, "--db", dir_->file("none.db")});
  EXPECT_EQ(missing_db.code, 2);
  EXPECT_NE(missing_db.err.find("none.db"), std::string::npos) << missing_db.err;
  const Finished format =
      run_sweep(*dir_, {"export", run_, "--format", "pdb", "--out", out, "--db", db_});
  EXPECT_EQ(format.code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Export, ARunWithoutFramesSaysHowToGetThem) {
  ScratchDir dir;
  const std::string db = dir.file("plain.db");
  // The same study without frames: its runs have other ids (frame_interval is in the config).
  const Finished run =
      run_sweep(dir, {"run", std::string(SWEEP_RESULTS_TEST_DIR) + "/tiny-frames.json", "--db", db,
                      "--set", "run.frame_interval=0", "--set", "Cv=[0.5]", "--jobs", "2"});
  ASSERT_EQ(run.code, 0) << run.err;
  orchestrator::Store store(db, orchestrator::Store::Access::read_only);
  const std::string id = *store.query("SELECT run_id FROM runs").rows.at(0).at(0);
  EXPECT_NE(id, run_);
  const Finished f =
      run_sweep(dir, {"export", id, "--frames", "--out", dir.file("x.xyz"), "--db", db});
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("frame_interval"), std::string::npos) << f.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.xyz")));
}

TEST(ExtendedXyz, ASlurryFrameHasGrainsAndNoCrowdColumns) {
  engine::ParticleState s;
  s.r = {{0.1, 0.2}, {0.3, 0.4}};
  s.v = {{1, 2}, {0, 0}};
  s.a = {{0, 0}, {0, 0}};
  s.n_agents = 1;
  const std::string text = extended_xyz_frame(s, engine::ModelParams{}, false, "abc", 3);
  EXPECT_EQ(text.substr(0, 2), "2\n");
  EXPECT_NE(text.find(" Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:type:S:1:masses:R:1:"
                      "momenta:R:3 "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(" Frame=3 run_id=abc"), std::string::npos);
  // The box: 2 (max |x| + d) by 2 (max |y| + d) by d, its corner at -half of it.
  const engine::ModelParams m;
  const std::string lattice = "Lattice=\"" + number(2 * (0.3 + m.d)) + " 0 0 0 " +
                              number(2 * (0.4 + m.d)) + " 0 0 0 " + number(m.d) + "\" Origin=\"" +
                              number(-(0.3 + m.d)) + " " + number(-(0.4 + m.d)) + " " +
                              number(-m.d / 2) + "\" ";
  EXPECT_EQ(text.substr(2, lattice.size()), lattice) << text;
  EXPECT_NE(text.find("\nSi 0.10000000000000001 0.20000000000000001 0 1 2 0 " + number(m.d / 2) +
                      " grain " + number(m.m) + " " + number(m.m) + " " + number(2 * m.m) + " 0\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nFe 0.29999999999999999 0.40000000000000002 0 0 0 0 "), std::string::npos)
      << text;
  EXPECT_EQ(species_symbol("agent"), std::string("H"));
}

}  // namespace
}  // namespace sweep::results
