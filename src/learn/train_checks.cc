#include "biped/learn/train_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "biped/io/csv.h"
#include "biped/learn/randomize.h"
#include "biped/learn/trainer.h"

namespace biped::learn {

namespace {

using io::formatDouble;

// The training plants are drawn around the identification's values, not the model's.
void uncertaintyWarnings(const TrainConfig& config, const BipedModel& model, std::vector<std::string>& out) {
  const Uncertainty& u = config.randomize.uncertainty;
  for (size_t i = 0; i < u.parameters.size(); ++i) {
    const double mv = fieldValue(model, u.parameters[i]);
    if (std::fabs(mv - u.mean[i]) > 1e-9 * std::max(1.0, std::fabs(u.mean[i])))
      out.push_back(u.source + ": " + u.parameters[i] + " is " + formatDouble(mv) + " in the model but " +
                    formatDouble(u.mean[i]) +
                    " in the identification; the training plants are drawn around the identification's value");
  }
}

// Delay and lag ranges no linear controller of the model's LQR design survives: their
// episodes teach only failure (the collapse of such runs, docs/learn.md).
void actuationWarnings(const TrainConfig& config, const BipedModel& model, std::vector<std::string>& out) {
  const std::vector<double> masses = config.random_mass ? std::vector<double>{config.mass_min, config.mass_max}
                                                        : std::vector<double>{model.initialTrunkMass()};
  const double dt = config.dt > 0 ? config.dt : model.control_dt;
  const double share = unbalanceableActuationShare(config.randomize, model, dt, masses);
  // A far corner of a few percent does not stall training (U(0, 3 ms) x U(0, 5 ms): 0.4 %, trains).
  if (share < 0.05) return;
  char pct[32];
  std::snprintf(pct, sizeof pct, "%.1f", 100 * share);
  const RandomizeSpec& r = config.randomize;
  out.push_back(std::string("randomize: ") + pct + " % of the delay x lag ranges (delay [" + formatDouble(r.delay.lo) +
                ", " + formatDouble(r.delay.hi) + "] s, lag [" + formatDouble(r.lag.lo) + ", " +
                formatDouble(r.lag.hi) +
                "] s) are beyond what the model's LQR balances even on the linearized plant; episodes there "
                "teach the table only failure (narrow the ranges or use a curriculum)");
}

void priorWarnings(const TrainConfig& config, const BipedModel& model, std::vector<std::string>& out) {
  if (config.prior != Prior::kLqr || config.prior_gain != PriorGain::kLagMargin) return;
  for (const PriorBinDesign& p : priorDesign(config, model))
    if (p.mid_mass_fallback)
      out.push_back("learning.prior_gain: lag_margin: no rate cost up to 10^4 x the reward's gives the " +
                    formatDouble(p.mass) + " kg bin's prior the mid-mass design's lag margin; that bin uses the "
                    "mid-mass (" + formatDouble(p.design_mass) + " kg) design");
}

}  // namespace

std::vector<std::string> trainingWarnings(const TrainConfig& config, const BipedModel& model) {
  std::vector<std::string> out;
  uncertaintyWarnings(config, model, out);
  actuationWarnings(config, model, out);
  priorWarnings(config, model, out);
  return out;
}

}  // namespace biped::learn
