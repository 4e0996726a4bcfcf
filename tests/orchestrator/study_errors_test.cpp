// Every kind of bad study input gives one message that names the file, the JSON path of
// the field and what is allowed (with the closest known key or value where one is near).

#include <gtest/gtest.h>

#include "expect_message.hpp"
#include "scratch_dir.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

const char* kHysteresis = R"({
  "name": "h", "kind": "hysteresis",
  "model": {"R_over_d": 5},
  "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
  "R_over_d": [4],
  "Cv": {"from": 0.5, "to": 2.5, "step": 1}
})";

const char* kGrid = R"({
  "name": "g", "kind": "grid", "model": {"R_over_d": 4},
  "axes": {"Cv": [0.5, 1], "beta": [0.01, 0.02]}
})";

const char* kImpulse = R"({
  "name": "i", "kind": "impulse_bisection", "model": {"R_over_d": 5}, "Cv": 1,
  "base": {"backward_from_Cv": 4}, "modes": ["dispersed"], "u": [1],
  "probe": {"duration": 4, "measure": 1}
})";

// The message of parsing `base` with `edit` applied (a JSON merge patch), "" if it parses.
std::string error_of(const char* base, const char* patch) {
  json document = json::parse(base);
  document.merge_patch(json::parse(patch));
  try {
    parse_study(document, "studies/x.json");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(StudyErrors, ValidStudiesParse) {
  EXPECT_EQ(error_of(kHysteresis, "{}"), "");
  EXPECT_EQ(error_of(kGrid, "{}"), "");
  EXPECT_EQ(error_of(kImpulse, "{}"), "");
}

TEST(StudyErrors, NotJsonNamesFileAndPosition) {
  testing::ScratchDir dir;
  const std::string file = dir.write("broken.json", "{\"name\": \"h\", \"kind\": }");
  try {
    load_study(file);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_MESSAGE(error.what(), "broken.json", "not valid JSON", "line 1");
  }
  try {
    load_study(dir.file("missing.json"));
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_MESSAGE(error.what(), "missing.json", "cannot open");
  }
}

TEST(StudyErrors, MissingFields) {
  json document = json::parse(kHysteresis);
  document.erase("name");
  try {
    parse_study(document, "studies/x.json");
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_MESSAGE(error.what(), "studies/x.json: /name: missing");
  }
  document = json::parse(kHysteresis);
  document.erase("kind");
  try {
    parse_study(document, "studies/x.json");
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_MESSAGE(error.what(), "/kind: missing", "hysteresis, grid, impulse_bisection");
  }
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": null})"), "studies/x.json: /Cv: missing");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"R_over_d": null})"), "/R_over_d: missing");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": null})"), "/axes: missing");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"probe": null})"), "/probe: missing");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"probe": {"duration": null}})"),
                 "/probe/duration: missing");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"base": null})"), "/base/backward_from_Cv: missing");
}

TEST(StudyErrors, WrongTypes) {
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"name": 3})"), "/name: expected a string");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"name": "a b"})"), "/name:", "letters, digits");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"kind": 1})"), "/kind: expected a string");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": "0.3"})"), "/Cv: expected a number, a list");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"model": {"Cv": "x"}})"),
                 "/model/Cv: expected a number");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"seeds": [1, -2]})"), "/seeds/1:", "whole number");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"seeds": [1, 1]})"), "/seeds/1:", "twice");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"directions": "forward"})"),
                 "/directions:", "\"forward\" and/or \"backward\"");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"output": {"msd": 1}})"),
                 "/output/msd:", "true or false");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": [1]})"), "/axes: expected a non-empty object");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"Cv": [1, 2]})"), "/Cv: expected one number");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"modes": "centre"})"), "/modes: expected a non-empty list");
}

TEST(StudyErrors, UnknownKeysSuggestTheClosest) {
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cvv": 1})"), "studies/x.json: /Cvv: unknown key 'Cvv'",
                 "did you mean 'Cv'?", "allowed keys:");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"model": {"bta": 0.01}})"),
                 "/model/bta:", "did you mean 'beta'?");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"run": {"mesurement_time": 2}})"),
                 "/run/mesurement_time:", "did you mean 'measurement_time'?");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"output": {"sample": true}})"),
                 "/output/sample:", "did you mean 'samples'?");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": {"bet": [1]}})"), "/axes/bet: unknown axis 'bet'",
                 "did you mean 'beta'?", "allowed axes:");
  EXPECT_MESSAGE(error_of(kGrid, R"({"chain_along": "Cvv"})"),
                 "/chain_along:", "did you mean 'Cv'?");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"probe": {"durration": 4}})"),
                 "/probe/durration:", "did you mean 'duration'?");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"fraction": {"tol": 0.1}})"), "/fraction/tol:");
}

