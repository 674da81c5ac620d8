#pragma once
// The plant one training episode runs on: a plant built from the episode's drawn model
// (learn/randomize.h), driven through the drawn actuation delay and first-order lag
// (plant/actuator.h, the scenario runner's mechanism), with torque noise on the joint,
// an optional push on the body, and sensor noise on what the learner sees. So a policy
// trained here meets the same plant in `biped scenario` and `biped robustness`.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "biped/learn/randomize.h"
#include "biped/learn/rng.h"
#include "biped/model/mass_schedule.h"
#include "biped/plant/actuator.h"
#include "biped/plant/plant.h"

namespace biped::learn {

class TrainingEnv {
 public:
  TrainingEnv(const BipedModel& nominal, std::string plant_kind, PlantOptions options, double dt);

  // Starts an episode at x0 with `draw`. The robot is told it carries `told_mass` kg
  // throughout (the plant carries told_mass × draw.trunk_scale), or, with told_mass
  // <= 0, the mass of its model's phase schedule (the plant: its own model's, with the
  // phase masses scaled by draw.trunk_scale). `noise` seeds the per-step noise.
  void begin(const EpisodeDraw& draw, double told_mass, const State4& x0, const Rng& noise);
  // After begin: the actuator as if `held` had been commanded before t = 0 and had acted
  // since (delay and lag settled), so the first step's command takes effect late.
  void holdBefore(const Torque2& held) { act_.reset(plant_->clampTorque(held)); }
  // The trunk mass the robot is told it carries now, from the measured state y.
  double toldMass(const State4& y) const {
    return told_constant_ > 0 ? told_constant_ : told_schedule_.massAt(plant_->time(), y[0], y[1]);
  }
  // The true state, and its measurement (sensor noise drawn once per call).
  State4 state() const { return plant_->state(); }
  State4 measure();
  double time() const { return plant_->time(); }
  // One control step of `command` (clamped at the joint limits): through delay, lag,
  // torque noise and the push. Returns the mean applied torque over the step. Throws
  // SimulationError like Plant::step.
  Torque2 step(const Torque2& command);
  const Plant& plant() const { return *plant_; }

 private:
  BipedModel nominal_;
  std::string kind_;
  PlantOptions options_;
  double dt_;
  std::unique_ptr<Plant> plant_;
  bool plant_is_nominal_ = false;
  // What the episode's draw sets (no model copy: begin() is allocation-free for the
  // nominal plant).
  std::array<double, 4> sensor_sigma_{};
  double torque_sigma_ = 0.0;
  bool push_ = false;
  double push_start_ = 0.0, push_end_ = 0.0, push_force_ = 0.0;
  double told_constant_ = 0.0;
  MassSchedule told_schedule_;
  ActuationParams params_;
  Actuator act_;
  bool actuated_ = false;
  std::vector<double> cuts_;
  Torque2 step_noise_ = Torque2::Zero();  // this step's torque noise (for the actuator's callback)
  Rng noise_{0};
};

}  // namespace biped::learn
