#include "sweep/results/critical_point.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "sweep/orchestrator/studies/critical_point_rule.hpp"

namespace sweep::results {

const char* const kCriticalPointSql = R"sql(SELECT R_over_d, seed, Cv_crit_forward,
       forward_Cv_below, forward_Cv_above, forward_width, forward_V_before, forward_V_after,
       forward_err_before, forward_err_after, Cv_crit_backward, backward_Cv_below,
       backward_Cv_above, backward_width, backward_V_before, backward_V_after,
       backward_err_before, backward_err_after, Cv_crit_mean
FROM critical_points
WHERE study = ?1
ORDER BY R_over_d, seed)sql";

double CriticalPoint::width() const {
  return std::abs(Cv_after - Cv_before);
}

std::optional<double> SizeCriticalPoints::mean() const {
  if (!forward || !backward) return std::nullopt;
  return 0.5 * (forward->Cv + backward->Cv);
}

namespace {

std::optional<CriticalPoint> point_of(const SqlRows& rows, std::size_t i,
                                      const std::string& direction) {
  const auto at = [&](const std::string& column) { return rows.number(i, direction + column); };
  const std::optional<double> Cv = rows.number(i, "Cv_crit_" + direction);
  if (!Cv) return std::nullopt;
  CriticalPoint point;
  point.Cv = *Cv;
  // The view brackets it from below and above; a backward branch visits Cv downwards.
  const bool down = direction == "backward";
  point.Cv_before = (down ? at("_Cv_above") : at("_Cv_below")).value_or(NAN);
  point.Cv_after = (down ? at("_Cv_below") : at("_Cv_above")).value_or(NAN);
  point.V_before = at("_V_before").value_or(NAN);
  point.V_after = at("_V_after").value_or(NAN);
  const double error = std::hypot(at("_err_before").value_or(0), at("_err_after").value_or(0));
  point.significance =
      error > 0 ? std::abs(point.jump()) / error : std::numeric_limits<double>::infinity();
  return point;
}

}  // namespace

std::vector<SizeCriticalPoints> read_critical_points(const ResultsDatabase& db,
                                                     const std::string& study) {
  const SqlRows rows = db.query(kCriticalPointSql, {study});
  std::vector<SizeCriticalPoints> sizes;
  for (std::size_t i = 0; i < rows.size(); ++i)
    sizes.push_back({rows.number_or_nan(i, "R_over_d"),
                     static_cast<std::int64_t>(rows.number(i, "seed").value_or(0)),
                     point_of(rows, i, "forward"), point_of(rows, i, "backward")});
  return sizes;
}

std::string critical_point_method() {
  std::ostringstream out;
  out << "The database's `critical_points` view locates them: on each branch (one R/d, one "
         "seed, one direction) the runs are taken in the order the branch visits Cv; the "
         "critical point is the midpoint of the consecutive pair of Cv with the largest change "
         "|dVavg|, and its uncertainty is half their spacing (the view's bracket width). The "
         "change counts as a transition when it is at least "
      << orchestrator::kCriticalMinJump << " (in units of U) and at least "
      << orchestrator::kCriticalMinSignificance
      << " combined standard errors of the two Vavg; a branch without one has no critical "
         "point (\"none\").";
  return out.str();
}

}  // namespace sweep::results
