#include "biped/learn/evaluator.h"

#include <atomic>
#include <cmath>

#include "biped/io/error.h"
#include "io/parallel.h"
#include "biped/learn/rng.h"
#include "biped/model/mass_schedule.h"

namespace biped::learn {

State4 evaluationStart(const EvalSpec& spec, long index) {
  Rng rng = Rng::stream(spec.seed, spec.purpose, static_cast<uint64_t>(index));
  State4 x;
  for (int k = 0; k < 4; ++k) x[k] = rng.uniform(-spec.initial[k], spec.initial[k]);
  return x;
}

namespace {

// One episode on `plant`; the trajectory is recorded when `record` is set.
EpisodeOutcome runEpisode(Plant& plant, Controller& ctl, const EvalSpec& spec, long index,
                          Trajectory* record) {
  EpisodeOutcome out;
  out.x0 = evaluationStart(spec, index);
  const long steps = std::lround(spec.duration / spec.dt);
  Trajectory local;
  Trajectory& tr = record ? *record : local;
  tr.samples.clear();
  tr.samples.reserve(static_cast<size_t>(steps) + 1);
  plant.reset(0.0, out.x0);
  ctl.reset();
  bool failed = spec.bounds.violated(out.x0);
  long taken = 0;  // control steps taken, the failing one included
  bool crashed = false;
  while (taken < steps && !failed) {
    Sample s;
    s.t = plant.time();
    s.x = plant.state();
    s.trunk_mass = plant.schedule().massAt(s.t, s.x[0], s.x[1]);
    ++taken;
    try {
      s.tau = plant.step(ctl.act(Observation{s.t, s.x, s.trunk_mass}), spec.dt);
    } catch (const SimulationError&) {
      tr.samples.push_back(s);  // the step that failed began here; no non-finite row
      failed = true;
      crashed = true;
      break;
    }
    tr.samples.push_back(s);
    failed = spec.bounds.violated(plant.state());
  }
  if (!crashed) {
    Sample last;
    last.t = plant.time();
    last.x = plant.state();
    last.trunk_mass = plant.schedule().massAt(last.t, last.x[0], last.x[1]);  // as every row
    tr.samples.push_back(last);
  }
  out.steps = taken;
  out.success = !failed;
  if (out.success) {
    out.amplitude_theta1 = limitCycleAmplitude(tr, 0);
    out.amplitude_theta2 = limitCycleAmplitude(tr, 1);
  }
  return out;
}

std::unique_ptr<Plant> plantFor(const BipedModel& model, const EvalSpec& spec) {
  auto plant = makePlant(spec.plant, model, spec.plant_options);
  if (spec.trunk_mass > 0) plant->setSchedule(MassSchedule::constant(spec.trunk_mass));
  return plant;
}

}  // namespace

Trajectory evaluationEpisode(const BipedModel& model, Controller& controller, const EvalSpec& spec,
                             long index) {
  auto plant = plantFor(model, spec);
  Trajectory tr;
  runEpisode(*plant, controller, spec, index, &tr);
  return tr;
}

void EvalSpec::validate() const {
  auto fail = [](const std::string& what) { throw InputError("evaluation: " + what); };
  if (episodes < 1) fail("episodes: needs at least one episode");
  if (!(dt > 0)) fail("dt: must be > 0 s");
  if (!(duration >= dt)) fail("duration: must be at least one control step");
  if (!((initial.array() >= 0).all() && initial.allFinite())) fail("initial: ranges must be >= 0");
  if (!(bounds.theta1 > 0 && bounds.theta2 > 0)) fail("bounds: must be > 0 rad");
  if (!(trunk_mass >= 0)) fail("trunk_mass: must be >= 0 kg (0: the model's schedule)");
  if (threads < 1) fail("threads: must be >= 1");
  plant_options.validate("evaluation plant options");
}

EvalResult evaluateController(const BipedModel& model, const Controller& prototype,
                              const EvalSpec& spec) {
  spec.validate();
  EvalResult r;
  r.episodes = spec.episodes;
  r.outcomes.resize(static_cast<size_t>(spec.episodes));
  struct Worker {
    std::unique_ptr<Plant> plant;
    std::unique_ptr<Controller> ctl;
  };
  std::atomic<long> finished{0};
  io::parallelFor(
      spec.episodes, spec.threads, [&] { return Worker{plantFor(model, spec), prototype.clone()}; },
      [&](long i, Worker& w) {
        r.outcomes[static_cast<size_t>(i)] = runEpisode(*w.plant, *w.ctl, spec, i, nullptr);
        if (spec.on_episode) spec.on_episode(++finished, spec.episodes);
      });

  double time_sum = 0, a1 = 0, a2 = 0;
  double best_amp = INFINITY;
  for (long i = 0; i < spec.episodes; ++i) {
    const auto& o = r.outcomes[static_cast<size_t>(i)];
    time_sum += o.steps * spec.dt;
    if (o.success) {
      ++r.successes;
      a1 += o.amplitude_theta1;
      a2 += o.amplitude_theta2;
    }
    const double amp = o.success ? std::max(o.amplitude_theta1, o.amplitude_theta2) : INFINITY;
    if (o.steps > r.longest_steps || (o.steps == r.longest_steps && amp < best_amp) ||
        r.best_episode < 0) {
      r.longest_steps = o.steps;
      best_amp = amp;
      r.best_episode = i;
    }
  }
  r.success_rate = static_cast<double>(r.successes) / spec.episodes;
  r.mean_balance_time = time_sum / spec.episodes;
  r.amplitude_theta1 = r.successes ? a1 / r.successes : NAN;
  r.amplitude_theta2 = r.successes ? a2 / r.successes : NAN;
  return r;
}

}  // namespace biped::learn
