// Planning sweeps on the known model (learn/planning.h).
#include "learn/planning.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "biped/core/error.h"
#include "biped/learn/training_episode.h"
#include "learn/reward.h"

namespace biped::learn {

namespace {

// The trunk-mass interval a row's mass bin covers within the training range (kg); a
// single value without a random mass (0: the model's schedule).
std::pair<double, double> rowMassRange(const StateGrid& g, size_t mass_bin, const TrainConfig& c) {
  if (!c.random_mass) return {0.0, 0.0};
  double lo = c.mass_min, hi = c.mass_max;
  if (g.hasMassAxis()) {
    const std::vector<double>& e = g.edges(4);
    if (mass_bin > 0) lo = std::max(lo, e[mass_bin - 1]);
    if (mass_bin < e.size()) hi = std::min(hi, e[mass_bin]);
    if (lo > hi) {  // a bin outside the training range: its nearest training mass
      const double m = mass_bin == 0 ? c.mass_min : c.mass_max;
      lo = hi = m;
    }
  }
  return {lo, hi};
}

// The grid coordinate interval row index k covers along an axis with edges e: for an
// interpolating grid the node's half-cells on both sides, for a box grid the box; the
// outermost ones reach half (nodes) or one (boxes) neighbouring width outward.
std::pair<double, double> axisInterval(const std::vector<double>& e, size_t k, bool nodes) {
  const size_t n = e.size();
  if (n == 0) return {0.0, 0.0};
  if (n == 1) return {e[0], e[0]};
  if (nodes) {
    const double lo = k > 0 ? 0.5 * (e[k - 1] + e[k]) : e[0] - 0.5 * (e[1] - e[0]);
    const double hi = k + 1 < n ? 0.5 * (e[k] + e[k + 1]) : e[n - 1] + 0.5 * (e[n - 1] - e[n - 2]);
    return {lo, hi};
  }
  const double lo = k > 0 ? e[k - 1] : e[0] - (e[1] - e[0]);
  const double hi = k < n ? e[k] : e[n - 1] + (e[n - 1] - e[n - 2]);
  return {lo, hi};
}

}  // namespace

void planningSweep(QTable& table, Episode& ep, const EpisodeSpec& nominal, EpisodeSpec& scratch,
                   const EpisodeDraw& draw, const TrainConfig& config, float alpha,
                   const std::vector<double>& rate_factors, Rng& rng) {
  const StateGrid& grid = table.grid();
  const auto& actions = table.actions();
  const size_t na = table.actionCount();
  const float gamma = static_cast<float>(config.gamma);
  const float failure = static_cast<float>(config.reward.failure);
  std::vector<float> qn(na);
  const bool averaged = config.planning.states == PlanningStates::kAveraged;
  const bool sampled = config.planning.states == PlanningStates::kSampled || averaged;
  // The averaged update's sums: Σ w·target per (row, action) and Σ w per row.
  std::vector<double> target_sum, weight_sum;
  if (averaged) {
    target_sum.assign(grid.cells() * na, 0.0);
    weight_sum.assign(grid.cells(), 0.0);
  }
  Features f1, f2;
  EpisodeDraw row_draw = draw;
  Torque2 held = Torque2::Zero();
  for (size_t row = 0; row < grid.cells(); ++row) {
    const auto bins = grid.bins(row);
    const auto range = rowMassRange(grid, bins[4], config);
    const double told = range.first < range.second ? rng.uniform(range.first, range.second) : range.first;
    std::array<double, 4> z = grid.rowCoordinates(row);
    if (sampled)
      for (int i = 0; i < 4; ++i) {
        const auto iv = axisInterval(grid.edges(i), bins[i], grid.interpolates());
        if (iv.first < iv.second) z[i] = rng.uniform(iv.first, iv.second);
      }
    const State4 x = grid.stateOf(z, told);
    const double prev = grid.rowPreviousCommand(row);
    const double rate_factor = rate_factors[std::min(bins[4], rate_factors.size() - 1)];
    float* q = table.row(row);
    const bool outside = config.failure.violated(x);
    const bool actuated = config.planning.actuation && !outside;
    row_draw.push = draw.push;
    bool pushed = false;
    if (config.planning.push > 0 && !outside && rng.uniform() < config.planning.push) {
      const RandomizeSpec& rz = config.randomize;
      const double J = rng.uniform(rz.push.impulse.lo, rz.push.impulse.hi);
      row_draw.push = pushed = true;
      row_draw.push_time = 0.0;
      row_draw.push_duration = nominal.dt_s;
      row_draw.push_force = (rng.uniform() < 0.5 ? -1.0 : 1.0) * J / rz.push.duration;
    }
    if (sampled || actuated) grid.features(x, told, prev, f1);
    if (actuated) {
      row_draw.delay = config.randomize.delay.active() ? rng.uniform(config.randomize.delay.lo, config.randomize.delay.hi) : 0.0;
      const double lag = config.randomize.lag.active() ? rng.uniform(config.randomize.lag.lo, config.randomize.lag.hi) : 0.0;
      row_draw.lag = 0.0;
      if (lag > 0) row_draw.delay += lag * (1.0 - std::exp(-nominal.dt_s / lag));
      held = table.command(f1, config.parabolic_readout);
    }
    if (!outside) drawnTrainingEpisode(nominal, actuated || pushed ? row_draw : draw, told, scratch);
    for (size_t a = 0; a < na; ++a) {
      float target = failure;
      if (!outside) {
        const NoiseStreams noise = NoiseStreams::one(Rng::stream(rng.next(), 0, 0));
        if (a == 0) ep.reset(scratch, x, noise);
        else ep.reset(x, noise);  // the row's spec, as the first action's
        if (actuated) ep.holdBefore(held);
        bool failed = ep.step(actions[a]).failed();
        if (!failed) {
          State4 x2 = ep.state();
          double ret = stepReward(config.reward, x2, actions[a][0], prev, rate_factor);
          double last = actions[a][0], discount = 1.0;
          grid.features(x2, ep.toldMassAt(x2), last, f2);
          // The table's own command for the rest of the horizon (averaged: the table is
          // not written during the sweep, so every rollout reads the same values).
          for (long k = 1; averaged && k < config.planning.horizon; ++k) {
            const Torque2 u = table.command(f2, config.parabolic_readout);
            discount *= gamma;
            if (ep.step(u).failed()) {
              failed = true;
              ret += discount * failure;
              break;
            }
            x2 = ep.state();
            ret += discount * stepReward(config.reward, x2, u[0], last, rate_factor);
            last = u[0];
            grid.features(x2, ep.toldMassAt(x2), last, f2);
          }
          if (failed) {
            target = static_cast<float>(ret);
          } else {
            table.values(f2, qn.data());
            // In float as the one-step update always was (discount 1: the same bytes).
            target = static_cast<float>(ret) +
                     static_cast<float>(discount) * gamma * table.backupOf(qn.data(), config.parabolic_readout);
          }
        }
      }
      if (averaged) {
        for (int c = 0; c < f1.count; ++c) target_sum[f1.row[c] * na + a] += static_cast<double>(f1.weight[c]) * target;
      } else if (sampled) {
        // The episodes' update: the error at x spread over the rows x reads.
        const float delta = target - table.value(f1, a);
        for (int c = 0; c < f1.count; ++c) table.row(f1.row[c])[a] += alpha * delta * f1.weight[c];
      } else {
        q[a] += alpha * (target - q[a]);
      }
    }
    if (averaged)
      for (int c = 0; c < f1.count; ++c) weight_sum[f1.row[c]] += f1.weight[c];
  }
  if (!averaged) return;
  for (size_t row = 0; row < grid.cells(); ++row) {
    if (!(weight_sum[row] > 0.0)) continue;  // no sample read it: unchanged
    float* q = table.row(row);
    const double* t = target_sum.data() + row * na;
    for (size_t a = 0; a < na; ++a)
      q[a] += alpha * (static_cast<float>(t[a] / weight_sum[row]) - q[a]);
  }
}

}  // namespace biped::learn
