#include "sweep/orchestrator/graph/run_result.hpp"

#include <cstdio>

#include "sweep/orchestrator/config/text_format.hpp"

namespace sweep::orchestrator {
namespace {

template <typename... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

AnyRunResult slurry_result(const engine::SlurryScenario& scenario, engine::SlurryResult result) {
  if (std::holds_alternative<engine::DrumParams>(scenario)) return DrumResult{std::move(result)};
  return InclineDamResult{std::move(result)};
}

RunSummary summary_of(const AnyRunResult& result) {
  return std::visit(
      Overloaded{[](const engine::RunResult& r) {
                   return RunSummary{
                       r.Vavg, r.rotation_sense, engine::phase_name(r.phase), r.Vavg_err,
                       engine::window_range(r.series, r.measure_start, r.measure_end)};
                 },
                 [](const DrumResult& r) {
                   return RunSummary{0, 0, engine::regime_name(r.slurry.regime), 0, std::nullopt};
                 },
                 [](const InclineDamResult& r) {
                   return RunSummary{0, 0, r.slurry.scenario, 0, std::nullopt};
                 }},
      result);
}

std::string describe(const AnyRunResult& result, double wall_s) {
  char text[192];
  const std::string took = format_duration(wall_s);
  std::visit(
      Overloaded{
          [&](const engine::RunResult& r) {
            char steady[48] = "not converged";
            if (r.converged)
              std::snprintf(steady, sizeof steady, "steady at t = %.1f s", r.steady_time);
            std::snprintf(text, sizeof text,
                          "Vavg = %.3f +- %.3f, G = %.3f, speed = %.3f, %s, %s, %s", r.Vavg,
                          r.Vavg_err, r.G, r.speed, engine::phase_name(r.phase).c_str(), steady,
                          took.c_str());
          },
          [&](const DrumResult& d) {
            const engine::SlurryResult& r = d.slurry;
            std::snprintf(text, sizeof text, "%s, Fr = %.3g, V_s = %.3g m/s, delta = %.3g m, %s",
                          engine::regime_name(r.regime).c_str(), r.Fr, r.depth.surface_velocity,
                          r.depth.fluidized_depth, took.c_str());
          },
          [&](const InclineDamResult& d) {
            const engine::SlurryResult& r = d.slurry;
            std::snprintf(text, sizeof text, "incoming Fr = %.3g, h_in = %.3g m, dead zone %s, %s",
                          r.surface.froude, r.surface.incoming_height,
                          r.surface.dead_zone ? "yes" : "no", took.c_str());
          }},
      result);
  return text;
}

}  // namespace sweep::orchestrator
