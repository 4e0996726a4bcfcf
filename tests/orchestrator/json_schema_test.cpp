// The JSON Schemas committed under studies/schema/ are the ones generated from the
// parameter tables today (a new parameter or study key regenerates them), and they name
// every key of the tables.

#include "sweep/orchestrator/studies/json_schema.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "sweep/orchestrator/config/parameter_schema.hpp"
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

// Every key of the tables has its schema metadata: a description, and for numbers a bound
// (the values just outside each are checked against `sweep` by tests/schema/schema_bounds.py).
TEST(JsonSchema, EveryTableKeyHasADescriptionAndNumbersABound) {
  std::vector<std::pair<std::string, std::string>> keys;  // block, key
  for (const Parameter& p : parameter_table()) {
    keys.emplace_back("model", p.name);
    if (!p.per_d.empty()) keys.emplace_back("model", p.per_d);
  }
  for (const RunControlParameter& p : run_control_table())
    keys.emplace_back(p.group.empty() ? "run" : p.group, p.key);
  for (const SlurryControlParameter& p : slurry_control_table())
    keys.emplace_back("slurry_run", p.key);
  for (const auto& p : drum_table()) keys.emplace_back("drum", p.key);
  for (const auto& p : incline_dam_table()) keys.emplace_back("incline_dam", p.key);
  for (const auto& [block, key] : keys) {
    const KeySchema* k = key_schema(block, key);
    ASSERT_NE(k, nullptr) << block << "/" << key << ": no entry in parameter_schema.cpp";
    EXPECT_FALSE(k->description.empty()) << block << "/" << key;
  }
  // In the tables' schemas: every numeric key bounded, no description cut off ("in (0, ").
  const json schema = study_file_schema();
  const json& defs = schema.at("$defs");
  std::vector<const json*> objects = {&defs.at("model"), &defs.at("crowd_run"),
                                      &defs.at("slurry_run"), &defs.at("scenario")};
  while (!objects.empty()) {
    const json& o = *objects.back();
    objects.pop_back();
    if (o.is_object() && o.contains("description") && o["description"].is_string()) {
      std::string text = o["description"];
      while (!text.empty() && text.back() == ' ') text.pop_back();
      EXPECT_FALSE(text.empty() || text.back() == '(' || text.back() == '[' || text.back() == ',')
          << "cut off: " << o["description"];
      EXPECT_EQ(text.find("README, \"Parameters\""), std::string::npos) << text;
    }
    if (o.is_object() && o.contains("type") && o["type"] == "number" && o.contains("description")) {
      EXPECT_TRUE(o.contains("minimum") || o.contains("exclusiveMinimum")) << o.dump();
    }
    if (o.is_structured())
      for (const json& child : o) objects.push_back(&child);
  }
  const json& packing =
      schema.at("$defs").at("scenario").at("oneOf").at(0).at("properties").at("packing");
  EXPECT_EQ(packing.at("exclusiveMinimum"), 0);
  EXPECT_NEAR(packing.at("maximum").get<double>(), 0.9069, 1e-4);
  EXPECT_EQ(schema.at("properties").at("chain_direction").at("enum"),
            json::array({"ascending", "descending"}));
  EXPECT_EQ(schema.at("properties").at("backward_start").at("enum"),
            json::array({"forward_end", "fresh"}));
}

// studies/README.md's key tables are the ones `sweep schema markdown` makes from the schema.
TEST(JsonSchema, TheReadmeKeyTablesAreTheGeneratedOnes) {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/studies/README.md");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string begin = "<!-- generated: key tables -->\n",
                    end = "\n<!-- end generated: key tables -->";
  const std::size_t a = text.find(begin), b = text.find(end);
  ASSERT_NE(a, std::string::npos) << "studies/README.md has no " << begin;
  ASSERT_NE(b, std::string::npos);
  std::string generated = key_tables_markdown();
  while (!generated.empty() && generated.back() == '\n') generated.pop_back();
  EXPECT_EQ(text.substr(a + begin.size(), b - a - begin.size()), generated)
      << "regenerate: scripts/update_key_tables.sh";
}

}  // namespace
}  // namespace sweep::orchestrator
