#pragma once
// Standard errors and 95 % intervals of fitted parameters, and the check that the data
// resolve each parameter at all (computed in src/identify/covariance.h, from Ceres).
//
// ceres::Covariance returns (JᵀJ)⁻¹ for the weighted residuals; it assumes unit
// variance, so it is scaled by σ² = 2·cost/(N − p). Where the residuals of neighbouring
// samples are correlated (equation error: every estimate comes from a window of
// samples; output error: the model's misfit and the closed loop leave structure over
// a segment), the scaled matrix understates the spread; then the sandwich
// H⁻¹ (Ω + Σ_prior v·J_priorᵀJ_prior) H⁻¹ is used instead, with H = JᵀJ over every
// residual (data and priors) and every free parameter block (segment states and
// commands no row saw included: their uncertainty propagates into the parameters), Ω
// the Bartlett-weighted (Newey–West) sum of the data blocks' scores over `hac_lag`
// neighbouring blocks (each block counted whole: a cluster; its residuals corrected
// for the block's own leverage, CR2 of Bell & McCaffrey 2002, which matters where a
// block has nuisance parameters of its own), and the priors entering with the variance
// v of their residuals. With white residuals and no prior it reduces to the first
// (`inflation` ≈ 1); with a prior it is the posterior covariance.
//
// Every parameter with a covariance gets its standard error and 95 % interval (docs/formats.md, identify.json).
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
  double prior_sigma = 0.0;  // the Gaussian prior's σ (0: none)
  // With a prior: the data carry less information about it than the prior does (its
  // posterior σ is above 1/√2 of the prior's).
  bool prior_dominated = false;
  bool weakly_determined = false;  // 95 % interval wider than ±50 % of the value
  bool at_bound = false;           // ended on a bound of its range
  // False when the model fails its validation (residual tests): the interval assumes a
  // model that fits, so it is not to be trusted then.
  bool trustworthy = true;
  std::string note;  // what the flags mean for it, when any is set
};

struct Uncertainty {
  std::vector<ParameterEstimate> params;
  double sigma2 = 0.0;         // 2·cost/(N − p)
  double reciprocal_condition = 0.0;  // of the parameters' correlation matrix
  bool covariance_ok = false;
  std::vector<std::vector<double>> correlation;  // p × p (empty when not computed)
  std::vector<std::vector<double>> covariance;   // p × p, the parameters' units (empty when not computed)
  std::vector<std::string> warnings;
  // The sandwich's variance relative to the white-residual one of the same estimator
  // (mean generalized eigenvalue; 1 without the sandwich): how many times the residual
  // count overstates the data's information (the magnitude adjustment of composite
  // likelihoods, Ribatet, Cooley & Davison 2012).
  double inflation = 1.0;
  bool sandwich = false;  // the covariance is the sandwich
};

}  // namespace biped::identify
