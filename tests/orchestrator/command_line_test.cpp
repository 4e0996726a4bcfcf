// The command line's ecosystem features end to end, through the built binary: frames of a
// run stopped by SIGTERM and resumed are those of a run never stopped, and the resume hint
// repeats --db; --set on run and simulate; --dry-run --dot; "did you mean" for subcommands
// and options; simulate given a study file; query's read-only refusal; --version and the
// provenance stored per run.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "child_process.hpp"
#include "scratch_dir.hpp"
#include "sweep/engine/kernel_variant.hpp"
#include "sweep/orchestrator/store/provenance.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "watch_database.hpp"

namespace sweep::orchestrator {
namespace {

using testing::Finished;
using testing::ScratchDir;
using testing::slurp;
using testing::spawn;
using testing::sweep;
using testing::wait_for;
using testing::wait_for_count;
namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Three chained runs (a forward Cv sweep), each keeping a frame every 0.5 s.
const char* kFramesStudy = R"({
  "name": "frames", "kind": "hysteresis",
  "model": {"R_over_d": 5, "crowd_interval": 1},
  "run": {"steady_state": false, "equilibration_time": 2, "measurement_time": 2,
          "sample_interval": 0.25, "frame_interval": 0.5},
  "R_over_d": [5],
  "directions": ["forward"],
  "Cv": [0.5, 1, 2]
})";

std::map<std::string, std::vector<StoredFrame>> all_frames(const std::string& db) {
  Store store(db, Store::Access::read_only);
  std::map<std::string, std::vector<StoredFrame>> frames;
  for (const auto& row : store.query("SELECT run_id FROM runs").rows)
    frames[*row[0]] = store.frames(*row[0]);
  return frames;
}

TEST(CommandLine, FramesOfAStoppedAndResumedStudyAreThoseOfOneNeverStopped) {
  ScratchDir dir;
  const std::string study = dir.write("frames.json", kFramesStudy);
  const std::string straight = dir.file("straight.db"), stopped_db = dir.file("stopped.db");
  ASSERT_EQ(sweep(dir, {"run", study, "--db", straight, "--jobs", "1"}).code, 0);

  // Checkpoints only on the signal; stop once the first run has kept a frame or two.
  const pid_t pid = spawn(
      dir, {"run", study, "--db", stopped_db, "--jobs", "1", "--checkpoint-interval", "3600"});
  ASSERT_TRUE(wait_for_count(pid, stopped_db, "SELECT COUNT(*) FROM frames", 2,
                             std::chrono::milliseconds(2)));
  kill(pid, SIGTERM);
  const Finished stopped = wait_for(dir, pid);
  if (stopped.code == 130) {  // (on a fast machine the study may have finished first)
    EXPECT_TRUE(contains(stopped.err, "`sweep run " + study + " --db " + stopped_db + "` resumes"))
        << stopped.err;
    const Finished resumed = sweep(dir, {"run", study, "--db", stopped_db, "--jobs", "1"});
    ASSERT_EQ(resumed.code, 0) << resumed.err;
  } else {
    EXPECT_EQ(stopped.code, 0) << stopped.err;
  }
  const auto expected = all_frames(straight), got = all_frames(stopped_db);
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_EQ(got.size(), expected.size());
  for (const auto& [run, frames] : expected) {
    ASSERT_EQ(frames.size(), 9u) << run;  // t = 0, 0.5, ..., 4
    ASSERT_TRUE(got.count(run)) << run;
    ASSERT_EQ(got.at(run).size(), frames.size()) << run;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      EXPECT_EQ(got.at(run)[k].frame, frames[k].frame);
      EXPECT_EQ(got.at(run)[k].state, frames[k].state) << run << " frame " << k;
    }
  }
}

