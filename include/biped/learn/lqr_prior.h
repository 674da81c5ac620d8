#pragma once
// The Q-learning prior: the discounted LQR of the reward's quadratic costs (on the
// state after the step), V(x) = −xᵀPx with S = Q + γP (control/lqr.h
// solveDiscountedLqr), written into a table as
//   Q0(x, a) = q_init − [(Ax + Ba)ᵀ S (Ax + Ba) + R a² + R_Δ (a − a_prev)²]
// at each row's state, designed per trunk-mass bin as learning.prior_gain says.
#include <Eigen/Core>
#include <vector>

#include "biped/learn/q_table.h"
#include "biped/learn/train_config.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

// The LQR prior of one trunk-mass bin (learning.prior_gain, train_config.h).
struct PriorBinDesign {
  double mass = 0.0;          // kg, the bin's centre (the mid mass without a mass axis)
  double design_mass = 0.0;   // kg, the mass its linearized model carries
  double rate_factor = 1.0;   // on the reward's rate cost in the design (lag_margin raises it)
  Eigen::Matrix<double, 2, 4> gain = Eigen::Matrix<double, 2, 4>::Zero();  // greedy τ = −K x
  // lag_margin only: no rate cost up to 10⁴ × the reward's reached the margin, so the bin
  // takes the mid-mass design itself, whose margin it is (e.g. the default config's mass
  // range on another robot's model); `biped train` warns.
  bool mid_mass_fallback = false;
};

// The LQR prior's design of every trunk-mass bin (one without a mass axis), as
// learning.prior_gain says: what a Trainer of (config, model) builds its prior from.
std::vector<PriorBinDesign> priorDesign(const TrainConfig& config, const BipedModel& model);

// Writes the prior into every row of `table` (its grid and actions; `config` already
// adapted to `model`, as a Trainer holds it). Throws std::runtime_error when a design's
// Riccati iteration does not converge.
void applyLqrPrior(QTable& table, const TrainConfig& config, const BipedModel& model);

// The trunk mass the single designs are made at: the middle of the random range, else
// the model's own.
double designMidMass(const TrainConfig& config, const BipedModel& model);

// The reward's rate-cost factor per mass bin: the lag-margin design's with
// reward.rate_cost_lag_margin, else 1 (one without a mass axis).
std::vector<double> rewardRateFactors(const TrainConfig& config, const BipedModel& model);

}  // namespace biped::learn
