// Checks on what the engine reads: the checksum seal of stored blobs, input
// files that are folders, devices or too large, and state files no arena run can start from.

#include "sweep/engine/file_checks.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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
  const std::vector<int> lines = {2, 3, 4, 5, 6, 7};
  EXPECT_EQ(error_of([&] { check_arena_state(small_state(), lines, 0.5, "s.csv"); }), "");
  ParticleState no_walls = small_state();
  no_walls.r.resize(2), no_walls.v.resize(2), no_walls.a.resize(2);
  EXPECT_NE(error_of([&] { check_arena_state(no_walls, lines, 0.5, "s.csv"); }).find("0 wall rows"),
            std::string::npos);
  ParticleState twins = small_state();
  twins.r[1] = twins.r[0];
  EXPECT_NE(error_of([&] {
              check_arena_state(twins, lines, 0.5, "s.csv");
            }).find("s.csv:2 and s.csv:3: two particles at the same position"),
            std::string::npos);
  ParticleState outside = small_state();
  outside.r[1] = Vec2(3, 0);
  EXPECT_NE(error_of([&] {
              check_arena_state(outside, lines, 0.5, "s.csv");
            }).find("s.csv:3: agent at distance 3"),
            std::string::npos);
  ParticleState far_wall = small_state();
  far_wall.r[5] = Vec2(0, -1e6);
  EXPECT_NE(
      error_of([&] { check_arena_state(far_wall, lines, 0.5, "s.csv"); }).find("s.csv:7: wall"),
      std::string::npos);
}

}  // namespace
