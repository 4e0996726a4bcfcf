#include "sweep/orchestrator/config/value_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/config/text_format.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

// Large enough for any thesis sweep, small enough to catch a step typed as 1e-9.
constexpr long kMaxValues = 100000;

// from + i * step accumulates round-off (0.30000000000000004); users expect 0.3.
double round_to_12_digits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", x);
  return std::strtod(text, nullptr);
}

double finite_number(const json& value, const std::string& file, const std::string& path) {
  if (!value.is_number())
    fail(file, path,
         std::string("expected a number, got ") + value.type_name() + " " + value.dump());
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail(file, path, "must be a finite number");
  return x;
}

void append_range(const json& range, const std::string& file, const std::string& path,
                  std::vector<double>& out) {
  reject_unknown_keys(range, {"from", "to", "step", "count", "scale"}, file, path);
  for (const char* key : {"from", "to"})
    if (!range.contains(key))
      fail(file, path,
           std::string("missing '") + key +
               "'; a range is {\"from\": A, \"to\": B, \"step\": S} or "
               "{\"from\": A, \"to\": B, \"count\": N, \"scale\": \"log\"}");
  const double from = finite_number(range.at("from"), file, path + "/from");
  const double to = finite_number(range.at("to"), file, path + "/to");
  const bool has_step = range.contains("step");
  const bool has_count = range.contains("count");
  if (has_step == has_count) fail(file, path, "give exactly one of 'step' and 'count'");
  if (from == to)
    fail(file, path,
         "empty range: from = to = " + format_value(from) + "; give a list [" + format_value(from) +
             "] for a single value");

  std::string scale = "linear";
  if (range.contains("scale")) {
    const json& s = range.at("scale");
    if (!s.is_string() || (s != "linear" && s != "log"))
      fail(file, path + "/scale", "= " + s.dump() + ": allowed values: \"linear\", \"log\"");
    scale = s.get<std::string>();
    if (has_step) fail(file, path + "/scale", "a scale goes with 'count', not with 'step'");
  }

  if (has_step) {
    const double step = finite_number(range.at("step"), file, path + "/step");
    if (step == 0) fail(file, path + "/step", "= 0: must be non-zero");
    if ((to - from) * step < 0)
      fail(file, path + "/step",
           "= " + format_value(step) + " goes away from 'to' (from " + format_value(from) + " to " +
               format_value(to) + "): must be " + (to > from ? "positive" : "negative"));
    // The small slack keeps 'to' itself when (to - from) / step is an integer up to round-off.
    const double intervals = (to - from) / step;
    if (intervals + 1 > kMaxValues)
      fail(
          file, path + "/step",
          "= " + format_value(step) + " gives more than " + std::to_string(kMaxValues) + " values");
    const long n = static_cast<long>(std::floor(intervals + 1e-9));
    for (long i = 0; i <= n; ++i) out.push_back(round_to_12_digits(from + i * step));
    return;
  }

  const json& count_value = range.at("count");
  if (!count_value.is_number_integer() || count_value.get<long>() < 2 ||
      count_value.get<long>() > kMaxValues)
    fail(file, path + "/count",
         "= " + count_value.dump() + ": must be a whole number in [2, " +
             std::to_string(kMaxValues) + "]");
  const long count = count_value.get<long>();
  if (scale == "log" && (from <= 0 || to <= 0))
    fail(file, path,
         "a log scale needs from > 0 and to > 0, got from = " + format_value(from) +
             ", to = " + format_value(to));
  for (long i = 0; i < count; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(count - 1);
    const double x = scale == "log" ? from * std::pow(to / from, s) : from + s * (to - from);
    out.push_back(round_to_12_digits(x));
  }
}

}  // namespace

std::vector<double> parse_value_list(const json& spec, const std::string& file,
                                     const std::string& json_path) {
  std::vector<double> values;
  if (spec.is_number()) {
    values.push_back(finite_number(spec, file, json_path));
  } else if (spec.is_object()) {
    append_range(spec, file, json_path, values);
  } else if (spec.is_array()) {
    if (spec.empty()) fail(file, json_path, "empty list: give at least one value");
    for (std::size_t i = 0; i < spec.size(); ++i) {
      const std::string path = json_path + "/" + std::to_string(i);
      if (spec[i].is_object())
        append_range(spec[i], file, path, values);
      else
        values.push_back(finite_number(spec[i], file, path));
    }
  } else {
    fail(file, json_path,
         std::string("expected a number, a list of numbers or a range {\"from\", \"to\", "
                     "\"step\"}, got ") +
             spec.type_name() + " " + spec.dump());
  }
  std::sort(values.begin(), values.end());
  const auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
  };
  values.erase(std::unique(values.begin(), values.end(), same), values.end());
  return values;
}

}  // namespace sweep::orchestrator
