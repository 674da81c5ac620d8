#include "biped/plant/analytic_plant.h"

#include <cmath>
#include <string>

#include "biped/io/error.h"

namespace biped {

AnalyticPlant::AnalyticPlant(const BipedModel& model, const PlantOptions& options)
    : model_(model), substep_(options.substep) {
  schedule_ = MassSchedule::fromModel(model_);
  inertial_ = dynamics::inertialOf<double>(model_, model_.initialTrunkMass());
  ankle_ = dynamics::jointOf<double>(model_.ankle);
  knee_ = dynamics::jointOf<double>(model_.knee);
  updateCoefficients();
}

void AnalyticPlant::reset(double t_s, const State4& x) {
  t_ = t_s;
  x_ = x;
  inertial_.m2 = schedule_.massAt(t_, x_[0], x_[1]);
  updateCoefficients();
}

void AnalyticPlant::updateCoefficients() {
  const auto& p = inertial_;
  k_.M11 = p.m1 * p.c1 * p.c1 + p.I1 + p.m2 * p.l1 * p.l1 + p.a1 + p.a2;
  k_.M22 = p.m2 * p.c2 * p.c2 + p.I2 + p.a2;
  k_.a2 = p.a2;
  k_.m2l1c2 = p.m2 * p.l1 * p.c2;
  k_.g1 = (p.m1 * p.c1 + p.m2 * p.l1) * p.g;
  k_.g2 = p.m2 * p.c2 * p.g;
  k_.c2 = p.c2;
  k_.l1 = p.l1;
}

// The equations of biped_dynamics.h (accelerations()) with the constants folded and
// the trigonometry of θ1 − θ2 from that of θ1 and θ2: two sincos per call instead of
// four transcendental functions. The tests hold the two to 1e-9 of each other.
State4 AnalyticPlant::f(const State4& x, const Torque2& tau) const {
  const double s1 = std::sin(x[0]), c1 = std::cos(x[0]);
  const double s2 = std::sin(x[1]), c2 = std::cos(x[1]);
  const double s12 = s1 * c2 - c1 * s2, c12 = c1 * c2 + s1 * s2;
  const double w1 = x[2], w2 = x[3];
  const double phi = x[1] - x[0], phid = w2 - w1;
  double t_ankle = tau[0] - ankle_.k * x[0] - ankle_.c * w1;
  double t_knee = tau[1] - knee_.k * phi - knee_.c * phid;
  if (ankle_.f != 0.0) t_ankle -= ankle_.f * std::tanh(w1 / ankle_.v);
  if (knee_.f != 0.0) t_knee -= knee_.f * std::tanh(phid / knee_.v);
  if (body_force_ != 0.0) {
    // The push's generalized forces F ∂x_b/∂θ = (F l1 cos θ1, F c2 cos θ2), expressed
    // as extra joint torques.
    const double q2 = body_force_ * k_.c2 * c2;
    t_knee += q2;
    t_ankle += body_force_ * k_.l1 * c1 + q2;
  }
  const double M12 = k_.m2l1c2 * c12 - k_.a2;
  const double r0 = (t_ankle - t_knee) - (k_.m2l1c2 * s12 * w2 * w2 - k_.g1 * s1);
  const double r1 = t_knee - (-k_.m2l1c2 * s12 * w1 * w1 - k_.g2 * s2);
  const double inv_det = 1.0 / (k_.M11 * k_.M22 - M12 * M12);
  State4 d;
  d << w1, w2, (k_.M22 * r0 - M12 * r1) * inv_det, (k_.M11 * r1 - M12 * r0) * inv_det;
  return d;
}

State4 AnalyticPlant::derivative(const State4& x, const Torque2& tau) const {
  return f(x, clampTorque(tau));
}

Torque2 AnalyticPlant::step(const Torque2& tau_in, double dt) {
  const Torque2 tau = clampTorque(tau_in);
  const double mass = schedule_.massAt(t_, x_[0], x_[1]);
  if (mass != inertial_.m2) {
    inertial_.m2 = mass;
    updateCoefficients();
  }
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
