#pragma once
// The closed-form twin: the Lagrange equations of biped_dynamics.h, integrated with
// Verner's 7(6) pair per control step (integrator "vern7", the default; in unequal
// substeps where the model has Coulomb friction), Dormand–Prince
// 5(4) ("dp5"), or classical RK4 at a fixed substep (any other name). Far cheaper than
// Simbody, so training runs on it; Simbody stays the reference the two are checked
// against.
#include "biped/plant/biped_dynamics.h"
#include "biped/plant/plant.h"

namespace biped {

class AnalyticPlant final : public Plant {
 public:
  AnalyticPlant(const BipedModel& model, const PlantOptions& options = {});

  void reset(double t_s, const State4& x) override;
  Torque2 step(const Torque2& tau, double dt_s) override;
  double time() const override { return t_; }
  State4 state() const override { return x_; }
  double trunkMass() const override { return inertial_.m2; }
  double energy() const override;
  State4 derivative(const State4& x, const Torque2& tau) const override;
  const BipedModel& model() const override { return model_; }
  std::string name() const override { return "analytic"; }
  void setBodyForce(double fx_N) override { body_force_ = fx_N; }

 private:
  State4 f(const State4& x, const Torque2& tau) const;  // unclamped
  void updateCoefficients();  // after a trunk-mass change
  BipedModel model_;
  double substep_;
  bool own_ = true;       // an error-controlled pair of ours (vern7 or dp5), else RK4 at substep_
  bool dp5_ = false;      // that pair is Dormand–Prince 5(4), not Verner 7(6)
  bool unequal_ = false;  // vern7 in unequal substeps (a model with Coulomb friction)
  double tolerance_;      // vern7's / dp5's error tolerance (PlantOptions::accuracy)
  int substeps_ = 1;      // vern7 / dp5: substeps per control step, adapted, reset per episode
  dynamics::Inertial<double> inertial_;
  dynamics::Joint<double> ankle_, knee_;
  double body_force_ = 0.0;  // N, horizontal, at the trunk's centre of mass
  // Mass-dependent constants of biped_dynamics.h, folded once per mass change:
  // M11, M22, the M12 and Coriolis factor m2 l1 c2, the gravity factors.
  struct Coefficients {
    double M11 = 0, M22 = 0, a2 = 0, m2l1c2 = 0, g1 = 0, g2 = 0, c2 = 0, l1 = 0;
  } k_;
  double t_ = 0.0;
  State4 x_ = State4::Zero();
};

}  // namespace biped
