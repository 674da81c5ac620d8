#include "identify/covariance.h"

#include <Eigen/Dense>
#include <algorithm>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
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

// The blocks' own leverage (CR2, Bell & McCaffrey 2002): a block's residuals are
// shrunk by the fit toward zero by (I − Hat_bb), Hat_bb = J_b H⁻¹ J_bᵀ, most where the
// block has nuisance parameters of its own (output error's segment states), so its
// score is formed from (I − Hat_bb)^(−1/2) r_b; unbiased for white residuals.
class Leverage {
 public:
  Leverage(const Eigen::SparseMatrix<double>& J, const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& ldlt,
           Eigen::Index n)
      : Jr_(J), ldlt_(ldlt), n_(n) {
    if (n <= 300) Hinv_ = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  }

  // (I − Hat_bb)^(−1/2) r for the block of rows r0 .. r0 + m − 1.
  Eigen::VectorXd adjusted(Eigen::Index r0, Eigen::Index m, const Eigen::VectorXd& r) const {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index i = r0; i < r0 + m; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Jr_, i); it; ++it)
        if (it.value() != 0.0) cols.push_back(it.col());
    std::sort(cols.begin(), cols.end());
    cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
    const Eigen::Index c = static_cast<Eigen::Index>(cols.size());
    if (c == 0) return r;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, c), K(c, c);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Jr_, r0 + i); it; ++it) {
        const auto at = std::lower_bound(cols.begin(), cols.end(), it.col());
        if (at != cols.end() && *at == it.col()) A(i, at - cols.begin()) = it.value();
      }
    if (Hinv_.size()) {
      for (Eigen::Index a = 0; a < c; ++a)
        for (Eigen::Index b = 0; b < c; ++b) K(a, b) = Hinv_(cols[a], cols[b]);
    } else {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n_, c);
      for (Eigen::Index a = 0; a < c; ++a) E(cols[a], a) = 1.0;
      const Eigen::MatrixXd Z = ldlt_.solve(E);
      for (Eigen::Index a = 0; a < c; ++a)
        for (Eigen::Index b = 0; b < c; ++b) K(a, b) = Z(cols[a], b);
    }
    // Hat_bb = W Wᵀ with W = A K^(1/2); its nonzero eigenvalues are those of WᵀW.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ek(0.5 * (K + K.transpose()));
    const Eigen::MatrixXd W = A * ek.eigenvectors() * ek.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ew(W.transpose() * W);
    Eigen::VectorXd out = r;
    for (Eigen::Index k = 0; k < c; ++k) {
      const double lam = ew.eigenvalues()[k];
      if (!(lam > 1e-12)) continue;
      const Eigen::VectorXd u = W * ew.eigenvectors().col(k) / std::sqrt(lam);
      out += (1.0 / std::sqrt(std::max(1.0 - lam, 1e-3)) - 1.0) * u * u.dot(r);
    }
    return out;
  }

 private:
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Jr_;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& ldlt_;
  Eigen::Index n_;
  Eigen::MatrixXd Hinv_;
};

// The Jacobian of the residual blocks `order` with respect to the blocks `free`
// (sparse), and the residuals.
Eigen::SparseMatrix<double> sparseJacobian(ceres::Problem& problem, const std::vector<double*>& free,
                                           const std::vector<ceres::ResidualBlockId>& order, std::vector<double>& res) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = free;
  eo.residual_blocks = order;
  eo.num_threads = 1;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, nullptr, &res, nullptr, &crs);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(crs.values.size());
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) trip.emplace_back(i, crs.cols[k], crs.values[k]);
  Eigen::SparseMatrix<double> J(crs.num_rows, crs.num_cols);
  J.setFromTriplets(trip.begin(), trip.end());
  return J;
}

