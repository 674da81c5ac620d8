// The steady-state Kalman filter in front of a controller (learn/estimator.h).
#include "biped/learn/estimator.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "biped/control/lqr.h"
#include "biped/model/mass_schedule.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/linearize.h"

namespace biped::learn {

const char* estimatorKindName(EstimatorKind kind) { return kind == EstimatorKind::kKalman ? "kalman" : "none"; }

StateEstimator::StateEstimator(const BipedModel& model, double dt, const EstimatorSpec& spec)
    : model_(model), dt_(dt), spec_(spec) {}

void StateEstimator::reset() {
  first_ = true;
  openings_ = 0;
  x_.setZero();
  u_.setZero();
}

namespace {

// The steady-state Kalman gain of x⁺ = A x + w (cov W), y = x + v (cov R), and the
// prior covariance P⁻ it converges with (the filter Riccati iteration, Joseph form so P
// stays symmetric positive definite whatever the rounding; geometric convergence, a few
// hundred iterations to 1e-10).
Eigen::Matrix4d steadyGain(const Eigen::Matrix4d& A, const Eigen::Matrix4d& W, const Eigen::Matrix4d& R,
                           Eigen::Matrix4d* prior) {
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d P = W, Pm = W, gain = I;
  double change = 0.0;
  for (int iterations = 0; iterations < 20000; ++iterations) {
    Pm = A * P * A.transpose() + W;
    const Eigen::Matrix4d L = Pm * (Pm + R).inverse();
    P = (I - L) * Pm * (I - L).transpose() + L * R * L.transpose();
    P = 0.5 * (P + P.transpose());
    change = (L - gain).norm();
    gain = L;
    if (change <= 1e-9 * std::max(1.0, L.norm())) break;
  }
  // With large process noise the gain's rounding floor is about 1e-6 of its norm (P⁻ ≫ R
  // on the angles); that is converged for a filter.
  if (!(change <= 1e-4 * std::max(1.0, gain.norm())))
    throw std::runtime_error("state estimator: the filter Riccati iteration did not converge (change " +
                             std::to_string(change) + ", gain norm " + std::to_string(gain.norm()) + ")");
  if (prior) *prior = Pm;
  return gain;
}

// pushResponse() for a plant whose linearization at upright `lin` the caller already has.
Eigen::Vector4d pushResponse(Plant& plant, LinearModel lin, double dt) {
  const double eps = 1e-3;  // N; the force enters linearly
  plant.setBodyForce(eps);
  const State4 up = plant.derivative(State4::Zero(), Torque2::Zero());
  plant.setBodyForce(-eps);
  const State4 down = plant.derivative(State4::Zero(), Torque2::Zero());
  plant.setBodyForce(0.0);
  lin.B.col(0) = (up - down) / (2 * eps);
  lin.B.col(1).setZero();
  return discretizeZoh(lin, dt).Bd.col(0);
}

}  // namespace

Eigen::Vector4d pushResponse(Plant& plant, double dt) { return pushResponse(plant, linearize(plant), dt); }

const StateEstimator::Gains& StateEstimator::gains(double mass) {
  const long key = std::lround(mass * 100.0);
  if (memo_.gains && key == memo_.key) return *memo_.gains;  // the last call's mass (the common case)
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    memo_.key = key;
    memo_.gains = &it->second;  // std::map nodes do not move
    return it->second;
  }
  // LQR's design model: the smoothed friction is no damping to count on.
  const LinearModel lin = designLinearization(model_, key / 100.0);
  const DiscreteModel d = discretizeZoh(lin, dt_);
  Gains g;
  g.Ad = d.Ad;
  g.Bd = d.Bd;
  const Eigen::Vector4d b = d.Bd.col(0);
  // The state increment per step of a unit horizontal force on the trunk, held over the
  // step (from the plant itself: the knee may be passive, so B has no knee column); only
  // a filter with σ_push uses it.
  Eigen::Vector4d push = Eigen::Vector4d::Zero();
  if (spec_.sigma_push > 0) {
    BipedModel m = model_;
    m.trunk.mass = key / 100.0;
    m.phase.schedule = ScheduleKind::kConstant;
    AnalyticPlant p(m);
    p.reset(0.0, State4::Zero());
    push = pushResponse(p, lin, dt_);
  }
  const Eigen::Matrix4d W = b * b.transpose() * (spec_.sigma_torque * spec_.sigma_torque) +
                            Eigen::Matrix4d::Identity() * 1e-12;
  const Eigen::Matrix4d Wp = W + push * push.transpose() * (spec_.sigma_push * spec_.sigma_push);
  const double st = spec_.sigma_theta * spec_.sigma_theta, so = spec_.sigma_omega * spec_.sigma_omega;
  const Eigen::Matrix4d R = Eigen::Vector4d(st, st, so, so).asDiagonal();
  Eigen::Matrix4d Pm;
  const bool gated = spec_.gate > 0 && spec_.sigma_push > 0;
  g.L = steadyGain(d.Ad, gated ? W : Wp, R, &Pm);
  g.L_push = gated ? steadyGain(d.Ad, Wp, R, nullptr) : g.L;
  g.S_theta_inv = (Pm.topLeftCorner<2, 2>() + R.topLeftCorner<2, 2>()).inverse();
  return cache_.emplace(key, g).first->second;
}

void StateEstimator::prepare(double lo, double hi) {
  for (long k = std::lround(lo * 100.0); k <= std::lround(hi * 100.0); ++k) gains(k / 100.0);
}

State4 StateEstimator::update(const State4& y, double told_mass) {
  if (first_) {
    // No history yet: take the measurement.
    first_ = false;
    x_ = y;
    last_mass_ = told_mass;
    return x_;
  }
  const Gains& g = gains(last_mass_);
  const State4 pred = g.Ad * x_ + g.Bd * u_;
  const Gains& h = gains(told_mass);
  const State4 nu = y - pred;
  bool open = false;
  if (spec_.gate > 0 && spec_.sigma_push > 0) {
    const Eigen::Vector2d a = nu.head<2>();
    open = a.dot(h.S_theta_inv * a) > spec_.gate;
    openings_ += open;
  }
  x_ = pred + (open ? h.L_push : h.L) * nu;
  last_mass_ = told_mass;
  return x_;
}

EstimatingController::EstimatingController(std::unique_ptr<Controller> inner, const BipedModel& model,
                                           double dt, const EstimatorSpec& spec)
    : inner_(std::move(inner)), model_(model), dt_(dt), spec_(spec), est_(model, dt, spec) {}

Torque2 EstimatingController::act(const Observation& obs) {
  Observation o = obs;
  o.x = est_.update(obs.x, obs.trunk_mass);
  Torque2 u = inner_->act(o);
  const double l1 = model_.ankle.torque_limit, l2 = model_.knee.torque_limit;
  u = Torque2(std::clamp(u[0], -l1, l1), std::clamp(u[1], -l2, l2));
  est_.commanded(u);
  return u;
}

void EstimatingController::reset() {
  est_.reset();
  inner_->reset();
}

std::string EstimatingController::name() const { return inner_->name() + "+" + estimatorKindName(spec_.kind); }

std::unique_ptr<Controller> EstimatingController::clone() const {
  return std::make_unique<EstimatingController>(inner_->clone(), model_, dt_, spec_);
}

}  // namespace biped::learn