TEST(CommandLine, SetOverridesAStudyFileAndIsCheckedLikeIt) {
  ScratchDir dir;
  const std::string study = dir.write("frames.json", kFramesStudy);
  const Finished plain = sweep(dir, {"run", study, "--dry-run"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_TRUE(contains(plain.out, "3 runs")) << plain.out;
  const Finished two = sweep(dir, {"run", study, "--dry-run", "--set", "Cv=[1, 2]"});
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_TRUE(contains(two.out, "2 runs")) << two.out;
  // A model key replaces its other spelling; the value is checked with its JSON path.
  const Finished bad =
      sweep(dir, {"run", study, "--dry-run", "--set", "model.R=1", "--set", "model.Cv=-3"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, study + " (with --set): /model/Cv")) << bad.err;
  const Finished malformed = sweep(dir, {"run", study, "--dry-run", "--set", "model.Cv"});
  EXPECT_EQ(malformed.code, 2);
  EXPECT_TRUE(contains(malformed.err, "--set 'model.Cv': expected key=value")) << malformed.err;
  EXPECT_FALSE(fs::exists(dir.file("results/sweep.db")));
}

TEST(CommandLine, SetOverridesASimulateConfig) {
  ScratchDir dir;
  const std::string config =
      dir.write("c.json", R"({"model": {"R_over_d": 4, "density": 3, "Cv": 1},
                   "run": {"steady_state": false, "equilibration_time": 0.5,
                           "measurement_time": 0.5, "sample_interval": 0.25}})");
  const Finished f = sweep(dir, {"simulate", config, "--out", dir.file("o"), "--set",
                                 "model.Cv=3.5", "--set", "run.measurement_time=0.75"});
  ASSERT_EQ(f.code, 0) << f.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("o/summary.json")));
  EXPECT_EQ(summary.at("config").at("model").at("Cv"), 3.5);
  EXPECT_EQ(summary.at("config").at("run").at("measurement_time"), 0.75);
  const Finished bad = sweep(dir, {"simulate", config, "--set", "run.sample_intervl=1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, config + " (with --set): /run/sample_intervl: unknown key"))
      << bad.err;
  EXPECT_TRUE(contains(bad.err, "did you mean 'sample_interval'?")) << bad.err;
}

TEST(CommandLine, DryRunDotIsTheRunGraphForGraphviz) {
  ScratchDir dir;
  const std::string study = dir.write("frames.json", kFramesStudy);
  const Finished f = sweep(dir, {"run", study, "--dry-run", "--dot"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(f.out.rfind("digraph \"frames\" {", 0), 0u) << f.out;
  // Three runs, two "starts from" edges along the sweep, one cluster for the branch.
  std::size_t nodes = 0, edges = 0;
  for (std::size_t at = 0; (at = f.out.find("[label=", at)) != std::string::npos; ++at) ++nodes;
  for (std::size_t at = 0; (at = f.out.find(" -> ", at)) != std::string::npos; ++at) ++edges;
  EXPECT_EQ(nodes, 3u) << f.out;
  EXPECT_EQ(edges, 2u) << f.out;
  EXPECT_TRUE(contains(f.out, "subgraph cluster_0")) << f.out;
  EXPECT_TRUE(contains(f.out, "\\nCv=0.5\"]")) << "a label's line break is DOT's \\n\n" << f.out;
  if (std::system("command -v dot >/dev/null 2>&1") == 0) {
    std::ofstream(dir.file("graph.dot")) << f.out;
    EXPECT_EQ(std::system(
                  ("dot -Tsvg " + dir.file("graph.dot") + " -o " + dir.file("graph.svg")).c_str()),
              0);
  }
  const Finished alone = sweep(dir, {"run", study, "--dot"});
  EXPECT_EQ(alone.code, 2);
  EXPECT_TRUE(contains(alone.err, "--dry-run")) << alone.err;
}

TEST(CommandLine, UnknownSubcommandsAndOptionsGetTheClosestKnownOne) {
  ScratchDir dir;
  const Finished sub = sweep(dir, {"rnu", "x.json"});
  EXPECT_EQ(sub.code, 2);
  EXPECT_TRUE(contains(sub.err, "unknown subcommand 'rnu' (did you mean 'run'?)")) << sub.err;
  EXPECT_TRUE(contains(sub.err, "subcommands: simulate, forces")) << sub.err;
  const Finished option = sweep(dir, {"run", "x.json", "--dry-rn"});
  EXPECT_EQ(option.code, 2);
  EXPECT_TRUE(contains(option.err,
                       "unknown option '--dry-rn' for `sweep run` (did you mean "
                       "'--dry-run'?)"))
      << option.err;
  const Finished with_value = sweep(dir, {"plot", "s", "--formt=png"});
  EXPECT_EQ(with_value.code, 2);
  EXPECT_TRUE(contains(with_value.err, "'--formt' for `sweep plot` (did you mean '--format'?)"))
      << with_value.err;
  const Finished far = sweep(dir, {"status", "--xyzzy"});
  EXPECT_EQ(far.code, 2);
  EXPECT_TRUE(contains(far.err, "unknown option '--xyzzy' for `sweep status`; its options:"))
      << far.err;
  // Known options with negative numbers as values are not taken for unknown options.
  const Finished negative = sweep(dir, {"run", "x.json", "--checkpoint-interval", "-1"});
  EXPECT_FALSE(contains(negative.err, "unknown option")) << negative.err;
}

TEST(CommandLine, SimulateGivenAStudyFileNamesSweepRun) {
  ScratchDir dir;
  const std::string study = dir.write("frames.json", kFramesStudy);
  const Finished f = sweep(dir, {"simulate", study, "--out", dir.file("o")});
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(contains(f.err, study + ": a study file")) << f.err;
  EXPECT_TRUE(contains(f.err, "`sweep run " + study + "`")) << f.err;
  EXPECT_FALSE(fs::exists(dir.file("o")));
}

TEST(CommandLine, QueryRefusesWritesAsReadOnlyByDesign) {
  ScratchDir dir;
  const std::string study = dir.write("frames.json", kFramesStudy);
  const std::string db = dir.file("s.db");
  ASSERT_EQ(sweep(dir, {"run", study, "--db", db, "--jobs", "2"}).code, 0);
  const Finished f = sweep(dir, {"query", "DELETE FROM runs", "--db", db});
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(contains(f.err, "read-only by design")) << f.err;
  Store store(db, Store::Access::read_only);
  EXPECT_EQ(*store.query("SELECT COUNT(*) FROM runs").rows[0][0], "3");
  // Each finished run carries the build that ran it.
  const QueryTable provenance =
      store.query("SELECT git_revision, kernel, cpu, compiler, git_dirty FROM run_provenance");
  ASSERT_EQ(provenance.rows.size(), 3u);
  const Provenance& here = this_provenance();
  EXPECT_EQ(*provenance.rows[0][0], here.git_revision);
  EXPECT_EQ(*provenance.rows[0][1], engine::kernel_variant());
  EXPECT_EQ(*provenance.rows[0][2], here.cpu);
  const std::string run_id = *store.query("SELECT run_id FROM runs LIMIT 1").rows[0][0];
  EXPECT_EQ(store.provenance(run_id)->flags, here.flags);
}

TEST(CommandLine, VersionPrintsTheProvenanceOfThisBuild) {
  ScratchDir dir;
  const Finished f = sweep(dir, {"--version"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(f.out.rfind("sweep ", 0), 0u) << f.out;
  const Provenance& here = this_provenance();
  for (const std::string& line :
       {"git revision: " + here.git_revision, "compiler: " + here.compiler,
        "crowd kernel: " + engine::kernel_variant(), "cpu: " + here.cpu, "flags: " + here.flags})
    EXPECT_TRUE(contains(f.out, line)) << line << "\n" << f.out;
  EXPECT_TRUE(contains(here.flags, "-O")) << here.flags;  // the build type's flags are in
  // The revision is the source tree's HEAD when the tree is a git checkout.
  const std::string head_file = dir.file("head.txt");
  const std::string git =
      "git -C " + std::string(SWEEP_SOURCE_DIR) + " rev-parse HEAD > " + head_file + " 2>/dev/null";
  if (std::system(git.c_str()) == 0) {
    std::string head = slurp(head_file);
    head.erase(head.find_last_not_of("\n") + 1);
    // A build older than the checkout (committed since, not rebuilt) names an ancestor.
    const std::string ancestor = "git -C " + std::string(SWEEP_SOURCE_DIR) +
                                 " merge-base --is-ancestor " + here.git_revision +
                                 " HEAD 2>/dev/null";
    if (here.git_revision != head && std::system(ancestor.c_str()) == 0)
      GTEST_SKIP() << "this build is of " << here.git_revision << ", older than HEAD " << head
                   << ": rebuild to check its revision";
    EXPECT_EQ(here.git_revision, head);
    EXPECT_TRUE(here.git_dirty == 0 || here.git_dirty == 1);
  }
}

}  // namespace
}  // namespace sweep::orchestrator
