#include "biped/learn/paper_analysis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>

#include "biped/learn/rng.h"
#include "biped/model/mass_schedule.h"
#include "biped/plant/linearize.h"
#include "biped/plant/plant.h"

namespace biped::learn {

namespace {

// Depth-first over every level sequence from x; returns the most steps survived
// (a failing step counts, as in evaluation: the episode length).
long deepest(Plant& p, const State4& x, double t, double dt, const std::vector<double>& levels,
             const FailureBounds& b, int depth, int max_depth, long& leaves, bool& limited) {
  if (depth >= max_depth) {
    limited = true;
    ++leaves;
    return depth;
  }
  long best = depth;
  for (double u : levels) {
    p.reset(t, x);
    p.step(Torque2(u, 0.0), dt);
    const State4 y = p.state();
    if (b.violated(y)) {
      ++leaves;
      best = std::max<long>(best, depth + 1);
      continue;
    }
    best = std::max(best, deepest(p, y, t + dt, dt, levels, b, depth + 1, max_depth, leaves, limited));
  }
  return best;
}

}  // namespace

PaperAnalysis analysePaperSetting(const BipedModel& model, double trunk_mass, double dt,
                                  const std::vector<double>& levels, const FailureBounds& bounds,
                                  PlantKind plant_kind, int max_depth, long random_starts,
                                  double start_range, uint64_t seed) {
  PaperAnalysis a;
  a.trunk_mass = trunk_mass;
  auto ref = makePlant(plant_kind, model);
  ref->setSchedule(MassSchedule::constant(trunk_mass));
  ref->reset(0.0, State4::Zero());
  const LinearModel lin = linearize(*ref);
  a.unstable_poles = unstablePoles(lin.A);
  if (!a.unstable_poles.empty()) a.growth_per_step = std::exp(a.unstable_poles.front() * dt);
  a.accel_per_torque[0] = lin.B(2, 0);
  a.accel_per_torque[1] = lin.B(3, 0);
  {
    Eigen::EigenSolver<Eigen::Matrix4d> es(lin.A);
    int best = 0;
    for (int i = 1; i < 4; ++i)
      if (es.eigenvalues()[i].real() > es.eigenvalues()[best].real()) best = i;
    const Eigen::Vector4cd v = es.eigenvectors().col(best);
    if (std::abs(v[0]) > 0) a.fast_mode_ratio = (v[1] / v[0]).real();
  }
  for (double u : levels) {
    ref->reset(0.0, State4::Zero());
    ref->step(Torque2(u, 0.0), dt);
    a.one_step.push_back(ref->state());
  }
  a.two_step_min_theta2 = INFINITY;
  for (double u : levels) {
    ref->reset(0.0, State4::Zero());
    ref->step(Torque2(levels.back(), 0.0), dt);
    ref->step(Torque2(u, 0.0), dt);
    if (std::fabs(ref->state()[1]) < a.two_step_min_theta2) {
      a.two_step_min_theta2 = std::fabs(ref->state()[1]);
      a.two_step_best_level = u;
    }
  }
  auto twin = makePlant(PlantKind::kAnalytic, model);
  twin->setSchedule(MassSchedule::constant(trunk_mass));
  a.longest_from_upright =
      deepest(*twin, State4::Zero(), 0.0, dt, levels, bounds, 0, max_depth, a.sequences, a.depth_limited);
  a.random_starts = random_starts;
  for (long i = 0; i < random_starts; ++i) {
    Rng rng = Rng::stream(seed, 99, static_cast<uint64_t>(i));
    State4 x;
    for (int k = 0; k < 4; ++k) x[k] = rng.uniform(-start_range, start_range);
    a.longest_from_random = std::max(
        a.longest_from_random, deepest(*twin, x, 0.0, dt, levels, bounds, 0, max_depth, a.sequences,
                                       a.depth_limited));
  }
  return a;
}

}  // namespace biped::learn
