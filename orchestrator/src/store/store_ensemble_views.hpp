#pragma once
// The views over seeds and rules (store_ensemble_views.cpp): transition_points (each
// branch's point by the jump and the half-height rule), critical_point_ensembles and
// loop_widths (over seeds, per R/d, direction and rule), ordering_times (time to order per
// R/d, direction and Cv). They read the hysteresis and critical_points views.

#include <string>
#include <vector>

namespace sweep::orchestrator::store_detail {

/// CREATE VIEW statements, in an order in which each reads only views created before it
/// (after `hysteresis` and `critical_points`).
std::vector<std::string> ensemble_views();

}  // namespace sweep::orchestrator::store_detail
