// The trainer's greedy checks (learn/trainer.h): the current table, greedy, on the
// nominal plant from the evaluation's starts at each check mass and on randomized
// plants drawn from validation streams apart from training's; keep-best keeps the
// table of the best score.
#include <algorithm>
#include <cmath>

#include "biped/learn/trainer.h"
#include "biped/learn/training_episode.h"

namespace biped::learn {

EvalSpec Trainer::checkSpec(double mass) const {
  EvalSpec spec;
  spec.episodes = config_.check.episodes;
  spec.seed = static_cast<uint64_t>(config_.seed);
  spec.purpose = kGreedyCheck;
  spec.duration = config_.max_steps * dt_;
  spec.dt = dt_;
  spec.initial = config_.initial;
  spec.bounds = config_.failure;
  spec.plant = config_.plant;
  spec.plant_options = config_.plant_options;
  spec.trunk_mass = mass;
  spec.threads = 1;
  return spec;
}

long Trainer::greedyEpisode(const EpisodeDraw& draw, double told, const State4& x0, const Rng& noise,
                            double* amplitude) {
  drawnTrainingEpisode(nominal_spec_, draw, told, episode_spec_);
  ep_->reset(episode_spec_, x0, NoiseStreams::one(noise));
  if (estimator_) estimator_->reset();
  if (amplitude) *amplitude = 0.0;
  if (ep_->failure() != Failure::kNone) return 0;
  const StateGrid& grid = table_.grid();
  double prev = 0.0;
  Features f;
  // The trajectory's rows are x0 and the state after each step; the tail is its last
  // half (control/metrics.h limitCycleAmplitude).
  const long tail = static_cast<long>(std::floor((config_.max_steps + 1) * 0.5));
  State4 lo = State4::Constant(INFINITY), hi = State4::Constant(-INFINITY);
  auto track = [&](long row, const State4& x) {
    if (row < tail) return;
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  };
  track(0, x0);
  for (long k = 0; k < config_.max_steps; ++k) {
    const Observation& o = ep_->observation();
    grid.features(observe(o.x, o.trunk_mass), o.trunk_mass, prev, f);
    const Torque2 command = table_.command(f, config_.parabolic_readout);
    if (estimator_) estimator_->commanded(ep_->clampTorque(command));
    // Steps taken, the failing one included (as the evaluator counts).
    if (ep_->step(command).failed()) return k + 1;
    track(k + 1, ep_->state());
    prev = command[0];
  }
  if (amplitude) *amplitude = 0.5 * std::max(hi[0] - lo[0], hi[1] - lo[1]);
  return config_.max_steps;
}

void Trainer::greedyCheck(bool candidate) {
  CheckRow row;
  row.episode = episode_;
  std::vector<double> masses = config_.check.masses;
  if (masses.empty()) masses.push_back(0.0);
  const uint64_t seed = static_cast<uint64_t>(config_.seed);
  double success = 0, fraction = 0, amplitude = 0;
  long survivors = 0;
  int sets = 0;
  for (double m : masses) {
    // The nominal plant from the evaluation's initial states (stream kGreedyCheck).
    const EvalSpec spec = checkSpec(m);
    const double told = m;  // 0: the model's schedule
    long ok = 0, steps = 0;
    for (long i = 0; i < spec.episodes; ++i) {
      double amp = 0.0;
      const long s = greedyEpisode(nominal_draw_, told, evaluationStart(spec, i),
                                   Rng::stream(seed, kCheckNoise, static_cast<uint64_t>(i)), &amp);
      ok += s >= config_.max_steps;
      steps += s;
      if (s >= config_.max_steps) {
        amplitude += amp;
        ++survivors;
      }
    }
    const double rate = static_cast<double>(ok) / spec.episodes;
    row.success.push_back(rate);
    success += rate;
    fraction += static_cast<double>(steps) / (spec.episodes * config_.max_steps);
    ++sets;
  }
  if (config_.check.randomized > 0 && config_.randomize.active()) {
    // Randomized plants at full width, from validation streams apart from training's.
    long ok = 0, steps = 0;
    EvalSpec spec = checkSpec(0.0);
    for (long i = 0; i < config_.check.randomized; ++i) {
      Rng dr = Rng::stream(seed, kCheckDraw, static_cast<uint64_t>(i));
      const double told = config_.random_mass ? dr.uniform(config_.mass_min, config_.mass_max) : 0.0;
      const EpisodeDraw draw = drawEpisode(config_.randomize, model_, dr, 1.0);
      const long s = greedyEpisode(draw, told, evaluationStart(spec, 100000 + i),
                                   Rng::stream(seed, kCheckNoise, static_cast<uint64_t>(100000 + i)));
      ok += s >= config_.max_steps;
      steps += s;
    }
    const double rate = static_cast<double>(ok) / config_.check.randomized;
    row.success.push_back(rate);
    success += rate;
    fraction += static_cast<double>(steps) / (config_.check.randomized * config_.max_steps);
    ++sets;
  }
  row.amplitude = survivors ? amplitude / survivors : 0.0;
  row.score = success / sets + 1e-3 * fraction / sets - config_.check.amplitude_weight * row.amplitude;
  checks_.push_back(row);
  if (candidate && config_.check.keep_best && row.score >= best_score_) {
    best_score_ = row.score;
    best_episode_ = episode_;
    best_env_steps_ = env_steps_;
    best_values_ = table_.values();
  }
}

}  // namespace biped::learn
