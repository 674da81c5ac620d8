#include "biped/learn/trainer.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "io/parallel.h"
#include "learn/little_endian.h"
#include "learn/planning.h"
#include "learn/reward.h"
#include "learn/training_env.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "io/yaml_fields.h"
#include "biped/learn/q_policy.h"
#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/plant/linearize.h"
#include "biped/model/mass_schedule.h"
#include "biped/model/model_yaml.h"

namespace biped::learn {

const std::vector<std::string>& progressColumns() {
  static const std::vector<std::string> c = {"episode", "steps",        "return",   "epsilon",
                                             "alpha",   "balance_time", "env_steps"};
  return c;
}

namespace {

// The trunk mass the single designs are made at: the middle of the random range, else
// the model's own.
double designMidMass(const TrainConfig& c, const BipedModel& model) {
  return c.random_mass ? 0.5 * (c.mass_min + c.mass_max) : model.initialTrunkMass();
}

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
  options.previous_command_edges = c.previous_command_edges;
  try {
    return StateGrid(c.coordinates, edges, c.mass_axis.resolve(), transforms, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("training config: state: ") + e.what());
  }
}

}  // namespace

namespace {
std::vector<double> rewardRateFactors(const TrainConfig& config, const BipedModel& model);
}  // namespace

Trainer::Trainer(const TrainConfig& config, const BipedModel& model)
    : config_(adaptToModel(config, model)), model_(model), model_hash_(modelHashHex(model)) {
  config_.validate();
  dt_ = config_.dt > 0 ? config_.dt : model_.control_dt;
  env_ = std::make_unique<TrainingEnv>(model_, plantName(config_.plant), config_.plant_options, dt_);
  if (config_.estimator.active()) {
    estimator_ = std::make_unique<StateEstimator>(model_, dt_, config_.estimator);
    if (config_.random_mass) estimator_->prepare(config_.mass_min, config_.mass_max);
  }
  nominal_draw_.plant_model = model_;
  table_ = QTable(gridOf(config_, model_), makeActions(config_.ankle_levels, config_.knee_levels),
                  static_cast<float>(config_.q_init));
  if (config_.failure.violated(State4::Zero()))
    throw InputError("training config: the failure bounds exclude the upright state");
  if (config_.prior == Prior::kLqr) applyPrior(table_);
  rate_factors_ = rewardRateFactors(config_, model_);
}

QTable Trainer::initialTable() const {
  QTable t(table_.grid(), table_.actions(), static_cast<float>(config_.q_init));
  if (config_.prior == Prior::kLqr) applyPrior(t);
  return t;
}

Trainer::~Trainer() = default;

