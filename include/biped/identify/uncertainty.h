#pragma once
// Standard errors and 95 % intervals of fitted parameters from ceres::Covariance, and
// the check that the data resolve each parameter at all.
//
// ceres::Covariance returns (JᵀJ)⁻¹ for the weighted residuals; it assumes unit
// variance, so it is scaled by σ² = 2·cost/(N − p). Where the residuals of neighbouring
// samples are correlated (equation error: every estimate comes from a window of
// samples), the scaled matrix understates the spread; then the sandwich
// (JᵀJ)⁻¹ Ω (JᵀJ)⁻¹ with a Bartlett-weighted (Newey–West) Ω over `hac_lag` neighbouring
// residual blocks is used instead, which reduces to the first when the lag is 0.
//
// Every parameter with a covariance gets its standard error and 95 % interval (SPEC).
// It is flagged, not silenced, when
//  - its 95 % interval is wider than ±50 % of its value (weakly determined: the data pin
//    it down to no better than a factor of 3; the case of the paper's ankle stiffness,
//    k = 0.01 N m/rad against 17.7 N m/rad of gravity stiffness at the ankle), or
//  - it ended on a bound (the local quadratic model of the cost, and so the interval,
//    holds only on one side).
// It is reported as not identifiable (no standard error, no interval) only when the
// data determine nothing about it: the covariance cannot be computed (rank-deficient
// information), or it lies on a near-null direction of the correlation matrix (two
// parameters the data cannot tell apart: reciprocal condition below 1e-10).
#include <ceres/ceres.h>

#include <string>
#include <vector>

namespace biped::identify {

struct ParameterEstimate {
  std::string path;
  double value = 0.0;  // the fitted value
  double std_error = 0.0;
  double lo = 0.0, hi = 0.0;  // 95 % interval
  // Has a standard error and an interval (false only where the data determine nothing).
  bool identifiable = true;
  // Not identifiable because the data cannot see it or cannot separate it from others
  // (rank, conditioning): the calibrated model keeps the prior for it and the rest is
  // refitted without it.
  bool structural = false;
  bool weakly_determined = false;  // 95 % interval wider than ±50 % of the value
  bool at_bound = false;           // ended on a bound of its range
  // False when the model fails its validation (residual tests): the interval assumes a
  // model that fits, so it is not to be trusted then.
  bool trustworthy = true;
  std::string note;  // what the flags mean for it, when any is set
};

struct UncertaintyOptions {
  // Residual blocks in time order, one vector per log, for the correlated-residual
  // (sandwich) estimate; empty: plain σ²·(JᵀJ)⁻¹.
  std::vector<std::vector<ceres::ResidualBlockId>> ordered_blocks;
  int hac_lag = 0;  // residual blocks of correlation to account for
};

struct Uncertainty {
  std::vector<ParameterEstimate> params;
  double sigma2 = 0.0;         // 2·cost/(N − p)
  double reciprocal_condition = 0.0;  // of the parameters' correlation matrix
  bool covariance_ok = false;
  std::vector<std::vector<double>> correlation;  // p × p (empty when not computed)
  std::vector<std::vector<double>> covariance;   // p × p, the parameters' units (empty when not computed)
  std::vector<std::string> warnings;
};

// `block` is the fitted parameter vector (size p) inside `problem`, `lower`/`upper` its
// bounds (upper ≤ lower: none);
// `residuals` the number of residuals that carry data (N), `total_parameters` every
// free parameter of the problem (p plus any nuisance parameters such as segment states).
Uncertainty computeUncertainty(ceres::Problem& problem, double* block,
                               const std::vector<std::string>& paths, const std::vector<double>& lower,
                               const std::vector<double>& upper, double cost, size_t residuals,
                               size_t total_parameters, const UncertaintyOptions& options = {});

}  // namespace biped::identify
