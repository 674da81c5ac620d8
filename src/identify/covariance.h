#pragma once
// The covariance of a fitted parameter block from a ceres::Problem (internal: the
// public result types are in biped/identify/uncertainty.h, which says how they are
// computed).
#include <ceres/ceres.h>

#include <string>
#include <utility>
#include <vector>

#include "biped/identify/uncertainty.h"

namespace biped::identify {

struct UncertaintyOptions {
  // The residual blocks that carry data, in time order, one vector per log, for the
  // sandwich estimate; empty: plain σ²·(JᵀJ)⁻¹ (and no priors allowed).
  std::vector<std::vector<ceres::ResidualBlockId>> ordered_blocks;
  int hac_lag = 0;        // neighbouring blocks whose scores correlate
  bool sandwich = false;  // the sandwich even at lag 0 (each block a cluster)
  // Prior residual blocks and the variance of their residuals (1 for a prior as
  // stated; the prior weight when it was scaled up to meet correlated data).
  std::vector<std::pair<ceres::ResidualBlockId, double>> prior_blocks;
};

// Gaussian priors on the entries of the parameter block `x` (size p) whose sigma[i] > 0:
// one residual block each, r = √(*weight)·(x_i − centre_i)/σ_i (the weight read at
// every evaluation, so a fit may raise it and solve again). Returns the blocks for
// UncertaintyOptions::prior_blocks with variance 1 (set it to the weight used).
std::vector<std::pair<ceres::ResidualBlockId, double>> addGaussianPriors(ceres::Problem& problem, double* x, int p,
                                                                       const std::vector<double>& centre,
                                                                       const std::vector<double>& sigma,
                                                                       const double* weight);
// Sets prior_sigma and prior_dominated (posterior σ above 1/√2 of the prior's: the data
// carry less information about it than the prior) on the estimates, in block order.
void markPriors(Uncertainty& u, const std::vector<double>& sigma);

// `block` is the fitted parameter vector (size p) inside `problem`, `lower`/`upper` its
// bounds (upper ≤ lower: none);
// `residuals` the number of residuals (N, priors included), `total_parameters` every
// free parameter of the problem (p plus any nuisance parameters such as segment states).
Uncertainty computeUncertainty(ceres::Problem& problem, double* block,
                               const std::vector<std::string>& paths, const std::vector<double>& lower,
                               const std::vector<double>& upper, double cost, size_t residuals,
                               size_t total_parameters, const UncertaintyOptions& options = {});

}  // namespace biped::identify