// The data blocks' scores, per series, Bartlett-weighted over `hac_lag` neighbours (Ω),
// the white-residual counterpart XᵀJ_dᵀJ_dX (unscaled), and the data residuals' sum of
// squares.
struct Scores {
  Eigen::MatrixXd Omega, White;
  double ss = 0;
};
Scores dataScores(const UncertaintyOptions& options, const Eigen::MatrixXd& B, const std::vector<Eigen::Index>& start,
                  const std::vector<double>& res, const Leverage& leverage, int p) {
  Scores sc;
  sc.Omega = Eigen::MatrixXd::Zero(p, p);
  sc.White = Eigen::MatrixXd::Zero(p, p);
  size_t b0 = 0;
  for (const auto& series : options.ordered_blocks) {
    const Eigen::Index nb = static_cast<Eigen::Index>(series.size());
    Eigen::MatrixXd G(nb, p);
    for (Eigen::Index k = 0; k < nb; ++k) {
      const size_t b = b0 + static_cast<size_t>(k);
      const Eigen::Index r0 = start[b], m = start[b + 1] - start[b];
      const Eigen::VectorXd rb = Eigen::Map<const Eigen::VectorXd>(res.data() + r0, m);
      G.row(k) = (B.middleRows(r0, m).transpose() * leverage.adjusted(r0, m, rb)).transpose();
      sc.White += B.middleRows(r0, m).transpose() * B.middleRows(r0, m);
      sc.ss += rb.squaredNorm();
    }
    sc.Omega += G.transpose() * G;
    for (int l = 1; l <= options.hac_lag && l < nb; ++l) {
      const double w = 1.0 - static_cast<double>(l) / (options.hac_lag + 1);
      const Eigen::MatrixXd Xl = G.topRows(nb - l).transpose() * G.bottomRows(nb - l);
      sc.Omega += w * (Xl + Xl.transpose());
    }
    b0 += series.size();
  }
  return sc;
}

// The sandwich H⁻¹ (f·Ω + Σ v J_pᵀJ_p) H⁻¹ of uncertainty.h over every free parameter
// block, its block `block` (size p) returned in S; `inflation` the mean generalized
// eigenvalue of f·Ω against the white-residual variance σ²·XᵀJ_dᵀJ_dX of the same
// estimator. False when H cannot be factored.
bool sandwichCovariance(ceres::Problem& problem, double* block, int p, size_t residuals,
                        const UncertaintyOptions& options, Eigen::MatrixXd& S, double& inflation) {
  // Free parameter blocks, `block` first.
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  std::vector<double*> free = {block};
  for (double* b : blocks)
    if (b != block && !problem.IsParameterBlockConstant(b)) free.push_back(b);
  Eigen::Index n = 0;
  for (double* b : free) n += problem.ParameterBlockSize(b);
  // Data blocks, then priors.
  std::vector<ceres::ResidualBlockId> order;
  for (const auto& series : options.ordered_blocks) order.insert(order.end(), series.begin(), series.end());
  const size_t data_blocks = order.size();
  for (const auto& [id, v] : options.prior_blocks) order.push_back(id);
  std::vector<double> res;
  const Eigen::SparseMatrix<double> J = sparseJacobian(problem, free, order, res);
  const Eigen::SparseMatrix<double> H = Eigen::SparseMatrix<double>(J.transpose()) * J;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
  if (ldlt.info() != Eigen::Success) return false;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, p);
  for (int i = 0; i < p; ++i) E(i, i) = 1.0;
  const Eigen::MatrixXd X = ldlt.solve(E);
  if (ldlt.info() != Eigen::Success || !X.allFinite()) return false;
  const Eigen::MatrixXd B = J * X;  // each residual's influence on the parameters
  // Row ranges of the blocks.
  std::vector<Eigen::Index> start(order.size() + 1, 0);
  for (size_t b = 0; b < order.size(); ++b)
    start[b + 1] = start[b] + problem.GetCostFunctionForResidualBlock(order[b])->num_residuals();
  const Leverage leverage(J, ldlt, n);
  const Scores sc = dataScores(options, B, start, res, leverage, p);
  // (The leverage adjustment replaces a global small-sample factor N / (N − n).)
  (void)residuals;
  const double f = 1.0;
  S = sc.Omega;
  for (size_t k = 0; k < options.prior_blocks.size(); ++k) {
    const size_t b = data_blocks + k;
    const Eigen::MatrixXd Bp = B.middleRows(start[b], start[b + 1] - start[b]);
    S += options.prior_blocks[k].second * (Bp.transpose() * Bp);
  }
  // The same estimator's variance were the data residuals white with their variance.
  const Eigen::Index data_rows = start[data_blocks];
  const double sigma2 = sc.ss / std::max(1.0, static_cast<double>(data_rows) - static_cast<double>(n));
  const Eigen::MatrixXd White = sigma2 * sc.White;
  inflation = 1.0;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ge(f * sc.Omega, White);
  if (ge.info() == Eigen::Success && ge.eigenvalues().allFinite()) inflation = ge.eigenvalues().mean();
  return S.allFinite();
}

