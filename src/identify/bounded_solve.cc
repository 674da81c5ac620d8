#include "identify/bounded_solve.h"

#include <cmath>
#include <limits>
#include <vector>

namespace biped::identify {

namespace {

// The box of each parameter: upper is +inf where ParameterSet has none.
struct Box {
  std::vector<double> lower, upper;
  explicit Box(const ParameterSet& ps) {
    for (const auto& q : ps.params()) {
      lower.push_back(q.lower);
      upper.push_back(q.hasUpper() ? q.upper : std::numeric_limits<double>::infinity());
    }
  }
  bool onBound(size_t i, double v) const { return v == lower[i] || v == upper[i]; }
};

// Stops a solve once a free parameter has sat on its bound for two accepted steps in a
// row (Ceres writes the iterate back each iteration: update_state_every_iteration), so
// the creeping that the projection causes is not waited out.
class BoundWatch final : public ceres::IterationCallback {
 public:
  BoundWatch(const double* x, const Box& box, const std::vector<bool>& held)
      : x_(x), box_(box), held_(held), streak_(held.size(), 0) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0 || !s.step_is_successful) return ceres::SOLVER_CONTINUE;
    bool stop = false;
    for (size_t i = 0; i < held_.size(); ++i) {
      streak_[i] = !held_[i] && box_.onBound(i, x_[i]) ? streak_[i] + 1 : 0;
      stop = stop || streak_[i] >= 2;
    }
    return stop ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const double* x_;
  const Box& box_;
  const std::vector<bool>& held_;
  std::vector<int> streak_;
};

}  // namespace

BoundedSolve solveBounded(ceres::Problem& problem, double* x, const ParameterSet& ps,
                          const ceres::Solver::Options& options, const std::string& title) {
  const size_t p = ps.size();
  const Box box(ps);
  std::vector<bool> held(p, false);
  BoundedSolve out;
  // Every round either holds a parameter more or releases one whose gradient points
  // inward; the bound keeps a cycle from running on (each round is a full solve).
  const int max_rounds = static_cast<int>(3 * p + 2);
  for (int round = 0; round < max_rounds; ++round) {
    std::vector<int> constant;
    for (size_t i = 0; i < p; ++i)
      if (held[i]) constant.push_back(static_cast<int>(i));
    const bool all = constant.size() == p;
    if (all) problem.SetParameterBlockConstant(x);
    else problem.SetManifold(x, constant.empty() ? nullptr : new ceres::SubsetManifold(static_cast<int>(p), constant));

    ceres::Solver::Options so = options;
    // The projected line search Ceres runs on a bounded problem evaluates the Jacobian
    // again at every iteration and returned the same steps here; the active set does
    // what it was for.
    so.max_num_line_search_step_size_iterations = 0;
    BoundWatch watch(x, box, held);
    so.update_state_every_iteration = true;
    so.callbacks.push_back(&watch);
    ceres::Solve(so, &problem, &out.summary);
    ++out.solves;
    out.report += title + (constant.empty() ? "" : " (" + std::to_string(constant.size()) + " held on a bound)") +
                  " ==\n" + out.summary.FullReport() + "\n";
    if (all) problem.SetParameterBlockVariable(x);

    bool changed = false;
    for (size_t i = 0; i < p; ++i)
      if (!held[i] && box.onBound(i, x[i])) held[i] = changed = true;
    if (changed || out.summary.termination_type == ceres::USER_SUCCESS) continue;
    if (constant.empty() || out.summary.termination_type != ceres::CONVERGENCE) break;
    // Converged with some held: release those the cost would move into the box.
    problem.SetManifold(x, nullptr);
    ceres::Problem::EvaluateOptions eo;
    eo.parameter_blocks = {x};
    std::vector<double> gradient;
    double cost = 0;
    problem.Evaluate(eo, &cost, nullptr, &gradient, nullptr);
    for (size_t i = 0; i < p; ++i) {
      if (!held[i]) continue;
      const bool inward = (x[i] == box.lower[i] && gradient[i] < 0) || (x[i] == box.upper[i] && gradient[i] > 0);
      if (inward) held[i] = false, changed = true;
    }
    if (!changed) break;
  }
  problem.SetManifold(x, nullptr);
  for (size_t i = 0; i < p; ++i) out.held += held[i] ? 1 : 0;
  return out;
}

}  // namespace biped::identify