namespace {

// LQR's design model at `mass` kg (designLinearization: the twin at upright, no Coulomb
// friction), and its ZOH discretization.
struct LinearAt {
  LinearModel lin;
  DiscreteModel d;
};

LinearAt linearAt(const BipedModel& model, double mass, double dt) {
  LinearAt out{designLinearization(model, mass), {}};
  out.d = discretizeZoh(out.lin, dt);
  return out;
}

// S = Qw + γP of the discounted Riccati equation with torque cost R on the ankle.
Eigen::Matrix4d discountedS(const DiscreteModel& d, const Eigen::Matrix4d& Qw, double R, double gamma) {
  const Eigen::Vector4d B = d.Bd.col(0);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  for (int it2 = 0; it2 < 100000; ++it2) {
    const Eigen::Matrix4d S = Qw + gamma * P;
    const double den = R + B.dot(S * B);
    const Eigen::Vector4d sb = S * B;
    const Eigen::Matrix4d Pn = d.Ad.transpose() * (S - sb * sb.transpose() / den) * d.Ad;
    const double change = (Pn - P).norm();
    P = 0.5 * (Pn + Pn.transpose());
    if (change <= 1e-13 * std::max(1e-300, P.norm())) break;
  }
  return Qw + gamma * P;
}

// The greedy feedback of Q0(x, a) = −[(Ax + Ba)ᵀ S (Ax + Ba) + R a²]: τ = −K x.
Eigen::Matrix<double, 2, 4> greedyGain(const DiscreteModel& d, const Eigen::Matrix4d& S, double R) {
  const Eigen::Vector4d B = d.Bd.col(0);
  Eigen::Matrix<double, 2, 4> K = Eigen::Matrix<double, 2, 4>::Zero();
  K.row(0) = (B.transpose() * S * d.Ad) / (R + B.dot(S * B));
  return K;
}


// One bin's prior: what priorDesign reports, and the discrete model and S = Q + γP of
// its discounted Riccati equation, which applyPrior evaluates at every row.
struct BinDesign {
  PriorBinDesign bin;
  DiscreteModel d;
  Eigen::Matrix4d S;
};

std::vector<BinDesign> designBins(const TrainConfig& config, const BipedModel& model) {
  const double dt = config.dt > 0 ? config.dt : model.control_dt;
  const RewardSpec& w = config.reward;
  const double R = w.torque_cost + w.torque_rate_cost + 1e-6;
  auto stateCost = [&](double g) {  // the reward's, the rate cost × g
    return Eigen::Matrix4d(Eigen::Vector4d(w.angle_cost, w.angle_cost, g * w.rate_cost, g * w.rate_cost).asDiagonal());
  };
  const double mid = designMidMass(config, model);
  std::vector<double> centres = config.mass_axis.centers();
  if (centres.empty()) centres = {mid};
  const LinearAt at_mid = linearAt(model, mid, dt);
  const Eigen::Matrix4d S_mid = discountedS(at_mid.d, stateCost(1.0), R, config.gamma);
  const Eigen::Matrix<double, 2, 4> K_mid = greedyGain(at_mid.d, S_mid, R);
  std::vector<BinDesign> out;
  for (size_t b = 0; b < centres.size(); ++b) {
    PriorBinDesign p;
    p.mass = centres[b];
    p.design_mass = config.prior_gain == PriorGain::kMidMass ? mid : centres[b];
    const LinearAt at = linearAt(model, p.design_mass, dt);
    auto gainFor = [&](double g) { return greedyGain(at.d, discountedS(at.d, stateCost(g), R, config.gamma), R); };
    if (config.prior_gain == PriorGain::kLagMargin && centres.size() > 1 && w.rate_cost > 0) {
      // At the bin's mass, the lag margin of the mid-mass design; more rate cost (more
      // damping) gives the bin's design more (a larger torque cost gives less: measured).
      const double need = lagMargin(at.lin, K_mid, dt);
      auto enough = [&](double g) { return lagMargin(at.lin, gainFor(g), dt) >= need; };
      if (!enough(1.0)) {
        double lo_g = 1.0, hi_g = 2.0;
        while (hi_g <= 1e4 && !enough(hi_g)) {
          lo_g = hi_g;
          hi_g *= 2.0;
        }
        if (hi_g > 1e4) {
          p.mid_mass_fallback = true;  // the mid-mass design has the margin by definition
          p.design_mass = mid;
        } else {
          while (hi_g / lo_g > 1.001) {
            const double g = std::sqrt(lo_g * hi_g);
            (enough(g) ? hi_g : lo_g) = g;
          }
          p.rate_factor = hi_g;
        }
      }
    }
    if (p.mid_mass_fallback) {
      p.gain = K_mid;
      out.push_back({p, at_mid.d, S_mid});
    } else {
      const Eigen::Matrix4d S = discountedS(at.d, stateCost(p.rate_factor), R, config.gamma);
      p.gain = greedyGain(at.d, S, R);
      out.push_back({p, at.d, S});
    }
  }
  return out;
}

// The reward's rate-cost factor per mass bin: the lag-margin design's with
// reward.rate_cost_lag_margin, else 1.
std::vector<double> rewardRateFactors(const TrainConfig& config, const BipedModel& model) {
  std::vector<double> f(std::max<size_t>(1, config.mass_axis.centers().size()), 1.0);
  if (!config.reward.rate_cost_lag_margin) return f;
  TrainConfig margin = config;
  margin.prior_gain = PriorGain::kLagMargin;
  const std::vector<BinDesign> designs = designBins(margin, model);
  for (size_t b = 0; b < designs.size() && b < f.size(); ++b) f[b] = designs[b].bin.rate_factor;
  return f;
}

}  // namespace

