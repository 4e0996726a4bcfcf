// The engine's own random draws: independent of the standard library's distributions, so a
// seed places agents the same way under libstdc++ and libc++; the first placement of seed 1
// is pinned to numbers committed from this engine.

#include "sweep/engine/random_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "sweep/engine/circular_arena.hpp"

namespace sweep::engine {
namespace {

TEST(RandomStream, UniformIsTheTop53BitsOfTheGenerator) {
  // std::mt19937_64's sequence is fixed by the standard: its 10000th output from the
  // default seed is 9981545732273789042 ([rand.predef]).
  RandomStream stream(std::mt19937_64::default_seed);
  for (int i = 0; i < 9999; ++i) stream.uniform();
  EXPECT_EQ(stream.uniform(), static_cast<double>(9981545732273789042ull >> 11) * 0x1.0p-53);
}

TEST(RandomStream, DrawsStayInRangeAndAreUniform) {
  RandomStream stream(7);
  std::vector<int> counts(3, 0);
  double sum = 0;
  const int n = 30000;
  for (int i = 0; i < n; ++i) {
    const double u = stream.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const std::uint64_t k = stream.below(3);
    ASSERT_LT(k, 3u);
    ++counts[k];
  }
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  for (int c : counts) EXPECT_NEAR(c, n / 3.0, 5 * std::sqrt(n * (1 / 3.0) * (2 / 3.0)));
  EXPECT_EQ(stream.below(1), 0u);
}

TEST(RandomStream, ShuffleIsAPermutationAndEveryOrderOfThreeAppears) {
  RandomStream stream(11);
  std::map<std::vector<int>, int> seen;
  for (int trial = 0; trial < 6000; ++trial) {
    std::vector<int> v = {0, 1, 2};
    stream.shuffle(v);
    ++seen[v];
  }
  ASSERT_EQ(seen.size(), 6u);
  for (const auto& [order, count] : seen) EXPECT_NEAR(count, 1000, 5 * std::sqrt(1000.0)) << count;
  std::vector<int> big(1000);
  std::iota(big.begin(), big.end(), 0);
  stream.shuffle(big);
  std::vector<int> sorted = big;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_FALSE(std::is_sorted(big.begin(), big.end()));
}

TEST(RandomStream, FirstPlacementOfSeedOneIsPinned) {
  SimulationParams params;
  params.arena.R = 3;
  params.arena.seed = 1;
  const ParticleState state = initial_state(params);
  // Committed from engine v4 (RandomStream); a change here changes every run id.
  ASSERT_GT(state.n_agents, 3u);
  EXPECT_EQ(state.r[0], Vec2(-0x1.35dec2ff83412p+1, 0x1.395eb70f12eb8p+0));
  EXPECT_EQ(state.r[state.n_agents - 1], Vec2(0x1.d49419ae77882p+0, -0x1.4d08e71f7ccfp+0));
  EXPECT_EQ(state.v[1], Vec2(-0x1.bf2ed650cc4dap-7, -0x1.95c4950da609p-4));
}

TEST(RandomStream, ADenseSmallArenaIsPlacedForEverySeed) {
  // R/d = 5 at 4 agents/m^2: 79 agents, near the packing limit of their disk; a lattice
  // orientation whose relaxation fails is replaced by another drawn from the same stream.
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SimulationParams params;
    params.arena.R = 2.5;
    params.arena.seed = seed;
    const ParticleState state = initial_state(params);
    ASSERT_EQ(state.n_agents, 79u);
    double closest = 1e9;
    for (std::size_t i = 0; i < state.n_agents; ++i)
      for (std::size_t j = 0; j < i; ++j)
        closest = std::min(closest, (state.r[i] - state.r[j]).norm());
    EXPECT_GE(closest, params.model.d * (1 - 1e-5)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace sweep::engine
