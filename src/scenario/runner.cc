#include "biped/scenario/runner.h"

#include <algorithm>
#include <atomic>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "biped/control/metrics.h"
#include "biped/plant/actuator.h"
#include "biped/io/error.h"
#include "biped/io/random.h"
#include "io/parallel.h"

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

struct ActivePush {
  double start, end;
  const Push* push;
};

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

RunResult runScenario(const ScenarioSpec& spec, const BipedModel& controller_model,
                      const BipedModel& plant_base, Controller& controller, uint64_t seed,
                      bool randomize, const RunOptions& options) {
  spec.validate();
  const BipedModel plant_model = spec.plantModel(plant_base);
  const double dt = spec.dt ? *spec.dt : controller_model.control_dt;
  auto plant = makePlant(options.plant_kind, plant_model, options.plant_options);
  plant->setSchedule(spec.phase.schedule(plant_model));
  // The mass the controller is told: its own model's phase masses (it knows the phase).
  const MassSchedule belief = spec.phase.schedule(controller_model);

  State4 x0(spec.initial[0], spec.initial[1], spec.initial[2], spec.initial[3]);
  std::vector<ActivePush> pushes;
  {
    auto rng_init = stream(seed, kInitial);
    auto rng_push = stream(seed, kPushes);
    if (randomize)
      for (int i = 0; i < 4; ++i) x0[i] += spec.randomize.initial[i] * rng_init.uniform(-1.0, 1.0);
    for (const auto& p : spec.pushes) {
      double start = p.time;
      if (randomize) start = std::max(0.0, start + spec.randomize.push_time * rng_push.uniform(-1.0, 1.0));
      pushes.push_back({start, start + p.duration, &p});
    }
  }
  auto rng_sensor = stream(seed, kSensor);
  auto rng_torque = stream(seed, kTorque);

  // The scenario's actuation (on top of any delay of the plant model itself).
  ActuationParams ap;
  const double delay = spec.actuation.delay + spec.actuation.delay_steps * dt;
  ap.delay = {delay, delay};
  ap.lag = spec.actuation.lag;
  Actuator act(ap);
  const FailureBounds& bounds = spec.bounds;

  RunResult out;
  for (const auto& p : pushes) out.push_times.push_back(p.start);
  Trajectory& tr = out.trajectory;
  const long steps = std::lround(spec.duration / dt);
  tr.samples.reserve(static_cast<size_t>(steps) + 1);
  plant->reset(0.0, x0);
  act.reset();
  controller.reset();
  std::vector<double> cuts;
  std::string failure;
  bool sim_failed = false;
  Sample s;  // the row being simulated; kept when its step fails
  try {
    for (long k = 0;; ++k) {
      s = Sample();
      s.t = k * dt;
      s.x = plant->state();
      s.trunk_mass = plant->schedule().massAt(s.t, s.x[0], s.x[1]);
      if (bounds.violated(s.x)) {
        failure = std::fabs(s.x[0]) > bounds.theta1 || !std::isfinite(s.x[0]) ? "theta1" : "theta2";
        tr.samples.push_back(s);
        break;
      }
      if (k == steps) {
        tr.samples.push_back(s);
        break;
      }
      State4 meas = s.x;
      for (int i = 0; i < 4; ++i)
        if (spec.sensor_noise.sigma[i] > 0) meas[i] += spec.sensor_noise.sigma[i] * rng_sensor.normal();
      const double told_mass = belief.massAt(s.t, meas[0], meas[1]);
      act.command(plant->time(), plant->clampTorque(controller.act({s.t, meas, told_mass})));
      Torque2 noise = Torque2::Zero();
      if (spec.actuation.torque_noise > 0)
        for (int j = 0; j < 2; ++j) noise[j] = spec.actuation.torque_noise * rng_torque.normal();

      // Cut the step where pushes start or end (the actuator cuts where a delayed
      // command switches), so impulses and delays are exact, not rounded to the grid.
      cuts.clear();
      for (const auto& p : pushes)
        for (double e : {p.start, p.end})
          if (e > s.t && e < s.t + dt) cuts.push_back(e);
      const Torque2 applied = act.advance(*plant, dt, cuts, [&](double a, double b) {
        double force = 0.0;
        Torque2 pulse = Torque2::Zero();
        const double mid = 0.5 * (a + b);
        for (const auto& p : pushes) {
          if (mid < p.start || mid >= p.end) continue;
          if (p.push->is_torque) pulse += Torque2(p.push->torque[0], p.push->torque[1]);
          else force += p.push->force;
        }
        plant->setBodyForce(force);
        return Torque2(noise + pulse);
      });
      s.tau = applied;
      tr.samples.push_back(s);
    }
  } catch (const SimulationError& e) {
    // The row where the failing step began ends the trajectory (its state is finite;
    // no non-finite row is appended), as in evaluation.
    failure = std::string("simulation: ") + e.what();
    sim_failed = true;
    s.tau = Torque2::Zero();  // nothing was applied
    tr.samples.push_back(s);
  }
  plant->setBodyForce(0.0);

  out.metrics = measure(tr, spec);
  RunMetrics& m = out.metrics;
  m.seed = seed;
  m.initial = x0;
  m.survived = failure.empty();
  m.failure = failure;
  const double last_t = tr.samples.empty() ? 0.0 : tr.samples.back().t;
  m.balance_time = m.survived ? spec.duration : sim_failed ? last_t + dt : last_t;
  if (!m.survived) m.limit_cycle_theta1 = m.limit_cycle_theta2 = NAN;  // as evaluate: successes only
  if (!m.survived) m.time_to_failure = m.balance_time;
  return out;
}

void parallelRuns(int n, int threads, const Controller& prototype,
                  const std::function<void(int, Controller&)>& job) {
  io::parallelFor(n, threads, [&] { return prototype.clone(); },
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
