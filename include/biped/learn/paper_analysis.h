#pragma once
// Why the paper's setting (ankle torque ±10 N m held for 20 ms, passive knee, bounds
// |θ1| ≤ 0.209, |θ2| ≤ 0.1046) cannot be balanced, computed from the model: the unstable
// poles of the linearization, the response to one control step from rest, and an
// exhaustive search over every sequence of the allowed torque levels.
#include <string>
#include <vector>

#include "biped/plant/plant.h"
#include "biped/control/metrics.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

struct PaperAnalysis {
  double trunk_mass = 0.0;                 // kg
  std::vector<double> unstable_poles;      // 1/s, largest first
  double growth_per_step = 0.0;            // exp(largest pole × dt)
  double fast_mode_ratio = 0.0;            // θ2/θ1 of the fastest unstable mode
  double accel_per_torque[2] = {0, 0};     // θ̈1/τ1, θ̈2/τ1 at upright, 1/(kg m²)
  std::vector<State4> one_step;            // state after one step of each level from rest
  // After the first step of levels.back() from rest, the smallest |θ2| any second
  // level leaves at the end of the second step, and that level.
  double two_step_min_theta2 = 0.0;
  double two_step_best_level = 0.0;
  long longest_from_upright = 0;           // steps survived by the best sequence from 0
  long longest_from_random = 0;            // the best over the random starts
  long random_starts = 0;
  long sequences = 0;                      // sequences (tree leaves) examined
  bool depth_limited = false;              // a sequence reached max_depth
};

// `plant_kind` runs the one-step responses (the reference: simbody); the exhaustive
// search runs on the closed-form twin. Random starts are uniform in ± `start_range`.
PaperAnalysis analysePaperSetting(const BipedModel& model, double trunk_mass, double dt_s,
                                  const std::vector<double>& levels, const FailureBounds& bounds,
                                  PlantKind plant_kind = PlantKind::kSimbody, int max_depth = 12,
                                  long random_starts = 100, double start_range = 0.05,
                                  uint64_t seed = 7);

}  // namespace biped::learn
