// The engine's thread team: each chunk gets its share of [0, n), and largest_of_all gives
// every chunk the same largest value (NaN if any is), round after round and across runs.

#include "worker_team.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

}  // namespace