std::vector<PriorBinDesign> priorDesign(const TrainConfig& config, const BipedModel& model) {
  std::vector<PriorBinDesign> out;
  for (const BinDesign& b : designBins(adaptToModel(config, model), model)) out.push_back(b.bin);
  return out;
}

void Trainer::applyPrior(QTable& table) const {
  // Discounted LQR of the reward's quadratic costs (on the state after the step):
  // V(x) = −xᵀPx, P = AᵀSA − AᵀSB (R + BᵀSB)⁻¹ BᵀSA with S = Q + γP, and the prior
  // Q0(x, a) = −[(Ax + Ba)ᵀ S (Ax + Ba) + R a² + R_Δ (a − a_prev)²] at each row's state,
  // designed per mass bin as learning.prior_gain says (designBins: the mass of its
  // model, and its factor on the rate cost of Q, 1 but for lag_margin).
  const RewardSpec& w = config_.reward;
  const StateGrid& g = table.grid();
  const std::vector<BinDesign> designs = designBins(config_, model_);
  const double mid = designMidMass(config_, model_);
  const auto& actions = table.actions();
  for (size_t row = 0; row < g.cells(); ++row) {
    const auto b = g.bins(row);
    const bool in_axis = g.hasMassAxis() && b[4] < designs.size() && designs.size() > 1;
    const size_t k = in_axis ? b[4] : 0;
    const double mass = in_axis ? designs[k].bin.mass : mid;
    const BinDesign& ds = designs[k];
    const State4 x = g.stateOf(g.rowCoordinates(row), mass);
    const double prev = g.rowPreviousCommand(row);
    float* q = table.row(row);
    for (size_t a = 0; a < actions.size(); ++a) {
      const State4 xn = ds.d.Ad * x + ds.d.Bd * actions[a];
      const double du = actions[a][0] - prev;
      q[a] = static_cast<float>(config_.q_init - (xn.dot(ds.S * xn) + (w.torque_cost + 1e-6) * actions[a][0] * actions[a][0] +
                                                 w.torque_rate_cost * du * du));
    }
  }
}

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

