// The engine's thread team: each chunk gets its share of [0, n), and largest_of_all gives
// every chunk the same largest value (NaN if any is), round after round and across runs; an
// exception in a chunk reaches the caller of run() and the team goes on working.

#include "worker_team.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using sweep::engine::WorkerTeam;

TEST(WorkerTeam, EveryChunkGetsItsContiguousShare) {
  WorkerTeam team(3);
  std::vector<int> owner(100, -1);
  team.run(owner.size(), [&](int chunk, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) owner[k] = chunk;
  });
  EXPECT_TRUE(std::is_sorted(owner.begin(), owner.end()));
  EXPECT_EQ(owner.front(), 0);
  EXPECT_EQ(owner.back(), 2);
}

TEST(WorkerTeam, LargestOfAllIsEveryChunksLargestInEveryRound) {
  WorkerTeam team(3);
  const int rounds = 2000;
  for (int run = 0; run < 3; ++run) {
    std::vector<std::vector<double>> seen(3, std::vector<double>(rounds));
    team.run(3, [&](int chunk, std::size_t, std::size_t) {
      for (int r = 0; r < rounds; ++r) {
        // The largest comes from a different chunk each round; in one round one is NaN.
        double value = (r + chunk) % 3 == 0 ? r + 0.5 : r;
        if (r == 777 && chunk == 1) value = std::nan("");
        seen[static_cast<std::size_t>(chunk)][static_cast<std::size_t>(r)] =
            team.largest_of_all(chunk, value);
      }
    });
    for (int r = 0; r < rounds; ++r)
      for (const auto& chunk : seen) {
        if (r == 777)
          EXPECT_TRUE(std::isnan(chunk[static_cast<std::size_t>(r)])) << "round " << r;
        else
          EXPECT_EQ(chunk[static_cast<std::size_t>(r)], r + 0.5) << "round " << r;
      }
  }
}

// A run in which `thrower` throws in round `at` of largest_of_all (the others waiting in it),
// then a clean run whose rounds must be every chunk's largest again. Returns "" or what went
// wrong; without the carrying of exceptions, the throw on a worker thread calls
// std::terminate (the death test below sees the abort).
std::string throw_in_chunk(WorkerTeam& team, int thrower, int at) {
  const int chunks = team.size();
  std::string caught;
  try {
    team.run(static_cast<std::size_t>(chunks), [&](int chunk, std::size_t, std::size_t) {
      for (int r = 0; r < 100; ++r) {
        if (chunk == thrower && r == at) throw std::runtime_error("chunk " + std::to_string(chunk));
        team.largest_of_all(chunk, r);
      }
    });
  } catch (const std::runtime_error& error) {
    caught = error.what();
  }
  if (caught != "chunk " + std::to_string(thrower)) return "caught '" + caught + "'";
  std::vector<double> last(static_cast<std::size_t>(chunks), -1);
  team.run(static_cast<std::size_t>(chunks), [&](int chunk, std::size_t, std::size_t) {
    for (int r = 0; r < 50; ++r)
      last[static_cast<std::size_t>(chunk)] = team.largest_of_all(chunk, r + 0.25 * chunk);
  });
  for (double v : last)
    if (v != 49 + 0.25 * (chunks - 1)) return "after the failure a round gave " + std::to_string(v);
  return "";
}

int exceptions_reach_the_caller() {
  WorkerTeam team(4);
  for (const auto& [thrower, at] : {std::pair{2, 0}, {3, 57}, {0, 10}, {1, 99}}) {
    const std::string wrong = throw_in_chunk(team, thrower, at);
    if (!wrong.empty()) {
      std::fprintf(stderr, "chunk %d throwing in round %d: %s\n", thrower, at, wrong.c_str());
      return 1;
    }
  }
  // A throw outside largest_of_all, in a chunk whose others never wait for it.
  try {
    team.run(1000, [](int chunk, std::size_t, std::size_t) {
      if (chunk == 3) throw std::range_error("no largest_of_all");
    });
    return 2;
  } catch (const std::range_error&) {
  }
  return 0;
}

// In a child process: without the fix the first throw on a worker thread aborts it.
TEST(WorkerTeamDeathTest, AnExceptionInAChunkReachesTheCallerAndTheTeamGoesOn) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(exceptions_reach_the_caller()), ::testing::ExitedWithCode(0), "");
}

}  // namespace
