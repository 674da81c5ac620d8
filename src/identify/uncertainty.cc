#include "biped/identify/uncertainty.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

namespace biped::identify {
namespace {

// Jacobian of the given residual blocks with respect to `block` only (dense, rows in
// block order) and the residuals.
void jacobianFor(ceres::Problem& problem, double* block,
                 const std::vector<ceres::ResidualBlockId>& blocks, Eigen::MatrixXd& J,
                 Eigen::VectorXd& r) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {block};
  eo.residual_blocks = blocks;
  eo.num_threads = 1;
  std::vector<double> res;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, nullptr, &res, nullptr, &crs);
  J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  r = Eigen::Map<Eigen::VectorXd>(res.data(), static_cast<Eigen::Index>(res.size()));
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Uncertainty computeUncertainty(ceres::Problem& problem, double* block,
                               const std::vector<std::string>& paths, const std::vector<double>& lower,
                               const std::vector<double>& upper, double cost, size_t residuals,
                               size_t total_parameters, const UncertaintyOptions& options) {
  const int p = static_cast<int>(paths.size());
  Uncertainty u;
  u.params.resize(static_cast<size_t>(p));
  for (int i = 0; i < p; ++i) {
    u.params[i].path = paths[i];
    u.params[i].value = block[i];
  }
  const double dof = std::max<double>(1.0, static_cast<double>(residuals) - total_parameters);
  u.sigma2 = 2.0 * cost / dof;

  ceres::Covariance::Options co;
  co.num_threads = 1;
  if (total_parameters <= 200) {
    co.algorithm_type = ceres::DENSE_SVD;
    co.min_reciprocal_condition_number = 1e-14;
  } else {
    co.algorithm_type = ceres::SPARSE_QR;
  }
  ceres::Covariance cov(co);
  const std::vector<std::pair<const double*, const double*>> pairs = {{block, block}};
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C0(p, p);
  u.covariance_ok = cov.Compute(pairs, &problem) && cov.GetCovarianceBlock(block, block, C0.data());

  if (!u.covariance_ok) {
    // Say which parameters the data cannot see or cannot separate: the normalized
    // information matrix of the fitted parameters alone.
    std::vector<ceres::ResidualBlockId> all;
    problem.GetResidualBlocks(&all);
    Eigen::MatrixXd J;
    Eigen::VectorXd r;
    jacobianFor(problem, block, all, J, r);
    Eigen::VectorXd norms = J.colwise().norm();
    std::string which;
    for (int i = 0; i < p; ++i) {
      auto& e = u.params[i];
      e.identifiable = false;
      if (!(norms[i] > 0)) {
        e.structural = true;
        e.note = "has no effect on the residuals of these logs";
      }
    }
    Eigen::MatrixXd Jn = J;
    for (int i = 0; i < p; ++i)
      if (norms[i] > 0) Jn.col(i) /= norms[i];
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Jn.transpose() * Jn);
    const Eigen::VectorXd ev = es.eigenvalues();
    u.reciprocal_condition = ev.maxCoeff() > 0 ? std::max(0.0, ev.minCoeff()) / ev.maxCoeff() : 0.0;
    bool any = false;
    for (int k = 0; k < p; ++k) {
      if (ev[k] > 1e-10 * ev.maxCoeff()) continue;
      std::string group;
      for (int i = 0; i < p; ++i)
        if (std::fabs(es.eigenvectors()(i, k)) > 0.2) group += (group.empty() ? "" : ", ") + paths[i];
      for (int i = 0; i < p; ++i)
        if (std::fabs(es.eigenvectors()(i, k)) > 0.2 && !u.params[i].structural) {
          u.params[i].structural = true;
          u.params[i].note = "cannot be separated from the others in {" + group + "} by these logs";
        }
    }
    for (const auto& e : u.params) any = any || e.structural;
    for (auto& e : u.params) {
      if (!any) e.structural = true;  // no direction singled out: nothing can be trusted
      if (e.note.empty())
        e.note = e.structural ? "covariance not computable (rank-deficient information)"
                              : "no standard error until the inseparable parameters are fixed";
    }
    u.warnings.push_back("the information matrix is rank-deficient (reciprocal condition " +
                         fmt(u.reciprocal_condition) + "): no standard errors");
    return u;
  }

