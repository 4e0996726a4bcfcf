#include "sweep/engine/state_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "reference_forces.hpp"

namespace {

using namespace sweep::engine;
namespace fs = std::filesystem;

fs::path temporary(const std::string& name) {
  return fs::temp_directory_path() / ("sweep_state_io_" + std::to_string(::getpid()) + name);
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string error_of(const fs::path& path) {
  try {
    read_state_csv(path.string());
  } catch (const StateFileError& error) {
    return error.what();
  }
  return "";
}

TEST(StateCsv, RoundTripKeepsEveryBitAndTheWalls) {
  ParticleState s = sweep::test::random_dense_state(6, 0.7, 4);
  const fs::path path = temporary("round.csv");
  write_state_csv(path.string(), s);
  const ParticleState back = read_state_csv(path.string());
  EXPECT_EQ(back.n_agents, s.n_agents);
  EXPECT_EQ(back.r, s.r);
  EXPECT_EQ(back.v, s.v);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "kind,x,y,vx,vy");
  fs::remove(path);
}

TEST(StateCsv, MalformedRowsNameTheLine) {
  const fs::path path = temporary("bad.csv");
  write(path, "kind,x,y,vx,vy\nagent,0,0,0,0\nagent,1,zero,0,0\n");
  EXPECT_NE(error_of(path).find(":3: field 3 ('zero') is not a finite number"), std::string::npos)
      << error_of(path);
  write(path, "kind,x,y,vx,vy\nagent,0,0,0\n");
  EXPECT_NE(error_of(path).find(":2: expected 5 fields"), std::string::npos);
  write(path, "kind,x,y,vx,vy\nperson,0,0,0,0\n");
  EXPECT_NE(error_of(path).find("kind is 'person'; allowed: agent, wall"), std::string::npos);
  write(path, "x,y\n");
  EXPECT_NE(error_of(path).find(":1: header"), std::string::npos);
  write(path, "kind,x,y,vx,vy\nwall,0,0,0,0\n");
  EXPECT_NE(error_of(path).find("no agent rows"), std::string::npos);
  fs::remove(path);
  EXPECT_NE(error_of(path).find("cannot open"), std::string::npos);
}

TEST(Checkpoint, RoundTripIsBitwise) {
  ParticleState s = sweep::test::random_dense_state(6, 0.7, 9);
  s.a.assign(s.size(), Vec2(1.0 / 3.0, -2.0 / 7.0));
  s.r_binned = s.r;
  s.time = 12.345678901234567;
  s.step = 24691;
  const std::vector<std::uint8_t> bytes = encode_checkpoint(s);
  EXPECT_EQ(decode_checkpoint(bytes), s);
  const fs::path path = temporary("state.ckp");
  write_file_atomically(path.string(), bytes);
  EXPECT_EQ(read_file_bytes(path.string()), bytes);
  fs::remove(path);
}

TEST(Checkpoint, RejectsForeignTruncatedAndFutureFiles) {
  const std::vector<std::uint8_t> bytes =
      encode_checkpoint(sweep::test::random_dense_state(4, 0.1, 1));
  std::vector<std::uint8_t> truncated(bytes.begin(), bytes.end() - 5);
  EXPECT_THROW(decode_checkpoint(truncated), StateFileError);
  std::vector<std::uint8_t> foreign = bytes;
  foreign[0] = 'X';
  EXPECT_THROW(decode_checkpoint(foreign), StateFileError);
  std::vector<std::uint8_t> future = bytes;
  future[8] = 99;  // version field
  try {
    decode_checkpoint(future);
    FAIL();
  } catch (const StateFileError& error) {
    EXPECT_NE(std::string(error.what()).find("version 99"), std::string::npos);
  }
}

// Version 1 (before the held crowd velocity): the same layout without the v_c array at the
// end, which a v2 blob of a state without v_c has as a zero count.
TEST(Checkpoint, ReadsVersionOneAndTheHeldCrowdVelocity) {
  sweep::engine::ParticleState state = sweep::test::random_dense_state(4, 0.1, 1);
  std::vector<std::uint8_t> v1 = encode_checkpoint(state);
  ASSERT_EQ(v1[8], 2);
  v1[8] = 1;
  v1.resize(v1.size() - 8);
  EXPECT_EQ(decode_checkpoint(v1), state);
  state.vc.assign(state.n_agents, sweep::engine::Vec2(0.25, -1.5));
  EXPECT_EQ(decode_checkpoint(encode_checkpoint(state)), state);
  state.vc.pop_back();  // not one per agent
  EXPECT_THROW(decode_checkpoint(encode_checkpoint(state)), StateFileError);
}

}  // namespace
