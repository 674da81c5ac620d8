#pragma once
// The closed loop's one engine, in the model/data split: an EpisodeSpec says what the
// robot is and what happens between it and its controller (immutable while an episode
// runs); an Episode holds where the run is now (plant state, actuator and its delay
// line, the last measurement, the clock, the noise streams). Training, evaluation,
// scenarios, the robustness benchmark, the recorder and `simulate` all drive an
// Episode, so each disturbance is defined here once and means the same everywhere:
//
//   sensor noise   Gaussian, σ per measured coordinate, drawn at every measurement;
//                  then the angles rounded to the encoder's resolution
//   torque noise   Gaussian, σ per control step, added to the torque of each actuated
//                  joint (torque_limit > 0; a passive joint has no motor to be noisy)
//   delay, lag     between the command and the joints (plant/actuator.h), on top of
//                  the model's own joint delays
//   pushes         a horizontal force on the trunk and/or torque pulses on the joints
//                  over [start, end); steps are cut where a push starts or ends
//   trunk mass     the mass the stance leg carries (`carried`) and the mass the
//                  controller is told (`told`, from the measured state)
//   model error    `model` is the robot simulated, whatever the controller assumes
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "biped/control/controller.h"
#include "biped/control/metrics.h"
#include "biped/core/random.h"
#include "biped/model/mass_schedule.h"
#include "biped/plant/actuator.h"
#include "biped/plant/plant.h"

namespace biped {

// A push over [start_s, end_s) (absolute times).
struct PushEvent {
  double start_s = 0.0;
  double end_s = 0.0;
  double force_N = 0.0;                 // horizontal, on the trunk's centre of mass, +x
  Torque2 torque_Nm = Torque2::Zero();  // pulses added to the joints' torques
};

// What acts between the controller and the robot (see the banner for each meaning).
struct Disturbances {
  std::array<double, 4> sensor_sigma{};  // θ1, θ2 (rad), ω1, ω2 (rad/s)
  double quantization_rad = 0.0;         // encoder step on θ1, θ2; 0: none
  double torque_noise_Nm = 0.0;          // σ per control step, on each actuated joint
  ActuationParams actuation;             // command → joint delay and lag
  std::vector<PushEvent> pushes;
  // Throws InputError naming `where` and the field on a negative or non-finite value.
  void validate(const std::string& where) const;
};

// Why an episode ended early.
enum class Failure { kNone, kTheta1, kTheta2, kSimulation };
// "" | "theta1" | "theta2" | "simulation" (scenario tables add the message).
const char* failureName(Failure f);
// The failure bound `x` violates (θ1 first; a non-finite θ1 counts as θ1), or kNone.
Failure boundsFailure(const FailureBounds& b, const State4& x);

struct EpisodeSpec {
  BipedModel model;                 // the robot simulated
  PlantKind plant_kind = PlantKind::kSimbody;  // the backend makePlant builds
  PlantOptions plant_options;
  double dt_s = 0.02;               // control period
  MassSchedule carried;             // trunk mass the stance leg carries
  MassSchedule told;                // trunk mass the controller is told it carries
  FailureBounds bounds;
  Disturbances disturbances;
  // The spec of `model` on `kind`: the model's own phase schedule carried and told, its
  // control period, the paper's bounds, no disturbance.
  static EpisodeSpec of(const BipedModel& model, PlantKind kind = PlantKind::kSimbody,
                        const PlantOptions& options = {});
};

// Where the noise of an episode comes from: one stream for sensor and torque noise in
// the order they are drawn (training), or one stream each (scenarios).
struct NoiseStreams {
  Rng sensor{0};
  Rng torque{0};
  bool shared = false;
  static NoiseStreams one(const Rng& r) { return {r, Rng(0), true}; }
  static NoiseStreams two(const Rng& sensor, const Rng& torque) { return {sensor, torque, false}; }
};

// What one control period did.
struct StepResult {
  Torque2 applied = Torque2::Zero();  // N m, mean torque on the joints over the step
  Failure failure = Failure::kNone;   // bounds violated after the step, or the plant failed
  std::string message;                // the SimulationError's text (kSimulation)
  bool failed() const { return failure != Failure::kNone; }
};

class Episode {
 public:
  explicit Episode(const EpisodeSpec& spec);
  // An episode on a plant the caller owns and has set up (its schedule is the one it
  // carries; spec.model is its model). reset(spec, ...) may not change the robot.
  Episode(Plant& plant, const EpisodeSpec& spec);
  ~Episode();
  Episode(Episode&&) noexcept;
  Episode& operator=(Episode&&) noexcept;

