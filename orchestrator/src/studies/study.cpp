#include "sweep/orchestrator/studies/study.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/studies/study_size.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

// Keys that give the same parameter two ways: setting one drops the other from the base.
std::string alternative_key(const std::string& key) {
  if (key == "rpm") return "Fr";  // the drum's speed (a scenario key, not in the table)
  if (key == "Fr") return "rpm";
  return alternative_parameter_key(key);
}

void check_name(const json& value, const std::string& file) {
  if (!value.is_string())
    fail(file, "/name",
         std::string("expected a string, got ") + value.type_name() + " " + value.dump());
  const std::string name = value.get<std::string>();
  const bool ok =
      !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
      });
  if (!ok)
    fail(file, "/name",
         "= " + value.dump() + ": allowed: 1 to 64 letters, digits, '-', '_' or '.'");
}

OutputOptions parse_output(const json& j, const std::string& file) {
  if (!j.is_object())
    fail(file, "/output", std::string("expected a JSON object, got ") + j.type_name());
  reject_unknown_keys(j, {"samples", "profiles", "histograms", "msd", "final_states"}, file,
                      "/output");
  OutputOptions output;
  const auto flag = [&](const char* key, bool& target) {
    if (!j.contains(key)) return;
    if (!j.at(key).is_boolean())
      fail(file, std::string("/output/") + key, "expected true or false, got " + j.at(key).dump());
    target = j.at(key).get<bool>();
  };
  flag("samples", output.samples);
  flag("profiles", output.profiles);
  flag("histograms", output.histograms);
  flag("msd", output.msd);
  flag("final_states", output.final_states);
  return output;
}

std::vector<std::uint64_t> parse_seeds(const json& j, const std::string& file) {
  if (!j.is_array() || j.empty())
    fail(file, "/seeds", "expected a non-empty list of whole numbers >= 0, got " + j.dump());
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string path = "/seeds/" + std::to_string(i);
    if (!j[i].is_number_integer() || (!j[i].is_number_unsigned() && j[i].get<std::int64_t>() < 0))
      fail(file, path, "= " + j[i].dump() + ": a seed is a whole number >= 0");
    if (j[i].get<std::uint64_t>() > static_cast<std::uint64_t>(kMaxSeed))
      fail(file, path,
           "= " + j[i].dump() + ": a seed is at most 2^53 = " + std::to_string(kMaxSeed) +
               " (larger ones are not exact as JSON numbers: two would give one run)");
    const std::uint64_t seed = j[i].get<std::uint64_t>();
    if (!seen.insert(seed).second) fail(file, path, "seed " + j[i].dump() + " appears twice");
    seeds.push_back(seed);
  }
  return seeds;
}

}  // namespace

const std::vector<std::string>& common_study_keys() {
  static const std::vector<std::string> keys = {"name", "kind",  "description", "model",
                                                "run",  "seeds", "output",      "scenario"};
  return keys;
}

StudyDefinition parse_study_definition(const json& document, const std::string& file,
                                       const std::vector<std::string>& kind_keys) {
  if (!document.is_object())
    fail(file, "", std::string("a study file holds a JSON object, got ") + document.type_name());
  std::vector<std::string> known = common_study_keys();
  known.insert(known.end(), kind_keys.begin(), kind_keys.end());
  reject_unknown_keys(document, known, file, "");

  StudyDefinition study;
  study.file = file;
  study.document = document;
  if (!document.contains("name")) fail(file, "/name", "missing: every study has a name");
  check_name(document.at("name"), file);
  study.name = document.at("name").get<std::string>();
  study.kind = document.at("kind").get<std::string>();  // checked by the caller
  if (document.contains("description")) {
    if (!document.at("description").is_string())
      fail(file, "/description", "expected a string, got " + document.at("description").dump());
    study.description = document.at("description").get<std::string>();
  }

  study.base = json::object();
  if (document.contains("model")) study.base["model"] = document.at("model");
  if (document.contains("run")) study.base["run"] = document.at("run");
  if (document.contains("scenario")) {
    // Slurry runs have no arena to chain along or to kick: only grids sweep them.
    if (study.kind != "grid")
      fail(file, "/scenario",
           "a slurry scenario is studied with \"kind\": \"grid\" (axes over Cv and the "
           "scenario's keys); kind \"" +
               study.kind + "\" is for crowds");
    study.base["scenario"] = document.at("scenario");
  }
  study.base_config = parse_run_config(study.base, file, "");
  if (!study.base.contains("model")) study.base["model"] = json::object();

  if (document.contains("seeds")) {
    study.seeds = parse_seeds(document.at("seeds"), file);
    study.seeds_given = true;
  } else {
    study.seeds = {study.base_config.seed()};
  }
  if (document.contains("output")) study.output = parse_output(document.at("output"), file);
  return study;
}

std::vector<ModelOverride> seed_override(const StudyDefinition& study, std::uint64_t seed,
                                         std::size_t seed_index) {
  if (!study.seeds_given) return {};
  return {ModelOverride{"seed", json(seed), "/seeds/" + std::to_string(seed_index),
                        study.base_config.is_slurry() ? "scenario" : "model"}};
}

RunConfig derive_config(const StudyDefinition& study, const std::vector<ModelOverride>& overrides) {
  json config = study.base;
  for (const ModelOverride& o : overrides) {
    json& section = config[o.section];
    if (const std::string other = alternative_key(o.key); !other.empty()) section.erase(other);
    section[o.key] = o.value;
  }
  try {
    return parse_run_config(config, study.file, "");
  } catch (const ConfigError& error) {
    // The message names /model/KEY; point at the swept value the user wrote instead.
    std::string inner = error.what();
    const std::string prefix = study.file + ": ";
    if (inner.rfind(prefix, 0) == 0) inner = inner.substr(prefix.size());
    for (const ModelOverride& o : overrides) {
      // The engine names the parameter a key sets (R for R_over_d, N for density).
      const std::string alternative = alternative_key(o.key);
      for (const std::string& key : {o.key, alternative.empty() ? o.key : alternative}) {
        const std::string model_path = "/" + o.section + "/" + key + ":";
        if (inner.rfind(model_path, 0) == 0)
          throw ConfigError(prefix + o.json_path + ":" + inner.substr(model_path.size()));
      }
    }
    std::string with;
    for (const ModelOverride& o : overrides)
      with +=
          (with.empty() ? "" : ", ") + o.key + " = " + o.value.dump() + " (" + o.json_path + ")";
    throw ConfigError(prefix + inner + (with.empty() ? "" : "; in the run with " + with));
  }
}

void check_study_runs(double runs, const std::string& how, const std::string& file,
                      const std::string& json_path) {
  if (runs <= kMaxStudyRuns) return;
  char count[32];
  std::snprintf(count, sizeof count, "%.3g", runs);
  fail(file, json_path,
       "the study has " + std::string(count) + " runs (" + how + "); at most " +
           std::to_string(static_cast<long>(kMaxStudyRuns)) +
           " are allowed in one study file (split it, or coarsen the lists)");
}

void check_study_cost(double agent_steps, const std::string& file) {
  if (agent_steps <= kMaxStudyAgentSteps) return;
  char count[64];
  std::snprintf(count, sizeof count, "%.3g agent-steps (%.3g core-years at 5e7/s)", agent_steps,
                agent_steps / 5e7 / 3.15e7);
  throw ConfigError(file + ": the study's runs cost up to " + std::string(count) + "; at most " +
                    "1e16 are allowed in one study file (check max_time, the arena sizes and "
                    "the lists)");
}

}  // namespace sweep::orchestrator
