// Closed-loop spectral radius of a state feedback behind delay and lag
// (control/actuation_margin.h).
#include "biped/control/actuation_margin.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace biped {

namespace {

// Exact map of (x, a) over h under a held input v: x' = Φ (x, a) + Γ v, where a is the
// lag's output (absent without lag: then (x, a) is x with a unused and zero).
struct Piece {
  Eigen::Matrix<double, 6, 6> Phi;
  Eigen::Matrix<double, 6, 2> Gamma;
};

Piece piece(const LinearModel& lin, double lag, double h) {
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
  M.block<4, 4>(0, 0) = lin.A;
  if (lag > 0) {
    M.block<4, 2>(0, 4) = lin.B;  // the joints feel the lag's output
    M.block<2, 2>(4, 4) = -Eigen::Matrix2d::Identity() / lag;
    M.block<2, 2>(4, 6) = Eigen::Matrix2d::Identity() / lag;
  } else {
    M.block<4, 2>(0, 6) = lin.B;  // directly the delayed command
  }
  const Eigen::Matrix<double, 8, 8> E = (M * h).exp();
  return {E.block<6, 6>(0, 0), E.block<6, 2>(0, 6)};
}

}  // namespace

double closedLoopRadius(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt,
                        const ActuationParams& act) {
  act.validate("closedLoopRadius");
  // The delay in whole steps q and the remainder r: over step k the command issued q+1
  // steps before acts for r, then the one issued q steps before.
  const double d = act.delay[0];
  int q = static_cast<int>(std::floor(d / dt + 1e-9));
  double r = d - q * dt;
  if (r < 1e-12) r = 0.0;
  // z = (x, a, u_{k-1}, ..., u_{k-q-1}): 6 + 2 (q + 1).
  const int nm = q + 1, n = 6 + 2 * nm;
  // The command issued now, as a row block on z.
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(2, n);
  U.block<2, 4>(0, 0) = -K;
  auto memory = [&](int j) {  // u_{k-j} as a row block on z (j = 0: issued now)
    if (j == 0) return U;
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2, n);
    S.block<2, 2>(0, 6 + 2 * (j - 1)) = Eigen::Matrix2d::Identity();
    return S;
  };
  Eigen::MatrixXd Mz = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd xa = Eigen::MatrixXd::Zero(6, n);
  xa.block<6, 6>(0, 0).setIdentity();
  if (r > 0) {
    const Piece p1 = piece(lin, act.lag, r);
    xa = p1.Phi * xa + p1.Gamma * memory(q + 1);
  }
  const Piece p2 = piece(lin, act.lag, dt - r);
  xa = p2.Phi * xa + p2.Gamma * memory(q);
  Mz.topRows(6) = xa;
  if (!(act.lag > 0)) Mz.block(4, 0, 2, n).setZero();  // no lag state
  // Shift the commands: u_{k} becomes u_{k-1} of the next step, and so on.
  for (int j = 1; j <= nm; ++j) Mz.block(6 + 2 * (j - 1), 0, 2, n) = memory(j - 1);
  Eigen::EigenSolver<Eigen::MatrixXd> es(Mz, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

namespace {

// The smallest value in (0, max] at which `stable` turns false: a scan in 0.5 ms steps,
// then bisection to 1e-7 s. 0 when unstable at 0; `max` when still stable there.
template <class Stable>
double firstUnstable(const Stable& stable, double max) {
  if (!stable(0.0)) return 0.0;
  double lo = 0.0, hi = -1.0;
  for (double v = 5e-4; v <= max + 1e-12; v += 5e-4) {
    if (!stable(v)) {
      hi = v;
      break;
    }
    lo = v;
  }
  if (hi < 0) return max;
  while (hi - lo > 1e-7) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

double lagMargin(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt, double delay,
                 double max_lag) {
  return firstUnstable(
      [&](double lag) {
        ActuationParams a;
        a.delay[0] = delay;
        a.lag = lag;
        return closedLoopRadius(lin, K, dt, a) < 1.0;
      },
      max_lag);
}

double delayMargin(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt,
                   double max_delay) {
  return firstUnstable(
      [&](double delay) {
        ActuationParams a;
        a.delay[0] = delay;
        return closedLoopRadius(lin, K, dt, a) < 1.0;
      },
      max_delay);
}

}  // namespace biped
