// Expected wall time of one task on one core, from its config alone: orders the farm
// (longest first), balances shards and sets a SLURM time limit. A model, not a promise: its
// constants and their measured spread are in docs/sweep.md ("Reading the cost estimate").
#pragma once

#include "engine/config.hpp"

namespace clogmap::sweep {

struct CostEstimate {
  double expected_s = 0.0;  // typical run: fill + half a Beverloo drain time of discharge [s]
  double worst_s = 0.0;     // a run that ends at its time cap (timeout) [s]
};

// Simulated time = fill + discharge, with the fill ~ 0.7 T_drain + 1.5 sqrt(2 H / g) (a
// fit through fills of 300 and 1500 disks at 1 and 0.16 G) and the discharge
// ~ 0.5 T_drain (clogs end near 0.1 T_drain, drains near 1.1, timeouts at the 3 T_drain cap);
// particle-steps = 0.65 N x steps (the pile grows during the fill and empties in the
// discharge); seconds = particle-steps x kSecondsPerParticleStep.
CostEstimate estimate_cost(const engine::RunConfig& config);

// One core's time per particle-step of a whole run (fill, rebuilds and observers included):
// the figure and the model's measured spread are in docs/sweep.md; bench_cost_model checks
// them against any finished sweep.
inline constexpr double kSecondsPerParticleStep = 25e-9;

}  // namespace clogmap::sweep
