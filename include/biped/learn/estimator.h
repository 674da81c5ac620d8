#pragma once
// A model-based state estimator in front of a controller: a steady-state Kalman filter
// on the controller's own model, linearized at upright at the trunk mass the robot is
// told it carries. It predicts the state one control step ahead from the last estimate
// and the last command, and corrects it with the measurement:
//   x̂⁻ = Ad(m) x̂ + Bd(m) u,   x̂ = x̂⁻ + L(m) (y − x̂⁻),
// with L(m) from the filter Riccati equation for process noise σ_τ on the ankle torque
// and sensor noise σ_θ, σ_ω. With clean angles and noisy rates it recovers the rates
// from the angles' motion. The same estimator serves the Q-table and LQR, so tables
// can show where a gain comes from.
// A push on the trunk enters along another direction than the ankle torque (at upright
// mostly ω2, pushResponse() below), which the σ_τ filter does not expect: it took the
// push for sensor noise and followed it two control steps late, enough to fall. σ_push adds process noise along that direction; with
// a gate > 0 it is used only in the steps whose angle innovation is beyond the gate
// (normalized innovation squared ν_θᵀ S_θ⁻¹ ν_θ of the σ_τ filter, χ²(2) when the model
// holds), so the filter follows a push at once and still filters sensor noise otherwise.
#include <map>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "biped/control/controller.h"
#include "biped/model/biped_model.h"
#include "biped/plant/plant.h"

namespace biped::learn {

// No estimator (the controller sees the measurement), or the gated push-aware Kalman filter.
enum class EstimatorKind { kNone, kKalman };
const char* estimatorKindName(EstimatorKind kind);  // "none" | "kalman", as files and flags write it

struct EstimatorSpec {
  EstimatorKind kind = EstimatorKind::kNone;
  double sigma_theta = 0.002;  // rad, assumed sensor noise on θ1, θ2
  double sigma_omega = 0.05;   // rad/s, on ω1, ω2
  double sigma_torque = 0.5;   // N m, assumed process noise, as an ankle torque per step
  double sigma_push = 0.0;     // N, assumed process noise as a horizontal force on the trunk
  double gate = 0.0;           // 0: σ_push always; > 0: σ_push only when the angle NIS exceeds it
  bool active() const { return kind != EstimatorKind::kNone; }
};

class StateEstimator {
 public:
  StateEstimator(const BipedModel& model, double dt, const EstimatorSpec& spec);
  void reset();
  // The estimate after measuring y while carrying told_mass kg.
  State4 update(const State4& y, double told_mass);
  // Computes the gains of every told mass in [lo, hi] kg (they are cached per 1/100 kg),
  // so episodes drawing their mass from that range do not allocate.
  void prepare(double lo_kg, double hi_kg);
  // The command just sent (after the joint limits): the next prediction uses it.
  void commanded(const Torque2& u) { u_ = u; }
  // Steps since reset() in which the gate opened (the push gain was used).
  long gateOpenings() const { return openings_; }
  // The steady-state gain used at told mass m (push: the gated push gain).
  Eigen::Matrix4d gain(double mass, bool push = false) {
    return push ? gains(mass).L_push : gains(mass).L;
  }

 private:
  struct Gains {
    Eigen::Matrix4d Ad, L, L_push;    // L_push: the gain with σ_push (gated filter only)
    Eigen::Matrix<double, 4, 2> Bd;
    Eigen::Matrix2d S_theta_inv;      // inverse innovation covariance of the angles (L's filter)
  };
  const Gains& gains(double mass);

  BipedModel model_;
  double dt_;
  EstimatorSpec spec_;
  std::map<long, Gains> cache_;  // by mass in 1/100 kg (deterministic, per instance)
  // The key of the last look-up and its entry in cache_ (a copy starts without: the
  // pointer is into the original's map).
  struct Memo {
    long key = 0;
    const Gains* gains = nullptr;
    Memo() = default;
    Memo(const Memo&) {}
    Memo& operator=(const Memo&) { gains = nullptr; return *this; }
  } memo_;
  State4 x_ = State4::Zero();
  Torque2 u_ = Torque2::Zero();
  double last_mass_ = 0.0;
  bool first_ = true;
  long openings_ = 0;
};

// The state increment over one control step dt of a unit horizontal force (1 N) on the
// trunk, held over the step, for the plant linearized at upright (its current mass).
Eigen::Vector4d pushResponse(Plant& plant, double dt);

// A controller seen through an estimator: act() estimates, then asks `inner`.
class EstimatingController final : public Controller {
 public:
  EstimatingController(std::unique_ptr<Controller> inner, const BipedModel& model, double dt,
                       const EstimatorSpec& spec);
  Torque2 act(const Observation& obs) override;
  void reset() override;
  std::string name() const override;
  std::unique_ptr<Controller> clone() const override;

 private:
  std::unique_ptr<Controller> inner_;
  BipedModel model_;
  double dt_;
  EstimatorSpec spec_;
  StateEstimator est_;
};

}  // namespace biped::learn
