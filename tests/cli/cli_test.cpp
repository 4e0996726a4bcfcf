// End-to-end: the `sweep` executable as a user runs it.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../engine/reference_forces.hpp"
#include "sweep/engine/state_io.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out;  // stdout and stderr together
};

Outcome sweep(const std::string& arguments) {
  const std::string command = std::string(SWEEP_BINARY) + " " + arguments + " 2>&1";
  Outcome outcome;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe)) outcome.out += buffer.data();
  const int status = ::pclose(pipe);
  outcome.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sweep_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path dir_;
};

TEST_F(Cli, ForcesPrintsTheKernelForcesOfAStateAsGiven) {
  sweep::engine::ModelParams model;
  model.Cv = 0.7;
  const sweep::engine::ParticleState state = sweep::test::random_dense_state(8, 0.8, 21);
  const std::string state_file = (dir_ / "state.csv").string();
  sweep::engine::write_state_csv(state_file, state);
  const std::string config = file("model.json", R"({"model": {"Cv": 0.7}})");
  const Outcome r = sweep("forces " + config + " --state " + state_file);
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "index,fx,fy,vcx,vcy,neighbours");
  const auto reference = sweep::test::brute_force_forces(model, state);
  std::size_t rows = 0;
  while (std::getline(lines, line)) {
    std::istringstream row(line);
    std::string field;
    std::vector<double> v;
    while (std::getline(row, field, ',')) v.push_back(std::stod(field));
    ASSERT_EQ(v.size(), 6u);
    const std::size_t i = static_cast<std::size_t>(v[0]);
    EXPECT_NEAR(v[1], reference.force[i].x(), 1e-9 * (1 + reference.force[i].norm()));
    EXPECT_NEAR(v[2], reference.force[i].y(), 1e-9 * (1 + reference.force[i].norm()));
    EXPECT_NEAR(v[3], reference.crowd_velocity[i].x(), 1e-12);
    EXPECT_EQ(static_cast<int>(v[5]), reference.neighbours[i]);
    ++rows;
  }
  EXPECT_EQ(rows, state.n_agents);
}

TEST_F(Cli, SimulateWritesEveryOutputAndChainsFromItsState) {
  const std::string config = file("run.json", R"({
    "model": {"R_over_d": 5, "density": 3, "Cv": 2, "seed": 3},
    "run": {"sample_interval": 0.1, "steady_state": {"min_time": 1, "window": 1, "max_time": 3},
            "measurement_time": 2}})");
  const Outcome r = sweep("simulate " + config + " --out " + (dir_ / "a").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* name :
       {"state.csv", "series.csv", "profiles.csv", "histograms.csv", "msd.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(dir_ / "a" / name)) << name;
  const auto summary = nlohmann::json::parse(std::ifstream(dir_ / "a" / "summary.json"));
  for (const char* key : {"Vavg", "Vavg_err", "G", "speed_over_U", "rotation_sense", "phase",
                          "converged", "steady_time_s", "steps"})
    EXPECT_TRUE(summary.contains(key)) << key;
  const Outcome chained =
      sweep("simulate " + config + " --initial " + (dir_ / "a" / "state.csv").string() + " --out " +
            (dir_ / "b").string());
  ASSERT_EQ(chained.code, 0) << chained.out;
  EXPECT_EQ(sweep::engine::read_state_csv((dir_ / "b" / "state.csv").string()).n_agents,
            sweep::engine::read_state_csv((dir_ / "a" / "state.csv").string()).n_agents);
}

TEST_F(Cli, SimulateRunsASlurryScenario) {
  const std::string drum = file("drum.json", R"({
    "scenario": {"kind": "drum", "D": 0.06, "fill": 0.4, "Fr": 0.3},
    "run": {"steady_state": false, "min_turns": 0.1, "samples_per_turn": 20, "depth_bins": 10}})");
  const Outcome r = sweep("simulate " + drum + " --out " + (dir_ / "d").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("drum: regime "), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(std::ifstream(dir_ / "d" / "summary.json"));
  for (const char* key : {"regime", "omega", "V_s", "fluidized_depth", "grains", "config"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["config"]["scenario"]["kind"], "drum");
  EXPECT_TRUE(fs::exists(dir_ / "d" / "state.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "d" / "profile.csv"));
  const Outcome initial =
      sweep("simulate " + drum + " --initial " + (dir_ / "d" / "state.csv").string() + " --out " +
            (dir_ / "e").string());
  EXPECT_EQ(initial.code, 2) << initial.out;
  EXPECT_NE(initial.out.find("--initial is for crowd configs"), std::string::npos);
}

TEST_F(Cli, BadInputGetsOneClearMessageAndExitCodeTwo) {
  struct Case {
    std::string config, expected;
  };
  const std::vector<Case> cases = {
      {"{\"model\": {\"Cv\": 0.3,}}", "not valid JSON"},
      {R"({"model": {"Cvv": 0.3}})", "/model/Cvv: unknown key 'Cvv' (did you mean 'Cv'?)"},
      {R"({"modle": {}})", "/modle: unknown key 'modle' (did you mean 'model'?)"},
      {R"({"model": {"Cv": "high"}})", "/model/Cv: expected a number, got string \"high\""},
      {R"({"model": {"Cv": -1}})", "/model/Cv: Cv = -1: must be >= 0 Pa s"},
      {R"({"model": {"dt": 0.01}})", "/model/dt: dt = 0.01: must be <= t_contact/10"},
      {R"({"model": {"h": 0.1}})", "/model/h: h = 0.1: must be >= d = 0.5 m"},
      {R"({"model": {"R": 3, "R_over_d": 6}})", "give either 'R' or 'R_over_d'"},
      {R"({"run": {"steady_state": {"windw": 3}}})", "did you mean 'window'?"},
      {R"({"model": {"crowd_interval": 2.5}})",
       "/model/crowd_interval: expected a whole number in [1, 100000] steps, got number 2.5"},
      {R"({"model": {"crowd_interval": 0}})",
       "/model/crowd_interval: = 0: must be a whole number in [1, 100000] steps"},
  };
  for (const Case& c : cases) {
    const std::string path = file("bad.json", c.config);
    const Outcome r = sweep("simulate " + path + " --out " + (dir_ / "x").string());
    EXPECT_EQ(r.code, 2) << c.config << "\n" << r.out;
    EXPECT_NE(r.out.find(path + ": "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in\n"
                                                         << r.out;
  }
  const Outcome missing = sweep("simulate " + (dir_ / "nope.json").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("cannot open"), std::string::npos);
  const std::string good = file("good.json", R"({"model": {}})");
  const std::string csv = file("bad.csv", "kind,x,y,vx,vy\nagent,0,0,0,0\nagent,1,2,3\n");
  const Outcome bad_csv = sweep("forces " + good + " --state " + csv);
  EXPECT_EQ(bad_csv.code, 2);
  EXPECT_NE(bad_csv.out.find(csv + ":3: expected 5 fields"), std::string::npos) << bad_csv.out;
}

}  // namespace
