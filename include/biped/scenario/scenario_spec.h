#pragma once
// A scenario file (docs/formats.md, "Scenario files"): what happens to the stance leg during
// one run — the support-phase sequence (trunk mass over time or posture), pushes on
// the body and torque pulses, sensor noise, actuation delay and lag, model mismatch
// between the plant and the model the controller was designed on — and how `--runs N`
// randomizes it. Plain data, read once (schema-checked through io::FieldReader) and
// never changed by the runner.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "biped/control/metrics.h"
#include "biped/model/biped_model.h"
#include "biped/model/mass_schedule.h"

namespace biped::scenario {

// The phase sequence: which trunk mass the stance leg carries when.
struct PhaseSpec {
  // "model": the model file's own phase section; "constant": one mass throughout;
  // "time": transitions at given times; "state": lever-rule weight transfer.
  enum class Kind { kModel, kConstant, kTime, kState };
  Kind kind = Kind::kModel;
  std::optional<double> constant_mass;  // kg; constant: default the single-support mass
  bool start_in_single = false;         // time: support phase at t = 0
  RampProfile profile = RampProfile::kSmoothstep;
  std::vector<PhaseTransition> transitions;  // time
  double step_length = 0.3;                  // m, state

  // The schedule on a plant built from `m` (its double/single-support masses).
  MassSchedule schedule(const BipedModel& m) const;
};

// A push on the body (horizontal force at the trunk's centre of mass) or a torque
// pulse added to the motor command, on [time, time + duration).
struct Push {
  double time = 0.0;      // s
  double duration = 0.1;  // s
  double force = 0.0;     // N, +x (body pushes); impulse = force · duration
  std::array<double, 2> torque{};  // N m (τ1, τ2) added to the motor command
  bool is_torque = false;
  std::string where;      // "file:line" for messages
};

// σ of zero-mean Gaussian noise on each measured channel (what the controller sees).
struct SensorNoise {
  std::array<double, 4> sigma{};  // θ1, θ2 (rad), ω1, ω2 (rad/s)
  bool any() const { return sigma[0] > 0 || sigma[1] > 0 || sigma[2] > 0 || sigma[3] > 0; }
};

// Between the controller's command and the torque on the joint.
struct Actuation {
  double delay = 0.0;         // s (any value; a fraction of a step is honoured exactly)
  long delay_steps = 0;       // whole control steps, added to `delay`
  double lag = 0.0;           // s, first-order lag time constant of the torque (0: none)
  double torque_noise = 0.0;  // N m, σ of Gaussian noise on the applied torque, per step
};

// One plant-only change: the plant's model field `field` is set to `value` or
// multiplied by `scale`. The controller keeps the nominal model.
struct Mismatch {
  std::string field;
  bool is_scale = true;
  double amount = 1.0;
  std::string where;
};

// How `--runs N` varies the runs (uniform, around the nominal values).
struct Randomize {
  std::array<double, 4> initial{0.02, 0.02, 0.1, 0.1};  // ± half-widths on (θ1, θ2, ω1, ω2)
  double push_time = 0.2;                              // ± s on every push's start
};

struct ScenarioSpec {
  std::string source;  // file it was read from
  std::string name;
  std::string description;
  double duration = 5.0;               // s
  std::optional<double> dt;            // control period, s (default: the model's)
  std::array<double, 4> initial{};     // (θ1, θ2, ω1, ω2) at t = 0
  PhaseSpec phase;
  std::vector<Push> pushes;
  SensorNoise sensor_noise;
  Actuation actuation;
  std::vector<Mismatch> mismatch;
  Randomize randomize;
  FailureBounds bounds;  // failure bounds (default: the paper's)

  // Throws InputError naming the scenario file (and the element's line where there
  // is one) on the first value out of range; the reader and the runner call it.
  void validate() const;

  // The plant's model: `nominal` with the mismatch applied, re-validated. Throws
  // InputError naming the scenario file and line of an override that makes it invalid.
  BipedModel plantModel(const BipedModel& nominal) const;
};

// Reads and validates; `overrides` are --set PATH=VALUE strings for the scenario.
ScenarioSpec loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
ScenarioSpec parseScenario(const std::string& text, const std::string& source,
                           const std::vector<std::string>& overrides = {});
// The resolved file (after --set), for provenance next to a run's outputs.
std::string resolvedScenarioYaml(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace biped::scenario
