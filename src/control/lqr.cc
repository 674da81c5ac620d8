#include "biped/control/lqr.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace biped {

Eigen::Matrix<double, 2, 4> solveDlqr(const DiscreteModel& d, const LqrWeights& w,
                                      const bool actuated[2]) {
  std::vector<int> cols;
  for (int j = 0; j < 2; ++j)
    if (actuated[j]) cols.push_back(j);
  Eigen::Matrix<double, 2, 4> K = Eigen::Matrix<double, 2, 4>::Zero();
  if (cols.empty()) return K;
  const int m = static_cast<int>(cols.size());
  Eigen::MatrixXd B(4, m);
  for (int j = 0; j < m; ++j) B.col(j) = d.Bd.col(cols[j]);
  const Eigen::Matrix4d A = d.Ad;
  const Eigen::Matrix4d Q = w.q.asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(m, m) * w.r;
  Eigen::Matrix4d P = Q;
  for (int it = 0; it < 200000; ++it) {
    const Eigen::MatrixXd S = R + B.transpose() * P * B;
    const Eigen::MatrixXd G = S.ldlt().solve(B.transpose() * P * A);
    const Eigen::Matrix4d Pn = Q + A.transpose() * P * (A - B * G);
    const double change = (Pn - P).norm();
    P = 0.5 * (Pn + Pn.transpose());
    if (change <= 1e-12 * std::max(1.0, P.norm())) {
      for (int j = 0; j < m; ++j) K.row(cols[j]) = G.row(j);
      return K;
    }
  }
  throw std::runtime_error("LQR: the discrete Riccati iteration did not converge");
}

DiscountedLqr solveDiscountedLqr(const DiscreteModel& d, const Eigen::Matrix4d& Q, double r, double gamma) {
  const Eigen::Vector4d B = d.Bd.col(0);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  for (int it = 0; it < 100000; ++it) {
    const Eigen::Matrix4d S = Q + gamma * P;
    const double den = r + B.dot(S * B);
    const Eigen::Vector4d sb = S * B;
    const Eigen::Matrix4d Pn = d.Ad.transpose() * (S - sb * sb.transpose() / den) * d.Ad;
    const double change = (Pn - P).norm();
    P = 0.5 * (Pn + Pn.transpose());
    if (change <= 1e-13 * std::max(1e-300, P.norm())) {
      DiscountedLqr out;
      out.S = Q + gamma * P;
      out.K.row(0) = (B.transpose() * out.S * d.Ad) / (r + B.dot(out.S * B));
      return out;
    }
  }
  throw std::runtime_error("discounted LQR: the Riccati iteration did not converge (gamma too close to 1 "
                           "for an unstable model?)");
}

LinearModel designLinearization(const BipedModel& model, double design_mass,
                                PlantKind plant_kind) {
  BipedModel m = model;
  m.trunk.mass = design_mass;
  m.phase.schedule = ScheduleKind::kConstant;
  m.ankle.coulomb = 0.0;
  m.knee.coulomb = 0.0;
  auto plant = makePlant(plant_kind, m);
  plant->reset(0.0, State4::Zero());
  return linearize(*plant);
}

LqrController LqrController::design(const BipedModel& model, double design_mass, double dt,
                                    const LqrWeights& w, PlantKind plant_kind) {
  const DiscreteModel d = discretizeZoh(designLinearization(model, design_mass, plant_kind), dt);
  const bool actuated[2] = {model.ankle.torque_limit > 0, model.knee.torque_limit > 0};
  return LqrController(solveDlqr(d, w, actuated));
}

}  // namespace biped
