#include "biped/identify/recorder.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "biped/control/episode.h"
#include "biped/control/lqr.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/core/random.h"

namespace biped::identify {
namespace {

// Random streams of the recorder (fixed numbers: they fix the bytes of a log).
enum : uint64_t { kSensorStream = 1, kLoggerClock = 2, kGlitches = 3 };

}  // namespace

const char* excitationName(ExcitationKind k) {
  switch (k) {
    case ExcitationKind::kMultisine: return "multisine";
    case ExcitationKind::kNone: return "none";
    case ExcitationKind::kChirp: break;
  }
  return "chirp";
}

Excitation::Excitation(const ExcitationOptions& o, double duration, int channel)
    : o_(o), duration_(std::max(duration, 1e-9)), channel_(channel) {
  if (!(o.f_min > 0) || !(o.f_max > o.f_min))
    throw InputError("ExcitationOptions::f_min, f_max: need 0 < f_min < f_max, got " + io::formatDouble(o.f_min) +
                     ", " + io::formatDouble(o.f_max) + " Hz");
  if (!(o.amplitude >= 0)) throw InputError("ExcitationOptions::amplitude must be >= 0 N m");
  if (o.kind == ExcitationKind::kMultisine) {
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
  if (o_.kind == ExcitationKind::kMultisine) {
    double s = 0.0;
    for (size_t k = 0; k < freq_.size(); ++k) s += std::sin(2 * M_PI * freq_[k] * t + phase_[k]);
    return s;
  }
  if (o_.kind == ExcitationKind::kChirp) {
    // Linear sweep f_min → f_max over the duration (the second channel sweeps down).
    const double f0 = channel_ == 0 ? o_.f_min : o_.f_max;
    const double f1 = channel_ == 0 ? o_.f_max : o_.f_min;
    return std::sin(2 * M_PI * (f0 * t + 0.5 * (f1 - f0) * t * t / duration_));
  }
  return 0.0;
}

double Excitation::at(double t) const { return gain_ * raw(t); }

void RecordOptions::validate() const {
  if (!(duration_s > 0)) throw InputError("RecordOptions::duration_s must be > 0 s");
  if (!(rate_hz > 0)) throw InputError("RecordOptions::rate_hz must be > 0 Hz");
  if (!(log_rate_hz >= 0)) throw InputError("RecordOptions::log_rate_hz must be >= 0 Hz (0: the control rate)");
  const double step = 1.0 / (log_rate_hz > 0 ? log_rate_hz : rate_hz);
  if (!(log_jitter_s >= 0 && log_jitter_s < 0.5 * step))
    throw InputError("RecordOptions::log_jitter_s must be in [0, half the logger step " +
                     io::formatDouble(0.5 * step) + " s)");
  if (!(noise >= 0)) throw InputError("RecordOptions::noise must be >= 0 rad");
  if (!(quantization >= 0)) throw InputError("RecordOptions::quantization must be >= 0 rad");
  if (!(outlier_fraction >= 0 && outlier_fraction < 0.5))
    throw InputError("RecordOptions::outlier_fraction must be in [0, 0.5)");
  if (!(lqr_mass > 0)) throw InputError("RecordOptions::lqr_mass must be > 0 kg");
}

namespace {

// The logger's rows and the controller's instants (s): one grid at the control rate, or
// the logger's own clock (its rate and jitter) beside the controller's.
void schedule(const RecordOptions& o, Rng& clock, std::vector<double>* rows, std::vector<double>* ticks) {
  const double dt = 1.0 / o.rate_hz;
  const double end = o.duration_s + 1e-9;
  const bool own_clock = o.log_rate_hz > 0 || o.log_jitter_s > 0;
  const long steps = std::lround(o.duration_s * o.rate_hz);
  if (!own_clock) {
    for (long k = 0; k <= steps; ++k) rows->push_back(k * dt);
  } else {
    const double step = 1.0 / (o.log_rate_hz > 0 ? o.log_rate_hz : o.rate_hz);
    for (double t = 0.0; t <= end; t += step + o.log_jitter_s * (2.0 * clock.uniform() - 1.0))
      rows->push_back(t);
  }
  if (o.control_at_rows || !own_clock) {
    *ticks = *rows;
  } else {
    for (long k = 0; k <= steps; ++k) ticks->push_back(k * dt);
  }
}

// Tracks the largest angles and throws when one passes the fall angle.
void checkFall(const State4& x, double t, const RecordOptions& o, RecordResult* out) {
  for (int j = 0; j < 2; ++j) {
    out->max_theta[j] = std::max(out->max_theta[j], std::fabs(x[j]));
    if (std::fabs(x[j]) > o.fall_angle)
      throw SimulationError("the robot fell at t = " + io::formatDouble(t) + " s (|theta" +
                            std::to_string(j + 1) + "| = " + io::formatDouble(std::fabs(x[j])) +
                            " rad > " + io::formatDouble(o.fall_angle) +
                            " rad): lower ExcitationOptions::amplitude or narrow the band");
  }
}

// Logging glitches on a fixed number of rows (the controller saw the clean values).
void addGlitches(const RecordOptions& o, Rng& glitch, RecordResult* out) {
  const size_t n = out->measured.samples.size();
  const size_t count = static_cast<size_t>(std::lround(o.outlier_fraction * n));
  if (count == 0) return;
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  for (size_t i = 0; i < count; ++i) std::swap(idx[i], idx[i + glitch.below(static_cast<uint32_t>(n - i))]);
  const double rate_scale = o.noise > 0 ? out->velocity_noise / o.noise : 10.0;
  for (size_t i = 0; i < count; ++i) {
    State4& x = out->measured.samples[idx[i]].x;
    for (int j = 0; j < 2; ++j) x[j] += o.outlier_size * glitch.normal();
    for (int j = 2; j < 4; ++j) x[j] += rate_scale * o.outlier_size * glitch.normal();
  }
  out->outliers = count;
}

}  // namespace

RecordResult record(const BipedModel& model, const RecordOptions& o) {
  o.validate();
  RecordResult out;
  out.velocity_noise = o.velocity_noise >= 0 ? o.velocity_noise : 10.0 * o.noise;
  const double dt = 1.0 / o.rate_hz;
  // The plant acts on the commands the model's delays late (plant/actuator.h: the
  // delayed command switches exactly, also between rows and controller instants). The
  // sensors: noise on angles and rates, then the encoder's resolution.
  EpisodeSpec spec = EpisodeSpec::of(model, o.plant, o.plant_options);
  spec.dt_s = dt;
  spec.bounds = {INFINITY, INFINITY};  // the recorder's own fall check
  spec.disturbances.sensor_sigma = {o.noise, o.noise, out.velocity_noise, out.velocity_noise};
  spec.disturbances.quantization_rad = o.quantization;
  Episode ep(spec);
  LqrController lqr = LqrController::design(model, o.lqr_mass, dt);
  const bool actuated[2] = {model.ankle.torque_limit > 0, model.knee.torque_limit > 0};
  const Excitation ex[2] = {Excitation(o.excitation, o.duration_s, 0),
                            Excitation(o.excitation, o.duration_s, actuated[0] ? 1 : 0)};
  Rng clock = Rng::stream(o.seed, kLoggerClock, 0);
  Rng glitch = Rng::stream(o.seed, kGlitches, 0);
  std::vector<double> rows, ticks;
  schedule(o, clock, &rows, &ticks);
  out.commands = ticks.size();

  ep.reset(o.initial, NoiseStreams::one(Rng::stream(o.seed, kSensorStream, 0)));  // measures at t = 0
  bool measured = true;
  size_t next_row = 0, next_tick = 0;
  Torque2 held = Torque2::Zero();
  size_t saturated = 0;
  while (next_row < rows.size()) {
    const double t = ep.time();
    const State4 x = ep.state();
    checkFall(x, t, o, &out);
    const double mass = ep.carriedMass();
    const bool is_tick = next_tick < ticks.size() && ticks[next_tick] <= t + 1e-12;
    const bool is_row = rows[next_row] <= t + 1e-12;
    if ((is_tick || is_row) && !measured) ep.measure();
    measured = false;
    const Observation& seen = ep.observation();
    if (is_tick) {
      Torque2 cmd = lqr.act(seen);
      for (int j = 0; j < 2; ++j)
        if (actuated[j]) cmd[j] += ex[j].at(t);
      held = ep.clampTorque(cmd);
      ++next_tick;
    }
    if (is_row) {
      // Where logger and controller share the instant they share the reading; at a
      // row of its own the logger reads the sensors anew.
      out.truth.samples.push_back(Sample{t, x, held, mass});
      out.measured.samples.push_back(Sample{t, seen.x, held, mass});
      bool sat = false;
      for (int j = 0; j < 2; ++j) {
        out.max_tau[j] = std::max(out.max_tau[j], std::fabs(held[j]));
        const double lim = j == 0 ? model.ankle.torque_limit : model.knee.torque_limit;
        sat = sat || (actuated[j] && std::fabs(held[j]) >= lim - 1e-12);
      }
      saturated += sat;
      ++next_row;
      if (next_row == rows.size()) break;
    }
    // Step to the next row or controller instant, the command held.
    double t_next = rows[next_row];
    if (next_tick < ticks.size()) t_next = std::min(t_next, ticks[next_tick]);
    if (t_next > t) ep.hold(held, t_next - t);
  }
  out.saturated = static_cast<double>(saturated) / static_cast<double>(out.measured.samples.size());
  addGlitches(o, glitch, &out);
  return out;
}

}  // namespace biped::identify
