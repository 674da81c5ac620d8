#pragma once
// The classical baseline: discrete LQR on the zero-order-hold linearization of the
// plant at upright, torque saturated at the joint limits by the plant.
#include <Eigen/Core>

#include "biped/plant/plant.h"
#include "biped/control/controller.h"
#include "biped/plant/linearize.h"

namespace biped {

struct LqrWeights {
  Eigen::Vector4d q = Eigen::Vector4d(1.0, 1.0, 0.01, 0.01);  // state weights (diagonal)
  double r = 0.01;                                            // torque weight, 1/(N m)²
};

// Solves the discrete algebraic Riccati equation for the actuated inputs only (joints
// with torque_limit > 0) by fixed-point iteration; returns K (2×4, rows of unactuated
// joints zero) for τ = −K x. Throws std::runtime_error if it does not converge.
Eigen::Matrix<double, 2, 4> solveDlqr(const DiscreteModel& d, const LqrWeights& w,
                                      const bool actuated[2]);

// The discounted LQR of one input, the ankle (column 0 of d.Bd), with state cost Q and
// torque cost r: V(x) = −xᵀPx with P = Aᵀ(S − SB(r + BᵀSB)⁻¹BᵀS)A, S = Q + γP, by
// fixed-point iteration from P = 0. Returns S and the greedy gain of
// Q0(x, a) = −[(Ax + Ba)ᵀS(Ax + Ba) + r a²] (τ = −K x, knee row zero). Throws
// std::runtime_error if the iteration does not converge (the Q-learning prior).
struct DiscountedLqr {
  Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 2, 4> K = Eigen::Matrix<double, 2, 4>::Zero();
};
DiscountedLqr solveDiscountedLqr(const DiscreteModel& d, const Eigen::Matrix4d& Q, double r, double gamma);

// The design model of LQR (and of the Q-learning prior): a fresh plant of `kind` built
// from `model` with the trunk mass fixed at `design_mass` and Coulomb friction left out
// (its linearized, smoothed slope is a damping f/v_f that holds only within ±v_f, 0.01
// rad/s; gains designed on it chatter), linearized at upright.
LinearModel designLinearization(const BipedModel& model, double design_mass,
                                PlantKind plant_kind = PlantKind::kAnalytic);

// τ = −K x, with K designed on `plant` at its current trunk mass.
class LqrController final : public Controller {
 public:
  explicit LqrController(const Eigen::Matrix<double, 2, 4>& K) : K_(K) {}
  // Designs on designLinearization(model, design_mass, plant_kind), discretized at dt.
  static LqrController design(const BipedModel& model, double design_mass, double dt_s,
                              const LqrWeights& w = {}, PlantKind plant_kind = PlantKind::kAnalytic);

  Torque2 act(const Observation& obs) override { return -K_ * obs.x; }
  std::string name() const override { return "lqr"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<LqrController>(K_); }
  const Eigen::Matrix<double, 2, 4>& gain() const { return K_; }

 private:
  Eigen::Matrix<double, 2, 4> K_;
};

}  // namespace biped