// r = √w (x_i − centre)/σ on one entry of a parameter block of size p.
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(int p, int i, double centre, double sigma, const double* weight)
      : i_(i), centre_(centre), inv_sigma_(1.0 / sigma), weight_(weight) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(p);
  }
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    const double s = std::sqrt(*weight_) * inv_sigma_;
    r[0] = s * (x[0][i_] - centre_);
    if (jac && jac[0]) {
      const int p = parameter_block_sizes()[0];
      for (int k = 0; k < p; ++k) jac[0][k] = k == i_ ? s : 0.0;
    }
    return true;
  }

 private:
  int i_;
  double centre_, inv_sigma_;
  const double* weight_;
};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The parameters that take part in an unresolved direction `v` (components > 0.2), as
// "a, b, c".
std::string inseparableGroup(const Eigen::VectorXd& v, const std::vector<std::string>& paths) {
  std::string group;
  for (size_t i = 0; i < paths.size(); ++i)
    if (std::fabs(v[static_cast<Eigen::Index>(i)]) > 0.2) group += (group.empty() ? "" : ", ") + paths[i];
  return group;
}

// Without a covariance: which parameters the data cannot see or cannot separate, from
// the normalized information matrix of the fitted parameters alone.
void explainRankDeficiency(ceres::Problem& problem, double* block, const std::vector<std::string>& paths,
                           Uncertainty& u) {
  const int p = static_cast<int>(paths.size());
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
    const std::string group = inseparableGroup(es.eigenvectors().col(k), paths);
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
}

// The correlation of C, its reciprocal condition, and the parameters in a direction
// it cannot resolve (not identifiable).
Eigen::VectorXd correlationOf(const Eigen::MatrixXd& C, const std::vector<std::string>& paths, Uncertainty& u) {
  const int p = static_cast<int>(paths.size());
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
    const std::string group = inseparableGroup(es.eigenvectors().col(k), paths);
    for (int i = 0; i < p; ++i)
      if (std::fabs(es.eigenvectors()(i, k)) > 0.2) {
        u.params[i].identifiable = false;
        u.params[i].structural = true;
        u.params[i].note = "cannot be separated from the others in {" + group + "} (reciprocal condition " +
                           fmt(u.reciprocal_condition) + ")";
      }
  }
  return sd;
}

// Standard errors, 95 % intervals and the flags of each parameter (at a bound, weakly
// determined), with the notes that say so.
void intervals(const Eigen::VectorXd& sd, const std::vector<double>& lower, const std::vector<double>& upper,
               Uncertainty& u) {
  const int p = static_cast<int>(u.params.size());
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
}

}  // namespace

std::vector<std::pair<ceres::ResidualBlockId, double>> addGaussianPriors(ceres::Problem& problem, double* x, int p,
                                                                       const std::vector<double>& centre,
                                                                       const std::vector<double>& sigma,
                                                                       const double* weight) {
  std::vector<std::pair<ceres::ResidualBlockId, double>> out;
  for (int i = 0; i < p && i < static_cast<int>(sigma.size()); ++i)
    if (sigma[i] > 0) out.emplace_back(problem.AddResidualBlock(new PriorCost(p, i, centre[i], sigma[i], weight), nullptr, x), 1.0);
  return out;
}

void markPriors(Uncertainty& u, const std::vector<double>& sigma) {
  for (size_t i = 0; i < u.params.size() && i < sigma.size(); ++i) {
    auto& e = u.params[i];
    e.prior_sigma = sigma[i];
    if (!(sigma[i] > 0) || !e.identifiable) continue;
    e.prior_dominated = e.std_error > sigma[i] / std::sqrt(2.0);
    if (e.prior_dominated) {
      const std::string n = "prior-dominated: the data carry less about it than the prior (sigma " + fmt(e.std_error) +
                            " against the prior's " + fmt(sigma[i]) + ")";
      e.note = e.note.empty() ? n : e.note + "; " + n;
      u.warnings.push_back(e.path + " " + n);
    }
  }
}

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
    explainRankDeficiency(problem, block, paths, u);
    return u;
  }

  Eigen::MatrixXd C = u.sigma2 * C0;
  if (!options.ordered_blocks.empty() &&
      (options.sandwich || options.hac_lag > 0 || !options.prior_blocks.empty())) {
    Eigen::MatrixXd S;
    double inflation = 1.0;
    if (sandwichCovariance(problem, block, p, residuals, options, S, inflation)) {
      C = S;
      u.inflation = inflation;
      u.sandwich = true;
    } else {
      u.warnings.push_back("the sandwich covariance could not be formed; the intervals assume white residuals");
    }
  }

  const Eigen::VectorXd sd = correlationOf(C, paths, u);
  u.covariance.assign(p, std::vector<double>(p));
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) u.covariance[i][j] = C(i, j);
  intervals(sd, lower, upper, u);
  for (const auto& e : u.params)
    if (!e.note.empty()) u.warnings.push_back(e.path + " " + e.note);
  return u;
}

}  // namespace biped::identify
