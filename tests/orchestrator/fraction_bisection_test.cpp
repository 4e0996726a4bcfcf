// The critical-fraction search against a test double with a known threshold.

#include "sweep/orchestrator/studies/fraction_bisection.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sweep::orchestrator {
namespace {

// Drives a search to the end, k probes per round, answering "transitioned" for f >= threshold.
std::size_t search(FractionBisection& b, double threshold, int k) {
  std::size_t rounds = 0;
  while (!b.done()) {
    const std::vector<double> probes = b.next(k);
    EXPECT_FALSE(probes.empty());
    if (probes.empty()) break;
    for (double f : probes) b.issued(f);
    EXPECT_TRUE(b.next(k).empty()) << "no new probes while a round is in flight";
    for (double f : probes) b.record(f, f >= threshold);
    ++rounds;
  }
  return rounds;
}

TEST(FractionBisection, ConvergesToAKnownThresholdForAnyK) {
  for (int k : {1, 2, 3, 4, 7}) {
    FractionBisection b(0.0, 1.0, 0.01, true);
    const std::size_t rounds = search(b, 0.237, k);
    ASSERT_EQ(b.verdict(), FractionBisection::Verdict::found) << k;
    EXPECT_LE(b.low(), 0.237);
    EXPECT_GT(b.high(), 0.237);
    EXPECT_LE(b.high() - b.low(), 0.01 + 1e-12);
    EXPECT_NEAR(b.critical(), 0.237, 0.005);
    // k-section: rounds fall like log(1/tol) / log(k + 1), plus the round at the two ends.
    EXPECT_LE(rounds, 1 + static_cast<std::size_t>(std::ceil(std::log(100.0) / std::log(k + 1.0))))
        << k;
  }
}

TEST(FractionBisection, EndsFirstThenAboveOrBelowTheBracket) {
  FractionBisection b(0.1, 0.5, 0.01, true);
  EXPECT_EQ(b.next(1), (std::vector<double>{0.1, 0.5}));
  b.record(0.1, false);
  b.record(0.5, false);
  EXPECT_EQ(b.verdict(), FractionBisection::Verdict::above_bracket);
  EXPECT_TRUE(b.next(4).empty());

  FractionBisection c(0.1, 0.5, 0.01, true);
  c.record(0.1, true);
  c.record(0.5, true);
  EXPECT_EQ(c.verdict(), FractionBisection::Verdict::below_bracket);
}

TEST(FractionBisection, WithoutVerificationStartsInside) {
  FractionBisection b(0.0, 0.8, 0.1, false);
  EXPECT_EQ(b.next(1), std::vector<double>{0.4});
  const std::vector<double> three = b.next(3);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_NEAR(three[0], 0.2, 1e-12);
  EXPECT_NEAR(three[2], 0.6, 1e-12);
  search(b, 0.5, 1);
  EXPECT_EQ(b.verdict(), FractionBisection::Verdict::found);
  EXPECT_NEAR(b.critical(), 0.5, 0.05);
}

TEST(FractionBisection, BracketFollowsFromOutcomesInAnyOrder) {
  // A resumed session re-records outcomes in whatever order: same bracket.
  FractionBisection a(0, 1, 0.01, true), b(0, 1, 0.01, true);
  const std::vector<std::pair<double, bool>> outcomes = {
      {0, false}, {1, true}, {0.5, true}, {0.25, false}, {0.375, true}};
  for (const auto& [f, yes] : outcomes) a.record(f, yes);
  for (auto it = outcomes.rbegin(); it != outcomes.rend(); ++it) b.record(it->first, it->second);
  EXPECT_EQ(a.low(), 0.25);
  EXPECT_EQ(a.high(), 0.375);
  EXPECT_EQ(b.low(), a.low());
  EXPECT_EQ(b.high(), a.high());
  // A "no" above the smallest "yes" contradicts monotonicity: counted, not followed.
  a.record(0.75, false);
  EXPECT_EQ(a.high(), 0.375);
  EXPECT_EQ(a.contradictions(), 1u);
}

TEST(FractionBisection, NoMoreProbesThanTheToleranceNeeds) {
  FractionBisection b(0.0, 0.3, 0.1, false);
  EXPECT_EQ(b.next(16).size(), 2u);  // two points split 0.3 into thirds of 0.1
}

}  // namespace
}  // namespace sweep::orchestrator
