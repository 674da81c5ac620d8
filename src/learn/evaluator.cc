#include "biped/learn/evaluator.h"

#include <atomic>
#include <cmath>

#include "biped/control/episode.h"
#include "biped/core/error.h"
#include "core/parallel.h"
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

// The episode every evaluation run has: `model` on spec.plant, the told mass the mass
// it carries (a constant with spec.trunk_mass > 0, else the model's schedule).
EpisodeSpec episodeSpecOf(const BipedModel& model, const EvalSpec& spec) {
  EpisodeSpec e = EpisodeSpec::of(model, spec.plant, spec.plant_options);
  e.dt_s = spec.dt;
  if (spec.trunk_mass > 0) e.carried = e.told = MassSchedule::constant(spec.trunk_mass);
  e.bounds = spec.bounds;
  return e;
}

// One episode on `ep`; its trajectory is kept in `record` when set.
EpisodeOutcome evaluate(Episode& ep, Controller& ctl, const EvalSpec& spec, long index, Trajectory* record) {
  EpisodeOutcome out;
  out.x0 = evaluationStart(spec, index);
  EpisodeRun run = runEpisode(ep, ctl, out.x0, spec.duration);
  out.steps = run.steps;
  out.success = run.failure == Failure::kNone;
  if (out.success) {
    out.amplitude_theta1 = limitCycleAmplitude(run.trajectory, 0);
    out.amplitude_theta2 = limitCycleAmplitude(run.trajectory, 1);
  }
  if (record) *record = std::move(run.trajectory);
  return out;
}

}  // namespace

Trajectory evaluationEpisode(const BipedModel& model, Controller& controller, const EvalSpec& spec,
                             long index) {
  Episode ep(episodeSpecOf(model, spec));
  Trajectory tr;
  evaluate(ep, controller, spec, index, &tr);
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
    std::unique_ptr<Episode> ep;
    std::unique_ptr<Controller> ctl;
  };
  const EpisodeSpec episode = episodeSpecOf(model, spec);
  std::atomic<long> finished{0};
  core::parallelFor(
      spec.episodes, spec.threads, [&] { return Worker{std::make_unique<Episode>(episode), prototype.clone()}; },
      [&](long i, Worker& w) {
        r.outcomes[static_cast<size_t>(i)] = evaluate(*w.ep, *w.ctl, spec, i, nullptr);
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
