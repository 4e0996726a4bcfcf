// The JSON Schemas committed under studies/schema/ are the ones generated from the
// parameter tables today (a new parameter or study key regenerates them), and they name
// every key of the tables.

#include "sweep/orchestrator/studies/json_schema.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/hysteresis_study.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

json committed(const std::string& name) {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/studies/schema/" + name);
  if (!in) return json();
  return json::parse(in);
}

TEST(JsonSchema, TheCommittedSchemasAreTheGeneratedOnes) {
  EXPECT_EQ(committed("study.schema.json"), study_file_schema())
      << "regenerate: build/sweep schema study > studies/schema/study.schema.json";
  EXPECT_EQ(committed("run-config.schema.json"), run_config_schema())
      << "regenerate: build/sweep schema run-config > studies/schema/run-config.schema.json";
}

TEST(JsonSchema, EveryKeyOfTheTablesAndStudyKindsIsInIt) {
  const json schema = study_file_schema();
  const json& defs = schema.at("$defs");
  for (const std::string& key : model_keys())
    EXPECT_TRUE(defs.at("model").at("properties").contains(key)) << key;
  for (const std::string& key : run_keys())
    EXPECT_TRUE(defs.at("crowd_run").at("properties").contains(key)) << key;
  for (const std::string& key : run_control_keys("steady_state"))
    EXPECT_TRUE(defs.at("crowd_run")
                    .at("properties")
                    .at("steady_state")
                    .at("anyOf")
                    .at(1)
                    .at("properties")
                    .contains(key))
        << key;
  for (const std::string& key : slurry_run_keys())
    EXPECT_TRUE(defs.at("slurry_run").at("properties").contains(key)) << key;
  for (const std::string& key : common_study_keys())
    EXPECT_TRUE(schema.at("properties").contains(key)) << key;
  for (const std::vector<std::string>* keys : {&HysteresisStudy::keys(), &GridStudy::keys()})
    for (const std::string& key : *keys) EXPECT_TRUE(schema.at("properties").contains(key)) << key;
  // Whole numbers keep their bounds.
  const json& bins = defs.at("crowd_run").at("properties").at("msd_frames");
  EXPECT_EQ(bins.at("type"), "integer");
  EXPECT_EQ(bins.at("minimum"), 2);
}

}  // namespace
}  // namespace sweep::orchestrator
