#pragma once
// Between a controller's command and the torque on the joints: a pure delay per joint
// (the torque acting at t is the command held at t − delay; fractions of a control
// step are honoured exactly, by cutting the step where a delayed command switches)
// followed by an optional first-order lag (time constant τ, the motor's torque
// response). One mechanism for the model's own `ankle.delay`/`knee.delay`
// (ActuatedPlant, which makePlant wraps around a plant when a delay is set), the
// scenario runner's actuation disturbances and training under randomized actuation.
#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "biped/plant/plant.h"

namespace biped {

struct ActuationParams {
  std::array<double, 2> delay{0.0, 0.0};  // s per joint (ankle, knee), >= 0
  double lag = 0.0;                       // s, first-order lag time constant; 0: none
  bool any() const { return delay[0] > 0 || delay[1] > 0 || lag > 0; }
  // Throws InputError naming `where` on a negative or non-finite value.
  void validate(const std::string& where) const;
};

class Actuator {
 public:
  explicit Actuator(const ActuationParams& p = {});
  const ActuationParams& params() const { return p_; }
  // New delays and lag, every command forgotten; the buffers are kept (no allocation).
  void setParams(const ActuationParams& p);

  // Forgets every command (zero torque acts until the first one takes effect).
  void reset();
  // Forgets every command but `held`, as if it had been commanded long ago and acted
  // since (the lag settled at it): a step taken from a closed loop already running.
  void reset(const Torque2& held);
  // A command issued at time t_s, held until the next command.
  void command(double t_s, const Torque2& u);

  // Advances `plant` from its time t to t + dt under the delayed and lagged commands.
  // The span is also cut at `cuts` (absolute times inside it). Before each piece
  // [a, b), `extra(a, b)` (if set) returns a torque added after the delay and lag
  // (torque pulses, torque noise) and may change the plant's body force. Returns the
  // mean torque the plant applied over dt (after its limits).
  using Extra = std::function<Torque2(double a_s, double b_s)>;
  Torque2 advance(Plant& plant, double dt_s, const std::vector<double>& cuts = {},
                  const Extra& extra = nullptr);

  // The delayed command of each joint acting at time t_s (before the lag).
  Torque2 delayedAt(double t_s) const;

 private:
  struct Issued {
    double t;
    Torque2 u;
  };
  ActuationParams p_;
  std::vector<Issued> history_;  // oldest first; short (a few steps), pruned each step
  Torque2 lag_state_ = Torque2::Zero();
  std::vector<double> points_;  // scratch, so a step does not allocate
};

// A plant seen through an actuator: step(u, dt) issues u at the plant's time and
// advances through the delay and lag. Everything else is the inner plant's.
class ActuatedPlant final : public Plant {
 public:
  ActuatedPlant(std::unique_ptr<Plant> inner, const ActuationParams& p);

  void reset(double t_s, const State4& x) override;
  Torque2 step(const Torque2& tau, double dt_s) override;
  double time() const override { return inner_->time(); }
  State4 state() const override { return inner_->state(); }
  double trunkMass() const override { return inner_->trunkMass(); }
  double energy() const override { return inner_->energy(); }
  State4 derivative(const State4& x, const Torque2& tau) const override {
    return inner_->derivative(x, tau);
  }
  const BipedModel& model() const override { return inner_->model(); }
  std::string name() const override { return inner_->name(); }
  void setBodyForce(double fx_N) override { inner_->setBodyForce(fx_N); }
  void setSchedule(const MassSchedule& s) override;

  Plant& inner() { return *inner_; }
  const Actuator& actuator() const { return act_; }

 private:
  std::unique_ptr<Plant> inner_;
  Actuator act_;
};

// The model's own actuation: its joints' delays (no lag).
ActuationParams modelActuation(const BipedModel& m);

}  // namespace biped
