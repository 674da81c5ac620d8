#include "biped/plant/actuator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "biped/io/csv.h"
#include "biped/core/error.h"

namespace biped {

namespace {
// Two instants closer than this are one (time stamps are sums of rounded steps).
constexpr double kSameInstant = 1e-9;
}  // namespace

void ActuationParams::validate(const std::string& where) const {
  const char* names[2] = {"ankle.delay", "knee.delay"};
  for (int j = 0; j < 2; ++j)
    if (!(delay[j] >= 0) || !std::isfinite(delay[j]))
      throw InputError(where + ": " + names[j] + " " + io::formatDouble(delay[j]) +
                       " s: a plant simulates delays >= 0 only (a negative one means the log's "
                       "torque lags the motion)");
  if (!(lag >= 0) || !std::isfinite(lag))
    throw InputError(where + ": lag " + io::formatDouble(lag) + " s: expected >= 0");
}

Actuator::Actuator(const ActuationParams& p) : p_(p) {
  p_.validate("actuator");
  history_.reserve(8);
  points_.reserve(16);
}

void Actuator::setParams(const ActuationParams& p) {
  p.validate("actuator");
  p_ = p;
  reset();
}

void Actuator::reset() {
  history_.clear();
  lag_state_.setZero();
}

void Actuator::reset(const Torque2& held) {
  history_.clear();
  history_.push_back({-1e9, held});
  lag_state_ = held;
}

void Actuator::command(double t_s, const Torque2& u) {
  // A command issued at the instant of the previous one replaces it.
  if (!history_.empty() && std::fabs(history_.back().t - t_s) < kSameInstant) {
    history_.back().u = u;
    return;
  }
  history_.push_back({t_s, u});
}

Torque2 Actuator::delayedAt(double t_s) const {
  Torque2 out = Torque2::Zero();
  for (int j = 0; j < 2; ++j) {
    const double due = t_s - p_.delay[j] + kSameInstant;
    for (auto it = history_.rbegin(); it != history_.rend(); ++it)
      if (it->t <= due) {
        out[j] = it->u[j];
        break;
      }
  }
  return out;
}

Torque2 Actuator::advance(Plant& plant, double dt_s, const std::vector<double>& cuts,
                          const Extra& extra) {
  const double t0 = plant.time(), t1 = t0 + dt_s;
  // The instants inside (t0, t1) where something changes: a delayed command takes
  // effect, or the caller cuts (pushes).
  points_.clear();
  for (const auto& h : history_)
    for (int j = 0; j < 2; ++j) {
      const double at = h.t + p_.delay[j];
      if (at > t0 && at < t1) points_.push_back(at);
    }
  for (double c : cuts)
    if (c > t0 && c < t1) points_.push_back(c);
  std::sort(points_.begin(), points_.end());
  // Pieces by their offsets into the step, so an uncut step is exactly dt long.
  Torque2 impulse = Torque2::Zero(), last = Torque2::Zero();
  double a = 0.0;
  int pieces = 0;
  auto piece = [&](double b) {
    ++pieces;
    const double span = b - a;
    const Torque2 v = delayedAt(t0 + a);
    const Torque2 add = extra ? extra(t0 + a, t0 + b) : Torque2::Zero();
    if (!(p_.lag > 0)) {
      last = plant.step(v + add, span);
      impulse += last * span;
    } else {
      // Exact mean of the lag's output over each sub-piece under a held input; a few
      // sub-pieces per time constant keep the output's shape.
      const int n = std::clamp(static_cast<int>(std::ceil(span / p_.lag - 1e-9)), 1, 8);
      const double h = span / n;
      const double e = std::exp(-h / p_.lag);
      for (int q = 0; q < n; ++q) {
        const Torque2 mean = v + (lag_state_ - v) * (p_.lag / h) * (1.0 - e);
        lag_state_ = v + (lag_state_ - v) * e;
        impulse += plant.step(mean + add, h) * h;
      }
    }
    a = b;
  };
  for (double p : points_)
    if (p - (t0 + a) >= kSameInstant && t1 - p >= kSameInstant) piece(p - t0);
  piece(dt_s);
  // Keep only the commands that can still act: the newest one due before t1 for each
  // joint, and everything after it.
  const double max_delay = std::max(p_.delay[0], p_.delay[1]);
  size_t drop = 0;
  while (drop + 1 < history_.size() && history_[drop + 1].t <= t1 - max_delay - kSameInstant) ++drop;
  if (drop) history_.erase(history_.begin(), history_.begin() + static_cast<long>(drop));
  // One uncut piece without lag held one torque: that torque, exactly.
  return pieces == 1 && !(p_.lag > 0) ? last : Torque2(impulse / dt_s);
}

ActuatedPlant::ActuatedPlant(std::unique_ptr<Plant> inner, const ActuationParams& p)
    : inner_(std::move(inner)), act_(p) {
  schedule_ = inner_->schedule();
}

void ActuatedPlant::reset(double t_s, const State4& x) {
  act_.reset();
  inner_->reset(t_s, x);
}

Torque2 ActuatedPlant::step(const Torque2& tau, double dt_s) {
  act_.command(inner_->time(), inner_->clampTorque(tau));
  return act_.advance(*inner_, dt_s);
}

void ActuatedPlant::setSchedule(const MassSchedule& s) {
  schedule_ = s;
  inner_->setSchedule(s);
}

ActuationParams modelActuation(const BipedModel& m) {
  ActuationParams p;
  p.delay = {m.ankle.delay, m.knee.delay};
  return p;
}

}  // namespace biped