  const EpisodeSpec& spec() const { return spec_; }

  // Starts at x0 at t = 0 with `noise`, and measures (failure(): x0 outside the bounds).
  void reset(const State4& x0, const NoiseStreams& noise = {});
  // The same with another spec (e.g. one drawn per training episode); the plant is
  // rebuilt only when the robot, the plant kind or its options differ, so episodes
  // on one robot do not allocate.
  void reset(const EpisodeSpec& spec, const State4& x0, const NoiseStreams& noise = {});
  // After reset: the actuator as if `held` had been commanded long before t = 0 and had
  // acted since (delay and lag settled), for a step from a loop already running.
  void holdBefore(const Torque2& held);

  // What the controller sees now: the last measurement and the told mass.
  const Observation& observation() const { return obs_; }
  // One control period of `command` (clamped to the joints' limits) through the
  // disturbances; measures again unless it failed. A SimulationError becomes kSimulation.
  StepResult step(const Torque2& command);
  // Holds `command` for `span_s` (any length, no bounds check, no new measurement):
  // loggers and controllers on clocks of their own. Throws SimulationError.
  Torque2 hold(const Torque2& command, double span_s);
  // A new measurement of the current state (sensor noise drawn now).
  const Observation& measure();

  double time() const { return clock_; }  // s, the episode clock: k · dt after k steps
  long steps() const { return k_; }
  Failure failure() const { return failure_; }
  State4 state() const { return plant_->state(); }
  // The mass the stance leg carries at the current true state, kg.
  double carriedMass() const;
  // The mass the controller is told at (the clock's time, state x), kg.
  double toldMassAt(const State4& x) const { return spec_.told.massAt(clock_, x[0], x[1]); }
  Torque2 clampTorque(const Torque2& u) const { return plant_->clampTorque(u); }
  const Plant& plant() const { return *plant_; }
  Plant& updPlant() { return *plant_; }

 private:
  void begin(const State4& x0, const NoiseStreams& noise);
  Rng& torqueRng() { return noise_.shared ? noise_.sensor : noise_.torque; }

  EpisodeSpec spec_;
  std::unique_ptr<Plant> owned_;    // empty when the caller owns the plant
  Plant* plant_ = nullptr;
  Actuator act_;
  bool through_actuator_ = false;   // any delay, lag or push: steps go through act_
  std::array<bool, 2> motor_{};     // joints with a motor (torque noise acts there)
  NoiseStreams noise_;
  Observation obs_;
  double clock_ = 0.0;
  long k_ = 0;
  Failure failure_ = Failure::kNone;
  std::vector<double> cuts_;        // scratch: push edges inside the step
  Torque2 step_noise_ = Torque2::Zero();
};

// Runs `controller` on `episode` from x0 for `duration_s` (or until it fails) and
// records the run: one row per control step (true state, applied torque, carried mass)
// and a last row with the final state (torque 0); a failed step's row ends it. The
// row times are the plant's clock.
struct EpisodeRun {
  Trajectory trajectory;
  Failure failure = Failure::kNone;
  std::string message;
  long steps = 0;  // control steps taken, the failing one included
};
EpisodeRun runEpisode(Episode& episode, Controller& controller, const State4& x0, double duration_s,
                      const NoiseStreams& noise = {});

}  // namespace biped
