#include "sweep/orchestrator/studies/study_file.hpp"

#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/hysteresis_study.hpp"
#include "sweep/orchestrator/studies/impulse_bisection_study.hpp"

namespace sweep::orchestrator {

const std::vector<std::string>& study_kinds() {
  static const std::vector<std::string> kinds = {"hysteresis", "grid", "impulse_bisection"};
  return kinds;
}

std::unique_ptr<Study> parse_study(const nlohmann::json& document, const std::string& file) {
  if (!document.is_object())
    fail(file, "", std::string("a study file holds a JSON object, got ") + document.type_name());
  if (!document.contains("kind"))
    fail(file, "/kind", "missing; allowed values: hysteresis, grid, impulse_bisection");
  const nlohmann::json& kind = document.at("kind");
  if (!kind.is_string())
    fail(file, "/kind",
         "expected a string (hysteresis, grid, impulse_bisection), got " + kind.dump());
  const std::string name = kind.get<std::string>();
  if (name == "hysteresis") return HysteresisStudy::parse(document, file);
  if (name == "grid") return GridStudy::parse(document, file);
  if (name == "impulse_bisection") return ImpulseBisectionStudy::parse(document, file);
  const std::string near = closest_key(name, study_kinds());
  fail(file, "/kind",
       "unknown kind \"" + name + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
           "; allowed values: hysteresis, grid, impulse_bisection");
}

std::unique_ptr<Study> load_study(const std::string& file) {
  return parse_study(read_json_file(file), file);
}

}  // namespace sweep::orchestrator
