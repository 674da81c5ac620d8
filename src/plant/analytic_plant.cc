#include "biped/plant/analytic_plant.h"

#include <cmath>
#include <string>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "plant/fast_trig.h"
#include "plant/dormand_prince.h"
#include "plant/verner7.h"

namespace biped {

AnalyticPlant::AnalyticPlant(const BipedModel& model, const PlantOptions& options)
    : model_(model),
      substep_(options.substep),
      own_(options.integrator == "vern7" || options.integrator == "dp5"),
      dp5_(options.integrator == "dp5"),
      tolerance_(options.accuracy) {
  // ceil(dt / substep) below needs a finite, positive substep (0 would be undefined).
  if (!(substep_ > 0) || !std::isfinite(substep_))
    throw InputError("analytic plant: substep must be a positive number of seconds, got " +
                     io::formatDouble(substep_));
  if (own_ && (!(tolerance_ > 0) || !std::isfinite(tolerance_)))
    throw InputError("analytic plant: accuracy must be a positive number, got " +
                     io::formatDouble(tolerance_));
  schedule_ = MassSchedule::fromModel(model_);
  inertial_ = dynamics::inertialOf<double>(model_, model_.initialTrunkMass());
  ankle_ = dynamics::jointOf<double>(model_.ankle);
  knee_ = dynamics::jointOf<double>(model_.knee);
  // A Coulomb term's crossing is a few milliseconds of a control step: vern7 resolves it
  // in unequal substeps there (1.9-3.1x fewer evaluations on friction models' sweep
  // steps) and keeps equal ones on smooth models, where unequal ones cost more.
  unequal_ = own_ && !dp5_ && (ankle_.f != 0.0 || knee_.f != 0.0);
  updateCoefficients();
}

void AnalyticPlant::reset(double t_s, const State4& x) {
  t_ = t_s;
  x_ = x;
  substeps_ = 1;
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
  double s1, c1, s2, c2;
  trig::sinCos(x[0], &s1, &c1);
  trig::sinCos(x[1], &s2, &c2);
  const double s12 = s1 * c2 - c1 * s2, c12 = c1 * c2 + s1 * s2;
  const double w1 = x[2], w2 = x[3];
  const double phi = x[1] - x[0], phid = w2 - w1;
  double t_ankle = ankle_.g * tau[0] - ankle_.k * x[0] - ankle_.c * w1;
  double t_knee = knee_.g * tau[1] - knee_.k * phi - knee_.c * phid;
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
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError("analytic plant: step dt must be a positive number of seconds, got " +
                     io::formatDouble(dt));
  const Torque2 tau = clampTorque(tau_in);
  const double mass = schedule_.massAt(t_, x_[0], x_[1]);
  if (mass != inertial_.m2) {
    inertial_.m2 = mass;
    updateCoefficients();
  }
  State4 x = x_;
  if (own_) {
    auto deriv = [this, &tau](const double* y, double* d) {
      const State4 r = f(State4(y[0], y[1], y[2], y[3]), tau);
      for (int i = 0; i < 4; ++i) d[i] = r[i];
    };
    // At least ceil(dt / substep) substeps: `substep` is the largest step either way.
    const double at_least = std::ceil(dt / substep_ - 1e-9);
    if (at_least > 4096)
      throw InputError("analytic plant: step of " + io::formatDouble(dt) + " s at substep " +
                       io::formatDouble(substep_) + " s needs more than 4096 substeps");
    long evaluations = 0;
    const int min_n = std::max(1, static_cast<int>(at_least));
    const bool ok =
        dp5_ ? dormand_prince::integrate<4>(deriv, x.data(), dt, tolerance_, &substeps_, min_n,
                                            4096, &evaluations)
        : unequal_ ? verner7::integrateAdaptive<4>(deriv, x.data(), dt, tolerance_, &substeps_,
                                                   min_n, 4096, &evaluations)
                   : verner7::integrate<4>(deriv, x.data(), dt, tolerance_, &substeps_, min_n,
                                           4096, &evaluations);
    if (!ok)
      throw SimulationError("analytic plant: integrator could not meet accuracy " +
                            io::formatDouble(tolerance_) + " at t = " + std::to_string(t_) +
                            " s (state non-finite or too fast)");
  } else {
    const double substeps = std::ceil(dt / substep_ - 1e-9);
    if (substeps > 1e8)
      throw InputError("analytic plant: step of " + io::formatDouble(dt) + " s at substep " +
                       io::formatDouble(substep_) + " s needs more than 1e8 substeps");
    const int n = std::max(1, static_cast<int>(substeps));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      const State4 k1 = f(x, tau);
      const State4 k2 = f(x + 0.5 * h * k1, tau);
      const State4 k3 = f(x + 0.5 * h * k2, tau);
      const State4 k4 = f(x + h * k3, tau);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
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
