// Swept values as study files give them: numbers, lists, ranges by step or count.

#include "sweep/orchestrator/config/value_list.hpp"

#include <gtest/gtest.h>

#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

std::vector<double> values(const char* text) {
  return parse_value_list(json::parse(text), "s.json", "/Cv");
}

std::string error_of(const char* text) {
  try {
    values(text);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ValueList, NumberListAndRangeByStep) {
  EXPECT_EQ(values("0.3"), std::vector<double>{0.3});
  EXPECT_EQ(values("[0.5, 0.2, 0.3]"), (std::vector<double>{0.2, 0.3, 0.5}));
  // Round-off is removed: the thesis' 0.20 .. 0.50 by 0.01 gives exactly 31 clean values.
  const std::vector<double> v = values(R"({"from": 0.2, "to": 0.5, "step": 0.01})");
  ASSERT_EQ(v.size(), 31u);
  EXPECT_EQ(v[10], 0.3);
  EXPECT_EQ(v.back(), 0.5);
}

TEST(ValueList, DescendingStepCountLogAndMixedListsMerge) {
  EXPECT_EQ(values(R"({"from": 3, "to": 1, "step": -1})"), (std::vector<double>{1, 2, 3}));
  const std::vector<double> log = values(R"({"from": 0.1, "to": 10, "count": 3, "scale": "log"})");
  ASSERT_EQ(log.size(), 3u);
  EXPECT_DOUBLE_EQ(log[1], 1.0);
  // Coarse far from the jump, fine near it; the shared end point appears once.
  const std::vector<double> mixed =
      values(R"([{"from": 0.2, "to": 1, "step": 0.4}, {"from": 1, "to": 1.2, "step": 0.1}, 5])");
  EXPECT_EQ(mixed, (std::vector<double>{0.2, 0.6, 1, 1.1, 1.2, 5}));
}

TEST(ValueList, RejectsEmptyInvertedZeroAndWrongSignedRanges) {
  EXPECT_NE(error_of("[]").find("s.json: /Cv: empty list"), std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0.3, "to": 0.3, "step": 0.1})").find("empty range"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0.5, "to": 0.2, "step": 0.1})")
                .find("s.json: /Cv/step: = 0.1 goes away from 'to'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0.2, "to": 0.5, "step": -0.1})").find("must be positive"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"from": 0.2, "to": 0.5, "step": 0})").find("/Cv/step: = 0: must be non-zero"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0.2, "to": 0.5})").find("exactly one of 'step' and 'count'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0.2, "to": 0.5, "stpe": 0.1})").find("did you mean 'step'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0, "to": 1, "count": 3, "scale": "log"})").find("log scale"),
            std::string::npos);
  EXPECT_NE(error_of(R"([0.2, "x"])").find("/Cv/1: expected a number"), std::string::npos);
  EXPECT_NE(error_of(R"("0.3")").find("expected a number, a list"), std::string::npos);
  EXPECT_NE(error_of(R"({"from": 0, "to": 1, "step": 1e-9})").find("more than"), std::string::npos);
}

}  // namespace
}  // namespace sweep::orchestrator
