#pragma once
// Synthetic recorded logs for trying out identification (`biped record`): the model
// balanced by the LQR, plus an excitation torque on the actuated joints, and sensor noise
// on the measured columns. The LQR acts on the noisy measurements, as a real controller
// would, so the log is a closed-loop one: the torque is correlated with the measurement
// noise.
//
// Two clocks. The controller computes a command at its own instants (every 1/rate s,
// or at the logger's rows with `control_at_rows`) and holds it until its next instant.
// The logger writes a row at its own instants (by default the controller's; with
// `log_rate_hz` / `log_jitter_s` a clock of its own with uneven steps), and a row's
// torque column is what the logger sees: the command in force at the row's instant.
// The joints act on the command `delay` s late (the model's ankle.delay / knee.delay),
// while the log holds the command. Angles can be quantized like an encoder's counts.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/control/trajectory.h"
#include "biped/model/biped_model.h"
#include "biped/plant/plant.h"

namespace biped::identify {

// An excitation torque signal, N m, as a function of time.
enum class ExcitationKind { kMultisine, kChirp, kNone };
const char* excitationName(ExcitationKind k);  // "multisine", "chirp", "none"

struct ExcitationOptions {
  // Defaults by measurement on models/paper_biped.yaml (docs/identify.md): a 2 N m chirp
  // over 0.2-2 Hz keeps |theta1| < 0.16 rad and gave the smallest standard errors of
  // the balanced settings tried; 4 N m multisines made the robot fall.
  ExcitationKind kind = ExcitationKind::kChirp;
  double amplitude = 2.0;          // N m, peak of the signal
  double f_min = 0.2, f_max = 2.0; // Hz, band of the multisine / sweep of the chirp
  int components = 16;             // multisine: sines evenly spaced over the band
};

class Excitation {
 public:
  // `duration` sets the chirp's sweep time and the multisine's peak normalization;
  // `channel` (0, 1) gives a second, different signal for a second actuated joint.
  Excitation(const ExcitationOptions& o, double duration_s, int channel = 0);
  double at(double t_s) const;

 private:
  ExcitationOptions o_;
  double duration_ = 1.0, gain_ = 1.0;
  int channel_ = 0;
  std::vector<double> freq_, phase_;
  double raw(double t) const;
};

struct RecordOptions {
  double duration_s = 30.0;
  double rate_hz = 200.0;          // controller rate (and the logger's unless log_rate_hz > 0)
  double log_rate_hz = 0.0;        // logger rate; 0: a row at every controller instant
  double log_jitter_s = 0.0;       // each logger step is 1/log_rate ± U(−j, j) s
  bool control_at_rows = false;    // the controller runs at the logger's (uneven) rows
  ExcitationOptions excitation;
  double noise = 0.002;            // rad, σ of the angle sensors
  double velocity_noise = -1.0;    // rad/s, σ of the rate sensors; < 0: 10/s × noise
  double quantization = 0.0;       // rad, encoder resolution of the angles (0: none)
  double outlier_fraction = 0.0;   // share of rows with a logging glitch
  double outlier_size = 0.05;      // rad, σ of a glitch on the angles (rates scaled alike)
  uint64_t seed = 1;
  State4 initial = State4::Zero();
  PlantKind plant = PlantKind::kSimbody;
  PlantOptions plant_options;
  double lqr_mass = 0.0;           // kg the LQR is designed at (required > 0)
  double fall_angle = 0.5;         // rad: |θ1| or |θ2| beyond this counts as a fall

  // Throws InputError naming the field at fault (RecordOptions::duration_s, ...).
  void validate() const;
};

struct RecordResult {
  Trajectory measured;  // what the log holds (noisy angles/rates, the held commands)
  Trajectory truth;     // the plant's state at the same rows
  double max_theta[2] = {0, 0};
  double max_tau[2] = {0, 0};
  double saturated = 0.0;  // share of rows whose torque hit the limit on any joint
  size_t outliers = 0;
  size_t commands = 0;     // controller instants
  double velocity_noise = 0.0;
};

// Throws SimulationError if the robot falls (|θ| > fall_angle): lower the amplitude.
RecordResult record(const BipedModel& model, const RecordOptions& options);

}  // namespace biped::identify
