#include "biped/scenario/runner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "biped/control/metrics.h"
#include "biped/control/episode.h"
#include "biped/core/error.h"
#include "biped/core/random.h"
#include "core/parallel.h"

namespace biped::scenario {

namespace {

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Independent streams per purpose, so adding noise never shifts the initial states.
enum Stream : uint64_t { kInitial = 1, kPushes = 2, kSensor = 3, kTorque = 4 };
Rng stream(uint64_t seed, Stream s) { return Rng::stream(seed, s, 0); }

RunMetrics measure(const Trajectory& tr, const ScenarioSpec& spec) {
  RunMetrics m;
  const size_t n = tr.samples.size();
  double s1 = 0, s2 = 0, se = 0;
  size_t ne = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto& s = tr.samples[i];
    m.peak_theta1 = std::max(m.peak_theta1, std::fabs(s.x[0]));
    m.peak_theta2 = std::max(m.peak_theta2, std::fabs(s.x[1]));
    s1 += s.x[0] * s.x[0];
    s2 += s.x[1] * s.x[1];
    if (i + 1 < n) {  // the last row holds the final state, no torque
      se += s.tau.squaredNorm();
      ++ne;
      m.peak_torque = std::max({m.peak_torque, std::fabs(s.tau[0]), std::fabs(s.tau[1])});
    }
  }
  if (n) {
    m.rms_theta1 = std::sqrt(s1 / n);
    m.rms_theta2 = std::sqrt(s2 / n);
  }
  if (ne) m.control_effort_rms = std::sqrt(se / ne);
  m.limit_cycle_theta1 = limitCycleAmplitude(tr, 0);
  m.limit_cycle_theta2 = limitCycleAmplitude(tr, 1);
  m.duration = spec.duration;
  return m;
}

}  // namespace

uint64_t runSeed(uint64_t seed, uint64_t index) { return splitmix(splitmix(seed) + index); }

EpisodeSpec episodeSpec(const ScenarioSpec& spec, const BipedModel& controller_model,
                        const BipedModel& plant_base, uint64_t seed, bool randomize, const RunOptions& options,
                        State4* x0) {
  spec.validate();
  EpisodeSpec e;
  e.model = spec.plantModel(plant_base);
  e.plant_kind = options.plant_kind;
  e.plant_options = options.plant_options;
  e.dt_s = spec.dt ? *spec.dt : controller_model.control_dt;
  e.carried = spec.phase.schedule(e.model);
  // The mass the controller is told: its own model's phase masses (it knows the phase).
  e.told = spec.phase.schedule(controller_model);
  e.bounds = spec.bounds;
  Disturbances& d = e.disturbances;
  d.sensor_sigma = {spec.sensor_noise.sigma[0], spec.sensor_noise.sigma[1], spec.sensor_noise.sigma[2],
                    spec.sensor_noise.sigma[3]};
  d.torque_noise_Nm = spec.actuation.torque_noise;
  // The scenario's actuation (on top of any delay of the plant model itself).
  const double delay = spec.actuation.delay + spec.actuation.delay_steps * e.dt_s;
  d.actuation.delay = {delay, delay};
  d.actuation.lag = spec.actuation.lag;
  auto rng_init = stream(seed, kInitial);
  auto rng_push = stream(seed, kPushes);
  State4 x(spec.initial[0], spec.initial[1], spec.initial[2], spec.initial[3]);
  if (randomize)
    for (int i = 0; i < 4; ++i) x[i] += spec.randomize.initial[i] * rng_init.uniform(-1.0, 1.0);
  for (const auto& p : spec.pushes) {
    double start = p.time;
    if (randomize) start = std::max(0.0, start + spec.randomize.push_time * rng_push.uniform(-1.0, 1.0));
    PushEvent ev;
    ev.start_s = start;
    ev.end_s = start + p.duration;
    if (p.is_torque) ev.torque_Nm = Torque2(p.torque[0], p.torque[1]);
    else ev.force_N = p.force;
    d.pushes.push_back(ev);
  }
  if (x0) *x0 = x;
  return e;
}

NoiseStreams noiseStreams(uint64_t seed) { return NoiseStreams::two(stream(seed, kSensor), stream(seed, kTorque)); }

RunResult runScenario(const ScenarioSpec& spec, const BipedModel& controller_model,
                      const BipedModel& plant_base, Controller& controller, uint64_t seed,
                      bool randomize, const RunOptions& options) {
  State4 x0;
  Episode ep(episodeSpec(spec, controller_model, plant_base, seed, randomize, options, &x0));
  EpisodeRun run = runEpisode(ep, controller, x0, spec.duration, noiseStreams(seed));

  RunResult out;
  for (const auto& p : ep.spec().disturbances.pushes) out.push_times.push_back(p.start_s);
  out.trajectory = std::move(run.trajectory);
  const Trajectory& tr = out.trajectory;
  out.metrics = measure(tr, spec);
  RunMetrics& m = out.metrics;
  m.seed = seed;
  m.initial = x0;
  m.survived = run.failure == Failure::kNone;
  m.failure = run.failure == Failure::kSimulation ? "simulation: " + run.message : failureName(run.failure);
  const double last_t = tr.samples.empty() ? 0.0 : tr.samples.back().t;
  const double dt = ep.spec().dt_s;
  m.balance_time = m.survived ? spec.duration : run.failure == Failure::kSimulation ? last_t + dt : last_t;
  if (!m.survived) m.limit_cycle_theta1 = m.limit_cycle_theta2 = NAN;  // as evaluate: successes only
  if (!m.survived) m.time_to_failure = m.balance_time;
  return out;
}

void parallelRuns(int n, int threads, const Controller& prototype,
                  const std::function<void(int, Controller&)>& job) {
  core::parallelFor(n, threads, [&] { return prototype.clone(); },
                  [&](long i, std::unique_ptr<Controller>& ctl) {
    job(static_cast<int>(i), *ctl);
  });
}

std::vector<RunResult> runBatch(const ScenarioSpec& spec, const BipedModel& controller_model,
                                const BipedModel& plant_model, const Controller& prototype,
                                int runs, uint64_t seed, int threads, const RunOptions& options) {
  std::vector<RunResult> results(static_cast<size_t>(runs));
  std::atomic<long> finished{0};
  parallelRuns(runs, threads, prototype, [&](int i, Controller& c) {
    results[i] = runScenario(spec, controller_model, plant_model, c, runSeed(seed, i), true, options);
    if (i != 0) results[i].trajectory.samples.clear();
    if (options.on_run) options.on_run(++finished, runs);
  });
  return results;
}

}  // namespace biped::scenario
