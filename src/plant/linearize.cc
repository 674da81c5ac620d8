#include "biped/plant/linearize.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <unsupported/Eigen/MatrixFunctions>

namespace biped {

LinearModel linearize(const Plant& plant, const State4& x0, const Torque2& tau0, double eps) {
  LinearModel lin;
  for (int i = 0; i < 4; ++i) {
    State4 dx = State4::Zero();
    dx[i] = eps;
    lin.A.col(i) = (plant.derivative(x0 + dx, tau0) - plant.derivative(x0 - dx, tau0)) / (2 * eps);
  }
  for (int j = 0; j < 2; ++j) {
    Torque2 du = Torque2::Zero();
    du[j] = eps;
    lin.B.col(j) = (plant.derivative(x0, tau0 + du) - plant.derivative(x0, tau0 - du)) / (2 * eps);
  }
  return lin;
}

DiscreteModel discretizeZoh(const LinearModel& lin, double dt) {
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.topLeftCorner<4, 4>() = lin.A * dt;
  M.topRightCorner<4, 2>() = lin.B * dt;
  const Eigen::Matrix<double, 6, 6> E = M.exp();
  DiscreteModel d;
  d.Ad = E.topLeftCorner<4, 4>();
  d.Bd = E.topRightCorner<4, 2>();
  d.dt = dt;
  return d;
}

std::vector<double> unstablePoles(const Eigen::Matrix4d& A) {
  Eigen::EigenSolver<Eigen::Matrix4d> es(A);
  std::vector<double> out;
  for (int i = 0; i < 4; ++i) {
    const double re = es.eigenvalues()[i].real();
    if (re > 0) out.push_back(re);
  }
  std::sort(out.rbegin(), out.rend());
  return out;
}

}  // namespace biped