EpisodeStats Trainer::step() {
  // The starting table's check, before any update (check.initial).
  // The starting table's check, before any update: on record always (the learning's
  // share is the trained table's check against it), a keep-best candidate with check.initial.
  if (episode_ == 0 && checks_.empty() && config_.check.every > 0) greedyCheck(config_.check.initial);
  const long e = episode_;
  const uint64_t seed = static_cast<uint64_t>(config_.seed);
  if (config_.planning.active() && e % config_.planning.every == 0) {
    for (long s = 0; s < config_.planning.sweeps; ++s) {
      const long sweep = (e / config_.planning.every) * config_.planning.sweeps + s;
      Rng pr = Rng::stream(seed, kPlanning, static_cast<uint64_t>(sweep));
      const double at = static_cast<double>(e) / static_cast<double>(config_.episodes);
      planningSweep(table_, *env_, nominal_draw_, config_, static_cast<float>(config_.planning.alpha.at(at)),
                    rate_factors_, pr);
    }
  }
  Rng rng = Rng::stream(seed, kTrainEpisode, static_cast<uint64_t>(e));
  const double progress = static_cast<double>(e) / static_cast<double>(config_.episodes);
  const float alpha = static_cast<float>(config_.alpha.at(progress));
  const double epsilon = config_.epsilon.at(progress);
  const float gamma = static_cast<float>(config_.gamma);
  const float decay = static_cast<float>(config_.gamma * config_.lambda);
  const bool traces = config_.lambda > 0;
  const RewardSpec& rw = config_.reward;
  const auto& actions = table_.actions();
  const size_t na = table_.actionCount();
  float* q = table_.values().data();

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
  env_->begin(config_.randomize.active() ? episode_draw_ : nominal_draw_, told, x,
              Rng::stream(seed, kRandomizeNoise, static_cast<uint64_t>(e)));
  if (estimator_) estimator_->reset();
  trace_.clear();

  EpisodeStats st;
  if (config_.failure.violated(x)) {
    st.failed = true;
  } else {
    const StateGrid& grid = table_.grid();
    double prev = 0.0;  // the previous ankle command (none before the first step)
    Features f, f2;
    State4 y = env_->measure();
    grid.features(observe(y, env_->toldMass(y)), env_->toldMass(y), prev, f);
    bool exploratory = false;
    float qv[1024];  // the action values of the latest features (select fills them)
    size_t a = select(f, rng, epsilon, &exploratory, qv);
    for (long k = 0; k < config_.max_steps; ++k) {
      bool failed = false;
      const Torque2 command = actions[a];
      if (estimator_) estimator_->commanded(env_->plant().clampTorque(command));
      try {
        env_->step(command);
        x = env_->state();
        failed = config_.failure.violated(x);
      } catch (const SimulationError&) {
        failed = true;
      }
      double r;
      float target;
      size_t a2 = 0;
      bool exploratory2 = false;
      if (failed) {
        r = rw.failure;
        target = static_cast<float>(r);
      } else {
        r = stepReward(rw, x, command[0], prev, rateFactor(env_->toldMass(x)));
        y = env_->measure();
        const double m = env_->toldMass(y);
        grid.features(observe(y, m), m, command[0], f2);
        a2 = select(f2, rng, epsilon, &exploratory2, qv);
        target = static_cast<float>(r) + gamma * table_.maxOf(qv);  // = maxValue(f2), read once
      }
      const float delta = target - table_.value(f, a);
      if (!traces) {
        for (int c = 0; c < f.count; ++c) q[f.row[c] * na + a] += alpha * delta * f.weight[c];
      } else {
        // Watkins Q(λ), replacing traces (feature weights as the eligibility).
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
        if (exploratory2) trace_.clear();
      }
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
  }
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
  if (config_.check.every > 0 && (episode_ % config_.check.every == 0 || done())) greedyCheck();
  return st;
}

void Trainer::run(long until) {
  until = std::min(until, config_.episodes);
  while (episode_ < until) step();
}

EvalSpec Trainer::checkSpec(double mass) const {
  EvalSpec spec;
  spec.episodes = config_.check.episodes;
  spec.seed = static_cast<uint64_t>(config_.seed);
  spec.purpose = kGreedyCheck;
  spec.duration = config_.max_steps * dt_;
  spec.dt = dt_;
  spec.initial = config_.initial;
  spec.bounds = config_.failure;
  spec.plant = plantName(config_.plant);
  spec.plant_options = config_.plant_options;
  spec.trunk_mass = mass;
  spec.threads = 1;
  return spec;
}

long Trainer::greedyEpisode(const EpisodeDraw& draw, double told, const State4& x0, const Rng& noise,
                            double* amplitude) {
  env_->begin(draw, told, x0, noise);
  if (estimator_) estimator_->reset();
  if (amplitude) *amplitude = 0.0;
  if (config_.failure.violated(x0)) return 0;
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
    const State4 y = env_->measure();
    const double m = env_->toldMass(y);
    grid.features(observe(y, m), m, prev, f);
    const Torque2 command = table_.actions()[table_.greedy(f)];
    if (estimator_) estimator_->commanded(env_->plant().clampTorque(command));
    try {
      env_->step(command);
    } catch (const SimulationError&) {
      return k + 1;  // steps taken, the failing one included (as the evaluator counts)
    }
    if (config_.failure.violated(env_->state())) return k + 1;
    track(k + 1, env_->state());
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

// ---- checkpoints -------------------------------------------------------------

namespace {

const char kCheckpointMagic[8] = {'B', 'Q', 'C', 'H', 'K', 'P', 'T', '\n'};
constexpr uint32_t kCheckpointVersion = 2;  // 2: checks carry their amplitude

using le::putU32;
using le::putU64;
void putFloats(std::string& s, const std::vector<float>& v) {
  putU64(s, v.size());
  const size_t at = s.size();
  s.resize(at + 4 * v.size());
  if (!v.empty()) std::memcpy(&s[at], v.data(), 4 * v.size());  // little-endian hosts only
}

std::string num(double v) { return io::formatDouble(v); }

}  // namespace

std::string Trainer::checkpoint() const {
  std::ostringstream h;
  h << "episode: " << episode_ << "\n";
  h << "env_steps: " << env_steps_ << "\n";
  h << "longest: " << longest_ << "\n";
  h << "block: [" << block_n_ << ", " << num(block_steps_) << ", " << num(block_return_) << ", "
    << num(block_time_) << "]\n";
  h << "best: [" << num(best_score_) << ", " << best_episode_ << ", " << best_env_steps_ << "]\n";
  h << "progress:\n";
  for (const auto& r : rows_)
    h << "  - [" << r.episode << ", " << num(r.steps) << ", " << num(r.ret) << ", " << num(r.epsilon)
      << ", " << num(r.alpha) << ", " << num(r.balance_time) << ", " << r.env_steps << "]\n";
  h << "checks:\n";
  for (const auto& c : checks_) {
    h << "  - [" << c.episode << ", " << num(c.score) << ", " << num(c.amplitude);
    for (double s : c.success) h << ", " << num(s);
    h << "]\n";
  }
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "model_hash" << YAML::Value << YAML::DoubleQuoted << model_hash_;
  e << YAML::Key << "config" << YAML::Value << YAML::Literal << trainConfigToYaml(config_);
  e << YAML::Key << "state" << YAML::Value << YAML::Literal << h.str();
  e << YAML::EndMap;
  const std::string header = std::string(e.c_str()) + "\n";
  std::string out(kCheckpointMagic, 8);
  putU32(out, kCheckpointVersion);
  putU32(out, static_cast<uint32_t>(header.size()));
  out += header;
  putFloats(out, table_.values());
  putFloats(out, best_values_);
  putU64(out, fnv1a64(out.data(), out.size()));
  return out;
}

void Trainer::restore(const std::string& s, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  if (s.size() < 24 || std::memcmp(s.data(), kCheckpointMagic, 8) != 0)
    fail("not a biped training checkpoint");
  if (le::get(s, 8, 4) != kCheckpointVersion) fail("checkpoint format version not readable by this build");
  if (le::get(s, s.size() - 8, 8) != fnv1a64(s.data(), s.size() - 8))
    fail("corrupt checkpoint (checksum mismatch); delete it to start over");
  const size_t hlen = le::get(s, 12, 4);
  if (16 + hlen + 8 > s.size()) fail("truncated checkpoint");
  YAML::Node root = io::parseYaml(s.substr(16, hlen), source);
  if (root["model_hash"].as<std::string>() != model_hash_)
    fail("checkpoint of another model (hash " + root["model_hash"].as<std::string>() + ", this model " +
         model_hash_ + "); resume with the same model or start over without --resume");
  if (root["config"].as<std::string>() != trainConfigToYaml(config_))
    fail("checkpoint of another training config (see its config: section); resume with the same "
         "config, seed and --set options, or start over without --resume");
  YAML::Node st = YAML::Load(root["state"].as<std::string>());
  size_t at = 16 + hlen;
  auto floats = [&](std::vector<float>& v) {
    if (at + 8 > s.size() - 8) fail("truncated checkpoint");
    const size_t n = le::get(s, at, 8);
    at += 8;
    if (at + 4 * n > s.size() - 8) fail("truncated checkpoint");
    v.resize(n);
    if (n) std::memcpy(v.data(), &s[at], 4 * n);
    at += 4 * n;
  };
  std::vector<float> values, best;
  floats(values);
  floats(best);
  if (values.size() != table_.values().size()) fail("checkpoint table size does not match the config");
  try {
    episode_ = st["episode"].as<long>();
    env_steps_ = st["env_steps"].as<long>();
    longest_ = st["longest"].as<long>();
    block_n_ = st["block"][0].as<long>();
    block_steps_ = st["block"][1].as<double>();
    block_return_ = st["block"][2].as<double>();
    block_time_ = st["block"][3].as<double>();
    best_score_ = st["best"][0].as<double>();
    best_episode_ = st["best"][1].as<long>();
    best_env_steps_ = st["best"][2].as<long>();
    rows_.clear();
    for (const auto& r : st["progress"]) {
      ProgressRow p;
      p.episode = r[0].as<long>();
      p.steps = r[1].as<double>();
      p.ret = r[2].as<double>();
      p.epsilon = r[3].as<double>();
      p.alpha = r[4].as<double>();
      p.balance_time = r[5].as<double>();
      p.env_steps = r[6].as<long>();
      rows_.push_back(p);
    }
    checks_.clear();
    for (const auto& r : st["checks"]) {
      CheckRow c;
      c.episode = r[0].as<long>();
      c.score = r[1].as<double>();
      c.amplitude = r[2].as<double>();
      for (size_t i = 3; i < r.size(); ++i) c.success.push_back(r[i].as<double>());
      checks_.push_back(c);
    }
  } catch (const YAML::Exception& e) {
    fail(std::string("corrupt checkpoint state: ") + e.what());
  }
  table_.values() = values;
  best_values_ = best;
}

// ---- several seeds -----------------------------------------------------------

std::vector<std::unique_ptr<Trainer>> trainSeeds(const TrainConfig& config, const BipedModel& model,
                                                 const std::vector<long>& seeds,
                                                 const MultiTrainOptions& options) {
  std::vector<std::unique_ptr<Trainer>> trainers(seeds.size());
  for (size_t i = 0; i < seeds.size(); ++i) {
    TrainConfig c = config;
    c.seed = seeds[i];
    trainers[i] = std::make_unique<Trainer>(c, model);
  }
  io::parallelFor(
      static_cast<long>(trainers.size()), std::max(1, options.threads), [] { return 0; },
      [&](long index, int&) {
        const size_t i = static_cast<size_t>(index);
        Trainer& t = *trainers[i];
        const std::string ck = options.checkpoint_path ? options.checkpoint_path(i) : std::string();
        // A checkpoint that exists is continued or refused, never silently replaced.
        std::error_code ec;
        if (options.resume && !ck.empty() && std::filesystem::exists(ck, ec))
          t.restore(io::readFile(ck), ck);
        const long every = t.config().checkpoint_every;
        const long chunk = std::max<long>(1, std::min(t.config().progress_every,
                                                      every > 0 ? every : t.config().progress_every));
        const long stop = options.stop_after > 0 ? options.stop_after : t.config().episodes;
        while (!t.done() && t.episode() < stop) {
          const long next_stop = std::min(stop, (t.episode() / chunk + 1) * chunk);
          t.run(next_stop);
          const bool stopping = t.episode() >= stop;
          if (!ck.empty() && ((every > 0 && (t.episode() % every == 0 || t.done())) ||
                              (stopping && options.stop_after > 0)))
            io::writeFileAtomic(ck, t.checkpoint());
          if (options.on_progress) options.on_progress(i, t.episode());
        }
      });
  return trainers;
}

double checkScore(const Trainer& t) {
  if (t.checks().empty()) return -1.0;
  return t.config().check.keep_best ? t.bestScore() : t.checks().back().score;
}

size_t bestTrainer(const std::vector<std::unique_ptr<Trainer>>& trainers) {
  size_t best = 0;
  for (size_t i = 1; i < trainers.size(); ++i)
    if (checkScore(*trainers[i]) > checkScore(*trainers[best])) best = i;
  return best;
}

}  // namespace biped::learn
