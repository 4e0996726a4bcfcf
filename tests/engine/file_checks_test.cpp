// Checks on what the engine reads: the checksum seal of stored blobs, input
// files that are folders, devices or too large, and state files no arena run can start from.

#include "sweep/engine/file_checks.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/state_io.hpp"

namespace {

using namespace sweep::engine;
namespace fs = std::filesystem;

ParticleState small_state() {
  ParticleState s;
  s.n_agents = 2;
  s.r = {Vec2(0, 0), Vec2(1, 0), Vec2(2.25, 0), Vec2(0, 2.25), Vec2(-2.25, 0), Vec2(0, -2.25)};
  s.v = {Vec2(0.1, 0), Vec2(0, 0.1), Vec2(0, 0), Vec2(0, 0), Vec2(0, 0), Vec2(0, 0)};
  s.a.assign(s.r.size(), Vec2::Zero());
  s.time = 1.5;
  s.step = 42;
  return s;
}

// small_state's agents in a ring of 30 wall particles on radius 2.25 m (0.47 m apart: fits
// d = 0.5 m), on lines 2, 3, ... of its file.
ParticleState ring_state(std::vector<int>& lines) {
  ParticleState s = small_state();
  s.r.resize(2), s.v.resize(2);
  for (int k = 0; k < 30; ++k) {
    const double phi = 2 * 3.141592653589793 * k / 30;
    s.r.push_back(2.25 * Vec2(std::cos(phi), std::sin(phi)));
    s.v.push_back(Vec2::Zero());
  }
  s.a.assign(s.r.size(), Vec2::Zero());
  lines.clear();
  for (std::size_t k = 0; k < s.r.size(); ++k) lines.push_back(static_cast<int>(k) + 2);
  return s;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const StateFileError& error) {
    return error.what();
  }
  return "";
}

TEST(SealedBlob, RoundTripsAndDecodesSealedOrNot) {
  const ParticleState state = small_state();
  const std::vector<std::uint8_t> payload = encode_checkpoint(state);
  const std::vector<std::uint8_t> sealed = seal_blob(payload);
  EXPECT_TRUE(is_sealed(sealed));
  EXPECT_FALSE(is_sealed(payload));
  EXPECT_EQ(unseal_blob(sealed), payload);
  EXPECT_EQ(unseal_blob(payload), payload);  // written before seals: as it is
  EXPECT_EQ(decode_checkpoint(sealed).r, state.r);
  EXPECT_EQ(decode_checkpoint(payload).r, state.r);
}

TEST(SealedBlob, AnyChangedByteOrLengthIsDamage) {
  const std::vector<std::uint8_t> sealed = seal_blob(encode_checkpoint(small_state()));
  // Every byte after the magic: a flipped bit in the length, the checksum or the payload.
  for (std::size_t k = 8; k < sealed.size(); ++k) {
    std::vector<std::uint8_t> damaged = sealed;
    damaged[k] ^= 0x10;
    EXPECT_NE(error_of([&] { unseal_blob(damaged); }).find("damaged"), std::string::npos) << k;
    EXPECT_NE(error_of([&] { decode_checkpoint(damaged); }), "") << k;
  }
  std::vector<std::uint8_t> truncated(sealed.begin(), sealed.end() - 1);
  EXPECT_NE(error_of([&] { unseal_blob(truncated); }).find("damaged"), std::string::npos);
}

TEST(InputFile, FoldersDevicesAndOversizeAreRefusedByName) {
  const fs::path dir =
      fs::temp_directory_path() / ("sweep_file_checks_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EXPECT_NE(error_of([&] { read_input_file(dir.string(), 1000); }).find("is a folder"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_input_file("/dev/zero", 1000); }).find("special file"),
            std::string::npos);
  const fs::path big = dir / "big.txt";
  std::ofstream(big) << std::string(2000, 'x');
  EXPECT_NE(error_of([&] { read_input_file(big.string(), 1000); }).find("at most 1000"),
            std::string::npos);
  EXPECT_EQ(read_input_file(big.string(), 2000).size(), 2000u);
  EXPECT_NE(error_of([&] { read_state_csv(dir.string()); }).find("is a folder"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ArenaState, RefusesMissingWallsTwinsAndAgentsOutsideNamingTheRows) {
  std::vector<int> lines;
  const ParticleState ring = ring_state(lines);
  EXPECT_EQ(error_of([&] { check_arena_state(ring, lines, 0.5, "s.csv"); }), "");
  ParticleState no_walls = ring;
  no_walls.r.resize(2), no_walls.v.resize(2), no_walls.a.resize(2);
  EXPECT_NE(error_of([&] { check_arena_state(no_walls, lines, 0.5, "s.csv"); }).find("0 wall rows"),
            std::string::npos);
  ParticleState twins = ring;
  twins.r[1] = twins.r[0];
  EXPECT_NE(error_of([&] {
              check_arena_state(twins, lines, 0.5, "s.csv");
            }).find("s.csv:2 and s.csv:3: two particles at the same position"),
            std::string::npos);
  ParticleState outside = ring;
  outside.r[1] = Vec2(3, 0);
  EXPECT_NE(error_of([&] {
              check_arena_state(outside, lines, 0.5, "s.csv");
            }).find("s.csv:3: agent at distance 3"),
            std::string::npos);
  ParticleState far_wall = ring;
  far_wall.r[5] = Vec2(0, -1e6);
  EXPECT_NE(
      error_of([&] { check_arena_state(far_wall, lines, 0.5, "s.csv"); }).find("s.csv:7: wall"),
      std::string::npos);
}

// Walls are particles of the model's d: a state written with another d is refused, naming
// the rows, both ways (walls too far apart for a smaller d, agents half in the wall for a
// larger one); the state as written with its own d passes.
TEST(ArenaState, RefusesWallsThatContradictTheModelsDiameter) {
  SimulationParams params;  // d = 0.5 m, walls d/2 apart
  params.arena.R = 4 * params.model.d;
  const ParticleState state = initial_state(params);
  std::vector<int> lines;
  for (std::size_t k = 0; k < state.size(); ++k) lines.push_back(static_cast<int>(k) + 2);
  EXPECT_EQ(error_of([&] { check_arena_state(state, lines, 0.5, "s.csv"); }), "");
  EXPECT_EQ(error_of([&] { check_arena_state(state, lines, 0.25, "s.csv"); }), "")
      << "walls exactly d apart are the engine's widest spacing";
  const std::string thin = error_of([&] { check_arena_state(state, lines, 0.1, "s.csv"); });
  EXPECT_NE(thin.find("neighbouring wall particles 0.24"), std::string::npos) << thin;
  EXPECT_NE(thin.find("more than the model's d = 0.1 m"), std::string::npos) << thin;
  EXPECT_EQ(thin.rfind("s.csv:", 0), 0u) << "names the rows: " << thin;
  const std::string thick = error_of([&] { check_arena_state(state, lines, 2, "s.csv"); });
  EXPECT_NE(thick.find("less than d/2 = 1 m from the wall ring"), std::string::npos) << thick;
  // One wall row missing opens a gap of two spacings.
  ParticleState gap = state;
  gap.r.erase(gap.r.begin() + static_cast<std::ptrdiff_t>(state.n_agents) + 3);
  gap.v.pop_back(), gap.a.pop_back();
  EXPECT_EQ(error_of([&] { check_arena_state(gap, lines, 0.4, "s.csv"); }).find("s.csv:"), 0u);
  EXPECT_EQ(error_of([&] { check_arena_state(gap, lines, 0.5, "s.csv"); }), "");
}

}  // namespace
