#include "plant/analytic_plant.h"

#include <cmath>
#include <string>

#include "io/error.h"

namespace biped {

AnalyticPlant::AnalyticPlant(const BipedModel& model, const PlantOptions& options)
    : model_(model), substep_(options.substep) {
  schedule_ = MassSchedule::fromModel(model_);
  inertial_ = dynamics::inertialOf<double>(model_, model_.initialTrunkMass());
  ankle_ = dynamics::jointOf<double>(model_.ankle);
  knee_ = dynamics::jointOf<double>(model_.knee);
}

void AnalyticPlant::reset(double t_s, const State4& x) {
  t_ = t_s;
  x_ = x;
  inertial_.m2 = schedule_.massAt(t_, x_[0], x_[1]);
}

State4 AnalyticPlant::f(const State4& x, const Torque2& tau) const {
  double acc[2];
  if (body_force_ != 0.0) {
    // The push's generalized forces are F ∂x_b/∂θ: (F l1 cos θ1, F c2 cos θ2). Mapped
    // back onto motor torques: τ_knee += F c2 cos θ2, τ_ankle += F (l1 cos θ1 + c2 cos θ2).
    const double q2 = body_force_ * inertial_.c2 * std::cos(x[1]);
    const double q1 = body_force_ * inertial_.l1 * std::cos(x[0]);
    dynamics::accelerations(inertial_, ankle_, knee_, x[0], x[1], x[2], x[3], tau[0] + q1 + q2,
                            tau[1] + q2, acc);
  } else {
    dynamics::accelerations(inertial_, ankle_, knee_, x[0], x[1], x[2], x[3], tau[0], tau[1], acc);
  }
  State4 d;
  d << x[2], x[3], acc[0], acc[1];
  return d;
}

State4 AnalyticPlant::derivative(const State4& x, const Torque2& tau) const {
  return f(x, clampTorque(tau));
}

Torque2 AnalyticPlant::step(const Torque2& tau_in, double dt) {
  const Torque2 tau = clampTorque(tau_in);
  inertial_.m2 = schedule_.massAt(t_, x_[0], x_[1]);
  const int n = std::max(1, static_cast<int>(std::ceil(dt / substep_ - 1e-9)));
  const double h = dt / n;
  State4 x = x_;
  for (int i = 0; i < n; ++i) {
    const State4 k1 = f(x, tau);
    const State4 k2 = f(x + 0.5 * h * k1, tau);
    const State4 k3 = f(x + 0.5 * h * k2, tau);
    const State4 k4 = f(x + h * k3, tau);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if (!x.allFinite())
    throw SimulationError("analytic plant: state became non-finite at t = " +
                          std::to_string(t_ + dt) + " s");
  x_ = x;
  t_ += dt;
  return tau;
}

double AnalyticPlant::energy() const {
  return dynamics::totalEnergy(inertial_, ankle_, knee_, x_[0], x_[1], x_[2], x_[3]);
}

}  // namespace biped
