#pragma once
// The reward of one control step that did not fail (train_config.h, RewardSpec): the
// true state after the step and the commanded ankle torque, after the previous one.
#include "biped/learn/train_config.h"

namespace biped::learn {

// `rate_factor` multiplies the rate cost (reward.rate_cost_lag_margin: the mass bin's).
inline double stepReward(const RewardSpec& w, const State4& x, double command, double previous,
                         double rate_factor = 1.0) {
  const double du = command - previous;
  return w.step - w.angle_cost * (x[0] * x[0] + x[1] * x[1]) -
         (w.rate_cost * rate_factor) * (x[2] * x[2] + x[3] * x[3]) -
         w.torque_cost * command * command - w.torque_rate_cost * du * du;
}

}  // namespace biped::learn
