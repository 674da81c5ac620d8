// Tabular Q-learning, one seed (learn/trainer.h): the episodes, their updates and the
// planning sweeps before them.
#include "biped/learn/trainer.h"

#include <algorithm>
#include <cmath>

#include "biped/core/error.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/training_episode.h"
#include "biped/model/mass_schedule.h"
#include "biped/model/model_yaml.h"
#include "learn/planning.h"
#include "learn/reward.h"

namespace biped::learn {

const std::vector<std::string>& progressColumns() {
  static const std::vector<std::string> c = {"episode", "steps",        "return",   "epsilon",
                                             "alpha",   "balance_time", "env_steps"};
  return c;
}

namespace {

StateGrid gridOf(const TrainConfig& c, const BipedModel& model) {
  std::array<std::vector<double>, 4> edges;
  for (int i = 0; i < 4; ++i) edges[i] = c.axes[i].resolve();
  std::vector<Eigen::Matrix4d> transforms;
  if (c.coordinates == Coordinates::kEigen) {
    std::vector<double> masses = c.eigen_masses;
    if (masses.empty()) {
      if (c.mass_axis.enabled()) masses = c.mass_axis.centers();
      else masses = {designMidMass(c, model)};
    }
    for (double m : masses) transforms.push_back(eigenTransform(model, m));
  }
  GridOptions options;
  options.interpolate = c.interpolate;
  options.interpolation = c.interpolation;
  options.previous_command_edges = c.previous_command_edges;
  try {
    return StateGrid(c.coordinates, edges, c.mass_axis.resolve(), transforms, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("training config: state: ") + e.what());
  }
}

}  // namespace

Trainer::Trainer(const TrainConfig& config, const BipedModel& model)
    : config_(adaptToModel(config, model)), model_(model), model_hash_(modelHashHex(model)) {
  config_.validate();
  dt_ = config_.dt > 0 ? config_.dt : model_.control_dt;
  nominal_spec_ = nominalTrainingEpisode(model_, config_.plant, config_.plant_options, dt_, config_.failure);
  episode_spec_ = nominal_spec_;
  ep_ = std::make_unique<Episode>(nominal_spec_);
  if (config_.estimator.active()) {
    estimator_ = std::make_unique<StateEstimator>(model_, dt_, config_.estimator);
    if (config_.random_mass) estimator_->prepare(config_.mass_min, config_.mass_max);
  }
  nominal_draw_.plant_model = model_;
  table_ = QTable(gridOf(config_, model_), makeActions(config_.ankle_levels, config_.knee_levels),
                  static_cast<float>(config_.q_init));
  if (config_.failure.violated(State4::Zero()))
    throw InputError("training config: the failure bounds exclude the upright state");
  if (config_.prior == Prior::kLqr) applyLqrPrior(table_, config_, model_);
  rate_factors_ = rewardRateFactors(config_, model_);
}

QTable Trainer::initialTable() const {
  QTable t(table_.grid(), table_.actions(), static_cast<float>(config_.q_init));
  if (config_.prior == Prior::kLqr) applyLqrPrior(t, config_, model_);
  return t;
}

Trainer::~Trainer() = default;

size_t Trainer::select(const Features& f, Rng& rng, double epsilon, bool* exploratory, float* q) {
  const size_t greedy = table_.greedy(f, q);
  if (epsilon > 0 && rng.uniform() < epsilon) {
    const size_t a = rng.below(static_cast<uint32_t>(table_.actionCount()));
    *exploratory = table_.value(f, a) < table_.value(f, greedy);
    return a;
  }
  *exploratory = false;
  return greedy;
}

State4 Trainer::observe(const State4& y, double told_mass) {
  return estimator_ ? estimator_->update(y, told_mass) : y;
}

void Trainer::plan(long e) {
  const uint64_t seed = static_cast<uint64_t>(config_.seed);
  for (long s = 0; s < config_.planning.sweeps; ++s) {
    const long sweep = (e / config_.planning.every) * config_.planning.sweeps + s;
    Rng pr = Rng::stream(seed, kPlanning, static_cast<uint64_t>(sweep));
    const double at = static_cast<double>(e) / static_cast<double>(config_.episodes);
    planningSweep(table_, *ep_, nominal_spec_, episode_spec_, nominal_draw_, config_,
                  static_cast<float>(config_.planning.alpha.at(at)), rate_factors_, pr);
  }
}

void Trainer::update(const Features& f, size_t a, float delta, float alpha, bool cut_traces) {
  float* q = table_.values().data();
  const size_t na = table_.actionCount();
  if (!(config_.lambda > 0)) {
    for (int c = 0; c < f.count; ++c) q[f.row[c] * na + a] += alpha * delta * f.weight[c];
    return;
  }
  // Watkins Q(λ), replacing traces (feature weights as the eligibility).
  const float decay = static_cast<float>(config_.gamma * config_.lambda);
  for (int c = 0; c < f.count; ++c) {
    const size_t idx = f.row[c] * na + a;
    bool found = false;
    for (auto& t : trace_)
      if (t.first == idx) { t.second = std::max(t.second, f.weight[c]); found = true; break; }
    if (!found) trace_.emplace_back(idx, f.weight[c]);
  }
  size_t keep = 0;
  for (size_t i = 0; i < trace_.size(); ++i) {
    auto t = trace_[i];
    q[t.first] += alpha * delta * t.second;
    t.second *= decay;
    if (t.second >= 1e-3f) trace_[keep++] = t;
  }
  trace_.resize(keep);
  if (cut_traces) trace_.clear();
}

EpisodeStats Trainer::learnEpisode(Rng& rng, float alpha, double epsilon) {
  EpisodeStats st;
  if (ep_->failure() != Failure::kNone) {
    st.failed = true;
    return st;
  }
  const float gamma = static_cast<float>(config_.gamma);
  const RewardSpec& rw = config_.reward;
  const auto& actions = table_.actions();
  const StateGrid& grid = table_.grid();
  double prev = 0.0;  // the previous ankle command (none before the first step)
  Features f, f2;
  const Observation& o = ep_->observation();  // updated by every step
  grid.features(observe(o.x, o.trunk_mass), o.trunk_mass, prev, f);
  bool exploratory = false;
  float qv[1024];  // the action values of the latest features (select fills them)
  size_t a = select(f, rng, epsilon, &exploratory, qv);
  for (long k = 0; k < config_.max_steps; ++k) {
    const Torque2 command = actions[a];
    if (estimator_) estimator_->commanded(ep_->clampTorque(command));
    const bool failed = ep_->step(command).failed();
    double r;
    float target;
    size_t a2 = 0;
    bool exploratory2 = false;
    if (failed) {
      r = rw.failure;
      target = static_cast<float>(r);
    } else {
      const State4 x = ep_->state();
      r = stepReward(rw, x, command[0], prev, rateFactor(ep_->toldMassAt(x)));
      grid.features(observe(o.x, o.trunk_mass), o.trunk_mass, command[0], f2);
      a2 = select(f2, rng, epsilon, &exploratory2, qv);
      target = static_cast<float>(r) + gamma * table_.backupOf(qv, config_.parabolic_readout);  // qv: f2's values, read once
    }
    update(f, a, target - table_.value(f, a), alpha, exploratory2);
    st.ret += r;
    st.steps = k + 1;
    if (failed) {
      st.failed = true;
      break;
    }
    prev = command[0];
    f = f2;
    a = a2;
  }
  return st;
}

void Trainer::record(const EpisodeStats& st) {
  ++episode_;
  env_steps_ += st.steps;
  longest_ = std::max(longest_, st.steps);
  ++block_n_;
  block_steps_ += st.steps;
  block_return_ += st.ret;
  block_time_ += st.steps * dt_;
  if (episode_ % config_.progress_every == 0 || done()) {
    ProgressRow row;
    row.episode = episode_;
    row.steps = block_steps_ / block_n_;
    row.ret = block_return_ / block_n_;
    row.balance_time = block_time_ / block_n_;
    const double p = static_cast<double>(episode_) / config_.episodes;
    row.epsilon = config_.epsilon.at(p);
    row.alpha = config_.alpha.at(p);
    row.env_steps = env_steps_;
    rows_.push_back(row);
    block_n_ = 0;
    block_steps_ = block_return_ = block_time_ = 0;
  }
}

EpisodeStats Trainer::step() {
  // The starting table's check, before any update: on record always (the learning's
  // share is the trained table's check against it), a keep-best candidate with check.initial.
  if (episode_ == 0 && checks_.empty() && config_.check.every > 0) greedyCheck(config_.check.initial);
  const long e = episode_;
  const uint64_t seed = static_cast<uint64_t>(config_.seed);
  if (config_.planning.active() && e % config_.planning.every == 0) plan(e);
  Rng rng = Rng::stream(seed, kTrainEpisode, static_cast<uint64_t>(e));
  const double progress = static_cast<double>(e) / static_cast<double>(config_.episodes);
  // The told trunk mass (what the robot knows of its phase), then the initial state,
  // from the episode's own stream as before randomization existed (same bytes when the
  // randomize: section is empty).
  const double told = config_.random_mass ? rng.uniform(config_.mass_min, config_.mass_max) : 0.0;
  State4 x;
  for (int k = 0; k < 4; ++k) x[k] = rng.uniform(-config_.initial[k], config_.initial[k]);
  if (config_.randomize.active()) {
    Rng dr = Rng::stream(seed, kRandomizeDraw, static_cast<uint64_t>(e));
    episode_draw_ = drawEpisode(config_.randomize, model_, dr, progress);
  }
  drawnTrainingEpisode(nominal_spec_, config_.randomize.active() ? episode_draw_ : nominal_draw_, told,
                       episode_spec_);
  ep_->reset(episode_spec_, x, NoiseStreams::one(Rng::stream(seed, kRandomizeNoise, static_cast<uint64_t>(e))));
  if (estimator_) estimator_->reset();
  trace_.clear();
  const EpisodeStats st = learnEpisode(rng, static_cast<float>(config_.alpha.at(progress)),
                                       config_.epsilon.at(progress));
  record(st);
  if (config_.check.every > 0 && (episode_ % config_.check.every == 0 || done())) greedyCheck();
  return st;
}

void Trainer::run(long until) {
  until = std::min(until, config_.episodes);
  while (episode_ < until) step();
}


Policy Trainer::policy() const {
  Policy p;
  p.table = table_;
  p.info.dt = dt_;
  p.info.model_hash = model_hash_;
  p.info.model_yaml = modelToYaml(model_);
  p.info.config_yaml = trainConfigToYaml(config_);
  p.info.seed = config_.seed;
  p.info.episodes = episode_;
  p.info.env_steps = env_steps_;
  if (config_.check.keep_best && best_episode_ >= 0) {
    p.table.values() = best_values_;
    p.info.episodes = best_episode_;
    p.info.env_steps = best_env_steps_;
  }
  return p;
}

}  // namespace biped::learn