  Eigen::MatrixXd C = u.sigma2 * C0;
  if (!options.ordered_blocks.empty() && options.hac_lag > 0) {
    // Sandwich with Bartlett weights: per-block score g_b = J_bᵀ r_b.
    Eigen::MatrixXd Omega = Eigen::MatrixXd::Zero(p, p);
    for (const auto& blocks : options.ordered_blocks) {
      if (blocks.empty()) continue;
      Eigen::MatrixXd J;
      Eigen::VectorXd r;
      jacobianFor(problem, block, blocks, J, r);
      Eigen::MatrixXd G(static_cast<Eigen::Index>(blocks.size()), p);
      Eigen::Index row = 0;
      for (size_t b = 0; b < blocks.size(); ++b) {
        const int m = problem.GetCostFunctionForResidualBlock(blocks[b])->num_residuals();
        G.row(static_cast<Eigen::Index>(b)) =
            (J.middleRows(row, m).transpose() * r.segment(row, m)).transpose();
        row += m;
      }
      Omega += G.transpose() * G;
      const Eigen::Index nb = G.rows();
      for (int l = 1; l <= options.hac_lag && l < nb; ++l) {
        const double w = 1.0 - static_cast<double>(l) / (options.hac_lag + 1);
        const Eigen::MatrixXd X = G.topRows(nb - l).transpose() * G.bottomRows(nb - l);
        Omega += w * (X + X.transpose());
      }
    }
    const double small_sample = static_cast<double>(residuals) / dof;
    C = small_sample * (C0 * Omega * C0);
  }

  // Correlation matrix and its conditioning.
  Eigen::VectorXd sd(p);
  for (int i = 0; i < p; ++i) sd[i] = std::sqrt(std::max(0.0, C(i, i)));
  Eigen::MatrixXd R(p, p);
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) R(i, j) = (sd[i] > 0 && sd[j] > 0) ? C(i, j) / (sd[i] * sd[j]) : 0.0;
  u.correlation.assign(p, std::vector<double>(p));
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) u.correlation[i][j] = R(i, j);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R);
  const Eigen::VectorXd ev = es.eigenvalues();
  u.reciprocal_condition = ev.maxCoeff() > 0 ? std::max(0.0, ev.minCoeff()) / ev.maxCoeff() : 0.0;
  for (int k = 0; k < p; ++k) {
    if (ev[k] > 1e-10 * ev.maxCoeff()) continue;
    std::string group;
    for (int i = 0; i < p; ++i)
      if (std::fabs(es.eigenvectors()(i, k)) > 0.2) group += (group.empty() ? "" : ", ") + paths[i];
    for (int i = 0; i < p; ++i)
      if (std::fabs(es.eigenvectors()(i, k)) > 0.2) {
        u.params[i].identifiable = false;
        u.params[i].structural = true;
        u.params[i].note = "cannot be separated from the others in {" + group + "} (reciprocal condition " +
                           fmt(u.reciprocal_condition) + ")";
      }
  }
  u.covariance.assign(p, std::vector<double>(p));
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) u.covariance[i][j] = C(i, j);
  for (int i = 0; i < p; ++i) {
    auto& e = u.params[i];
    e.std_error = sd[i];
    e.lo = e.value - 1.959964 * sd[i];
    e.hi = e.value + 1.959964 * sd[i];
    if (!e.identifiable) continue;
    const double tol = 1e-9 * (1.0 + std::fabs(lower[i]));
    const bool has_upper = upper[i] > lower[i];
    if (e.value - lower[i] <= tol) {
      e.at_bound = true;
      e.note = "ended on its lower bound " + fmt(lower[i]) + " (95 % upper limit about " +
               fmt(lower[i] + 1.959964 * sd[i]) + "; the interval holds on one side only)";
    } else if (has_upper && upper[i] - e.value <= 1e-9 * (1.0 + std::fabs(upper[i]))) {
      e.at_bound = true;
      e.note = "ended on its upper bound " + fmt(upper[i]) + " (the interval holds on one side only)";
    } else if (!(0.5 * std::fabs(e.value) >= 1.959964 * sd[i])) {
      e.weakly_determined = true;
      e.note = "weakly determined by these logs: " + fmt(e.value) + " +- " + fmt(1.959964 * sd[i]) +
               " (95 %), wider than +-50 % of the value";
    }
  }
  for (const auto& e : u.params)
    if (!e.note.empty()) u.warnings.push_back(e.path + " " + e.note);
  return u;
}

}  // namespace biped::identify
