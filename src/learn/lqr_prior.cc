// The Q-learning prior (learn/lqr_prior.h): the discounted LQR of the reward's
// quadratic costs per trunk-mass bin, written into a table's values.
#include "biped/learn/lqr_prior.h"

#include <algorithm>
#include <cmath>

#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/plant/linearize.h"

namespace biped::learn {

double designMidMass(const TrainConfig& c, const BipedModel& model) {
  return c.random_mass ? 0.5 * (c.mass_min + c.mass_max) : model.initialTrunkMass();
}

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
  const DiscountedLqr lqr_mid = solveDiscountedLqr(at_mid.d, stateCost(1.0), R, config.gamma);
  const Eigen::Matrix4d& S_mid = lqr_mid.S;
  const Eigen::Matrix<double, 2, 4>& K_mid = lqr_mid.K;
  std::vector<BinDesign> out;
  for (size_t b = 0; b < centres.size(); ++b) {
    PriorBinDesign p;
    p.mass = centres[b];
    p.design_mass = config.prior_gain == PriorGain::kMidMass ? mid : centres[b];
    const LinearAt at = linearAt(model, p.design_mass, dt);
    auto gainFor = [&](double g) { return solveDiscountedLqr(at.d, stateCost(g), R, config.gamma).K; };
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
      const DiscountedLqr lqr = solveDiscountedLqr(at.d, stateCost(p.rate_factor), R, config.gamma);
      p.gain = lqr.K;
      out.push_back({p, at.d, lqr.S});
    }
  }
  return out;
}

}  // namespace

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

std::vector<PriorBinDesign> priorDesign(const TrainConfig& config, const BipedModel& model) {
  std::vector<PriorBinDesign> out;
  for (const BinDesign& b : designBins(adaptToModel(config, model), model)) out.push_back(b.bin);
  return out;
}


void applyLqrPrior(QTable& table, const TrainConfig& config, const BipedModel& model) {
  // Discounted LQR of the reward's quadratic costs (on the state after the step):
  // V(x) = −xᵀPx, P = AᵀSA − AᵀSB (R + BᵀSB)⁻¹ BᵀSA with S = Q + γP, and the prior
  // Q0(x, a) = −[(Ax + Ba)ᵀ S (Ax + Ba) + R a² + R_Δ (a − a_prev)²] at each row's state,
  // designed per mass bin as learning.prior_gain says (designBins: the mass of its
  // model, and its factor on the rate cost of Q, 1 but for lag_margin).
  const RewardSpec& w = config.reward;
  const StateGrid& g = table.grid();
  const std::vector<BinDesign> designs = designBins(config, model);
  const double mid = designMidMass(config, model);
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
      q[a] = static_cast<float>(config.q_init - (xn.dot(ds.S * xn) + (w.torque_cost + 1e-6) * actions[a][0] * actions[a][0] +
                                                 w.torque_rate_cost * du * du));
    }
  }
}

}  // namespace biped::learn
