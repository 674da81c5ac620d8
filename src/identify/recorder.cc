#include "biped/identify/recorder.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "biped/control/lqr.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"

namespace biped::identify {

Excitation::Excitation(const ExcitationOptions& o, double duration, int channel)
    : o_(o), duration_(std::max(duration, 1e-9)), channel_(channel) {
  if (o.kind != "multisine" && o.kind != "chirp" && o.kind != "none")
    throw InputError("--excitation '" + o.kind + "': expected multisine, chirp or none");
  if (!(o.f_min > 0) || !(o.f_max > o.f_min))
    throw InputError("excitation band: need 0 < f_min < f_max, got " + io::formatDouble(o.f_min) +
                     ", " + io::formatDouble(o.f_max) + " Hz");
  if (!(o.amplitude >= 0)) throw InputError("--amplitude must be >= 0 N m");
  if (o.kind == "multisine") {
    const int n = std::max(1, o.components);
    // Evenly spaced lines with Schroeder phases (low crest factor); a second channel
    // takes the lines halfway between, so the two inputs are uncorrelated.
    const double df = n > 1 ? (o.f_max - o.f_min) / (n - 1) : 0.0;
    for (int k = 0; k < n; ++k) {
      freq_.push_back(o.f_min + df * (k + 0.5 * channel_));
      phase_.push_back(-M_PI * k * (k + 1) / n);
    }
  }
  // Scale to the requested peak over the duration (sampled at 1 ms).
  double peak = 0.0;
  for (double t = 0; t <= duration_; t += 1e-3) peak = std::max(peak, std::fabs(raw(t)));
  gain_ = peak > 0 ? o.amplitude / peak : 0.0;
}

double Excitation::raw(double t) const {
  if (o_.kind == "multisine") {
    double s = 0.0;
    for (size_t k = 0; k < freq_.size(); ++k) s += std::sin(2 * M_PI * freq_[k] * t + phase_[k]);
    return s;
  }
  if (o_.kind == "chirp") {
    // Linear sweep f_min → f_max over the duration (the second channel sweeps down).
    const double f0 = channel_ == 0 ? o_.f_min : o_.f_max;
    const double f1 = channel_ == 0 ? o_.f_max : o_.f_min;
    return std::sin(2 * M_PI * (f0 * t + 0.5 * (f1 - f0) * t * t / duration_));
  }
  return 0.0;
}

double Excitation::at(double t) const { return gain_ * raw(t); }

RecordResult record(const BipedModel& model, const RecordOptions& o) {
  if (!(o.duration_s > 0)) throw InputError("--duration must be > 0 s");
  if (!(o.rate_hz > 0)) throw InputError("--rate must be > 0 Hz");
  if (!(o.noise >= 0)) throw InputError("--noise must be >= 0 rad");
  if (!(o.outlier_fraction >= 0 && o.outlier_fraction < 0.5))
    throw InputError("--outliers must be in [0, 0.5)");
  if (!(o.lqr_mass > 0)) throw InputError("record: the LQR design mass must be > 0 kg");
  const double dt = 1.0 / o.rate_hz;
  const long steps = std::lround(o.duration_s * o.rate_hz);
  RecordResult out;
  out.velocity_noise = o.velocity_noise >= 0 ? o.velocity_noise : 10.0 * o.noise;

  auto plant = makePlant(o.plant, model, o.plant_options);
  LqrController lqr = LqrController::design(model, o.lqr_mass, dt);
  const bool actuated[2] = {model.ankle.torque_limit > 0, model.knee.torque_limit > 0};
  const Excitation ex[2] = {Excitation(o.excitation, o.duration_s, 0),
                            Excitation(o.excitation, o.duration_s, actuated[0] ? 1 : 0)};

  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  plant->reset(0.0, o.initial);
  size_t saturated = 0;
  for (long k = 0; k <= steps; ++k) {
    Sample truth;
    truth.t = plant->time();
    truth.x = plant->state();
    truth.trunk_mass = plant->schedule().massAt(truth.t, truth.x[0], truth.x[1]);
    for (int j = 0; j < 2; ++j) {
      out.max_theta[j] = std::max(out.max_theta[j], std::fabs(truth.x[j]));
      if (std::fabs(truth.x[j]) > o.fall_angle)
        throw SimulationError("the robot fell at t = " + io::formatDouble(truth.t) + " s (|theta" +
                              std::to_string(j + 1) + "| = " + io::formatDouble(std::fabs(truth.x[j])) +
                              " rad > " + io::formatDouble(o.fall_angle) +
                              " rad): lower --amplitude or narrow the band");
    }
    Sample meas = truth;
    for (int j = 0; j < 2; ++j) meas.x[j] += o.noise * unit(rng);
    for (int j = 2; j < 4; ++j) meas.x[j] += out.velocity_noise * unit(rng);
    Torque2 cmd = lqr.act({meas.t, meas.x, meas.trunk_mass});
    for (int j = 0; j < 2; ++j)
      if (actuated[j]) cmd[j] += ex[j].at(meas.t);
    const Torque2 applied = plant->step(cmd, dt);
    truth.tau = meas.tau = applied;
    for (int j = 0; j < 2; ++j) {
      out.max_tau[j] = std::max(out.max_tau[j], std::fabs(applied[j]));
      const double lim = j == 0 ? model.ankle.torque_limit : model.knee.torque_limit;
      if (actuated[j] && std::fabs(applied[j]) >= lim - 1e-12) ++saturated;
    }
    out.truth.samples.push_back(truth);
    out.measured.samples.push_back(meas);
  }
  out.saturated = static_cast<double>(saturated) / out.measured.samples.size();

  // Logging glitches on a fixed number of rows (the controller saw the clean values).
  const size_t n = out.measured.samples.size();
  const size_t count = static_cast<size_t>(std::lround(o.outlier_fraction * n));
  if (count > 0) {
    std::vector<size_t> rows(n);
    std::iota(rows.begin(), rows.end(), 0);
    for (size_t i = 0; i < count; ++i) {
      std::uniform_int_distribution<size_t> pick(i, n - 1);
      std::swap(rows[i], rows[pick(rng)]);
    }
    const double rate_scale = o.noise > 0 ? out.velocity_noise / o.noise : 10.0;
    for (size_t i = 0; i < count; ++i) {
      State4& x = out.measured.samples[rows[i]].x;
      for (int j = 0; j < 2; ++j) x[j] += o.outlier_size * unit(rng);
      for (int j = 2; j < 4; ++j) x[j] += rate_scale * o.outlier_size * unit(rng);
    }
    out.outliers = count;
  }
  return out;
}

}  // namespace biped::identify