TEST(StudyErrors, EmptyOrInvertedRangesAndBadSteps) {
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": []})"), "/Cv: empty list");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": {"from": 0.5, "to": 0.5, "step": 0.1}})"),
                 "/Cv: empty range");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": {"from": 0.5, "to": 0.2, "step": 0.01}})"),
                 "/Cv/step:", "must be negative");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": {"from": 0.2, "to": 0.5, "step": -0.01}})"),
                 "/Cv/step:", "must be positive");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": {"from": 0.2, "to": 0.5, "step": 0}})"),
                 "/Cv/step: = 0: must be non-zero");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": {"beta": {"from": 0.1, "to": 0.2, "count": 1}}})"),
                 "/axes/beta/count:", "whole number in [2,");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"fraction": {"low": 0.5, "high": 0.2}})"),
                 "/fraction:", "0 <= low < high <= 1");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"fraction": {"tolerance": 2}})"),
                 "/fraction/tolerance:", "must be in (0, high - low");
}

TEST(StudyErrors, UnknownKindModeDirectionOrChoice) {
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"kind": "hysterisis"})"),
                 "/kind: unknown kind \"hysterisis\"", "did you mean \"hysteresis\"?",
                 "allowed values: hysteresis, grid, impulse_bisection");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"modes": ["stripes"]})"),
                 "/modes/0: unknown impulse mode \"stripes\"", "did you mean \"stripe\"?",
                 "allowed values: dispersed, stripe, centre, offcentre");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"modes": [{"mode": "centre", "r0_over_R": 0.5}]})"),
                 "/modes/0/r0_over_R: unknown key");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"directions": ["forwards"]})"),
                 "/directions/0: unknown direction", "did you mean \"forward\"?");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"backward_start": "end"})"),
                 "/backward_start:", "\"forward_end\", \"fresh\"");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"directions": ["backward"],
                                          "backward_start": "forward_end"})"),
                 "/backward_start:", "needs \"forward\"");
  EXPECT_MESSAGE(error_of(kGrid, R"({"chain_along": "beta", "chain_direction": "up"})"),
                 "/chain_direction:", "\"ascending\", \"descending\"");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": {"R_over_d": [4, 5]}, "chain_along": "R_over_d"})"),
                 "/chain_along:", "changes the geometry");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": {"seed": [1, 2]}})"), "/axes/seed:", "'seeds'");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"base": {"forward_run": "xyz"}})"),
                 "/base/forward_run:", "16 hex digits");
}

TEST(StudyErrors, ParametersTheEngineRejectsNameTheSweptValue) {
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"Cv": [0.5, -1]})"),
                 "studies/x.json: /Cv:", "Cv = -1: must be >= 0");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"R_over_d": [4, 0.5]})"),
                 "/R_over_d:", "R = 0.25: must be >= d");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": {"kn": [2.8e6, -1]}})"),
                 "/axes/kn:", "kn = -1: must be > 0");
  EXPECT_MESSAGE(error_of(kGrid, R"({"axes": {"density": [4, 9]}})"),
                 "/axes/density:", "area fraction");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"model": {"dt": 0.01}})"),
                 "/model/dt:", "must be <= t_contact/10");
  EXPECT_MESSAGE(error_of(kHysteresis, R"({"run": {"measurement_time": -1}})"),
                 "/run/measurement_time:");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"base": {"backward_from_Cv": 1}})"),
                 "/base/backward_from_Cv:", "must differ from the backward Cv");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"Cv": {"forwards": 1}})"),
                 "/Cv/forwards:", "did you mean 'forward'?");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"u": [0]})"), "/u:", "must be > 0");
  EXPECT_MESSAGE(error_of(kImpulse, R"({"probe": {"measure": 5}})"),
                 "/probe/measure:", "(0, duration = 4]");
}

}  // namespace
}  // namespace sweep::orchestrator
