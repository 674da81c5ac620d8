#pragma once
// Linearization of a plant at an equilibrium, numerically from the plant itself (so
// the Simbody plant and the twin each give their own), and its zero-order-hold
// discretization at the control period.
#include <Eigen/Core>
#include <vector>

#include "biped/plant/plant.h"

namespace biped {

struct LinearModel {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();              // ∂ẋ/∂x, 1/s
  Eigen::Matrix<double, 4, 2> B = Eigen::Matrix<double, 4, 2>::Zero();  // ∂ẋ/∂τ
};

struct DiscreteModel {
  Eigen::Matrix4d Ad = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 2> Bd = Eigen::Matrix<double, 4, 2>::Zero();
  double dt = 0.0;
};

// Central differences of plant.derivative() around (x0, tau0) with the plant's
// current trunk mass.
LinearModel linearize(const Plant& plant, const State4& x0 = State4::Zero(),
                      const Torque2& tau0 = Torque2::Zero(), double eps = 1e-6);

// x_{k+1} = Ad x_k + Bd τ_k with τ held over dt: exp([[A, B], [0, 0]] dt).
DiscreteModel discretizeZoh(const LinearModel& lin, double dt_s);

// Real parts of the eigenvalues of A that are > 0, largest first (1/s).
std::vector<double> unstablePoles(const Eigen::Matrix4d& A);

}  // namespace biped
