#pragma once
// Tabular Q-learning against a plant, one seed per Trainer:
//   Q[s,a] ← Q[s,a] + α (r + γ max_a' Q[s',a'] − Q[s,a])      (the paper's update)
// with ε-greedy exploration, α and ε schedules over the episodes, terminal failures
// (no bootstrap), truncated episodes bootstrapped, and optionally Watkins's Q(λ)
// (traces cut after an exploratory action; λ = 0 is exactly the update above).
//
// The Trainer owns the table and every counter a checkpoint needs. Episode e draws
// its random numbers from the stream (seed, e) only, so a run resumed from a
// checkpoint writes the same bytes as an uninterrupted run with the same seed.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "biped/control/episode.h"
#include "biped/learn/estimator.h"
#include "biped/learn/lqr_prior.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_table.h"
#include "biped/learn/rng.h"
#include "biped/learn/train_config.h"
#include "biped/model/biped_model.h"

namespace biped::learn {


// One progress.csv row: a block of progress_every episodes.
struct ProgressRow {
  long episode = 0;          // episodes done at the end of the block
  double steps = 0;          // mean control steps per episode in the block
  double ret = 0;            // mean return per episode
  double epsilon = 0;        // at the end of the block
  double alpha = 0;
  double balance_time = 0;   // mean s per episode
  long env_steps = 0;        // cumulative environment steps
};
const std::vector<std::string>& progressColumns();

// One greedy check (checks.csv).
struct CheckRow {
  long episode = 0;
  std::vector<double> success;  // per check mass
  double score = 0;             // mean success (+ 1e-3 × mean balance fraction
                                // − check.amplitude_weight × amplitude)
  double amplitude = 0;         // rad, mean residual limit cycle of the nominal-mass
                                // successes (max of θ1, θ2 half-ranges over the last half)
};

struct EpisodeStats {
  long steps = 0;
  double ret = 0;
  bool failed = false;
};

class Trainer {
 public:
  Trainer(const TrainConfig& config, const BipedModel& model);
  ~Trainer();

  const TrainConfig& config() const { return config_; }
  double dt() const { return dt_; }
  long episode() const { return episode_; }
  bool done() const { return episode_ >= config_.episodes; }
  long envSteps() const { return env_steps_; }
  long longestEpisode() const { return longest_; }
  const QTable& table() const { return table_; }
  const std::vector<ProgressRow>& progress() const { return rows_; }
  const std::vector<CheckRow>& checks() const { return checks_; }
  // The starting table's check (episode 0, before any update), if checks are on.
  const CheckRow* startCheck() const { return checks_.empty() || checks_[0].episode != 0 ? nullptr : &checks_[0]; }
  long bestEpisode() const { return best_episode_; }
  double bestScore() const { return best_score_; }

  // Runs episodes until `until` (capped at config.episodes), doing the greedy checks
  // and progress rows on the way.
  void run(long until);
  // One training episode (index = episode()); advances the counters.
  EpisodeStats step();

  // The policy train writes: the best checked table with check.keep_best, else the
  // current one.
  Policy policy() const;
  // The table as it was before the first episode (q_init, or the prior).
  QTable initialTable() const;

  // Checkpoint bytes (everything needed to continue) and their restore; restore
  // refuses a checkpoint of another config or model (InputError naming `source`).
  std::string checkpoint() const;
  void restore(const std::string& bytes, const std::string& source);

  // The evaluation spec of the greedy checks (for reuse by reports).
  EvalSpec checkSpec(double mass) const;

  // One greedy episode of the current table on the training environment: `draw` (the
  // nominal plant, or a randomized one), the told trunk mass (kg; <= 0: the model's
  // schedule), the start x0, the noise stream. Returns the steps taken, the failing one
  // included (max_steps: all survived). `amplitude` (if set): the residual limit cycle,
  // the larger half-range of θ1, θ2 over the episode's last half, as evaluate measures it.
  long greedyEpisode(const EpisodeDraw& draw, double told_mass, const State4& x0, const Rng& noise,
                     double* amplitude = nullptr);

 private:
  // `candidate`: keep-best may keep this table (the starting table's check is one only
  // with check.initial).
  void greedyCheck(bool candidate = true);
  // q receives every action's value at f (actionCount() floats).
  size_t select(const Features& f, Rng& rng, double epsilon, bool* exploratory, float* q);
  double rateFactor(double told_mass) const {
    return rate_factors_.size() == 1 ? rate_factors_[0] : rate_factors_[table_.grid().massBin(told_mass)];
  }
  // The estimate (or the measurement) the table sees.
  State4 observe(const State4& y, double told_mass);
  // The planning sweeps due before episode e.
  void plan(long e);
  // The episode already begun on ep_: ε-greedy steps, each followed by its Q-update.
  EpisodeStats learnEpisode(Rng& rng, float alpha, double epsilon);
  // Q[f, a] += α δ through f's features (with traces when λ > 0; `cut_traces` after an
  // exploratory action, Watkins's rule).
  void update(const Features& f, size_t a, float delta, float alpha, bool cut_traces);
  // The episode's counters and, at a block's end, its progress row.
  void record(const EpisodeStats& st);

  TrainConfig config_;
  BipedModel model_;
  std::string model_hash_;
  double dt_;
  EpisodeSpec nominal_spec_;            // the nominal plant, nothing drawn
  EpisodeSpec episode_spec_;            // this episode's (storage reused between episodes)
  std::unique_ptr<Episode> ep_;
  std::unique_ptr<StateEstimator> estimator_;
  EpisodeDraw nominal_draw_, episode_draw_;
  QTable table_;
  long episode_ = 0;
  long env_steps_ = 0;
  long longest_ = 0;
  // current progress block
  long block_n_ = 0;
  double block_steps_ = 0, block_return_ = 0, block_time_ = 0;
  std::vector<ProgressRow> rows_;
  std::vector<CheckRow> checks_;
  std::vector<float> best_values_;
  double best_score_ = -1;
  long best_episode_ = -1;
  long best_env_steps_ = 0;
  // The reward's rate-cost factor per mass bin (reward.rate_cost_lag_margin; else 1).
  std::vector<double> rate_factors_;
  // Q(λ) trace: (entry index, eligibility)
  std::vector<std::pair<size_t, float>> trace_;
};

}  // namespace biped::learn
