// What an output-error fit predicts: the residual series for validation and the
// simulated angles for plots (identify/output_error.h).
#include "biped/identify/output_error.h"
#include "identify/shooting.h"

#include <algorithm>
#include <cmath>

namespace biped::identify {

using namespace shooting;

std::vector<ResidualSeries> simulationResiduals(const BipedModel& model, const ParameterSet& ps,
                                                const std::vector<PreparedLog>& logs, const FitResult& fit,
                                                const OutputErrorOptions& o) {
  const bool link = o.continuity_angle > 0 && o.continuity_rate > 0;
  std::vector<Segment> segs = makeSegments(logs, o.segment_s, link);
  if (!fit.signals.empty())
    for (auto& g : segs)
      for (int j = 0; j < 2; ++j) g.torque[j] = &fit.signals[static_cast<size_t>(g.log - logs.data())][j];
  const double nan = std::nan("");
  std::vector<ResidualSeries> out(logs.size());
  const char* names[4] = {"theta1", "theta2", "omega1", "omega2"};
  for (size_t li = 0; li < logs.size(); ++li) {
    const PreparedLog& P = logs[li];
    ResidualSeries& r = out[li];
    r.log = P.log.source;
    const int ch = P.log.hasVelocities() ? 4 : 2;
    for (int c = 0; c < ch; ++c) {
      r.channels.push_back(names[c]);
      r.e.emplace_back(P.log.size(), nan);
    }
    const std::vector<double>* tau[2] = {&P.log.tau1, &P.log.tau2};
    for (int j = 0; j < 2; ++j) {
      const auto& col = *tau[j];
      const bool moves = std::any_of(col.begin(), col.end(), [&](double v) { return v != col.front(); });
      if ((j == 0 ? P.log.tau1_known : P.log.tau2_known) && moves) {
        r.inputs.push_back(j == 0 ? "tau1" : "tau2");
        r.u.push_back(col);
      }
    }
  }
  for (size_t k = 0; k < segs.size() && k < fit.segment_states.size(); ++k) {
    const Segment& g = segs[k];
    const size_t li = static_cast<size_t>(g.log - logs.data());
    const MotionLog& L = g.log->log;
    const std::vector<double>* meas[4] = {&L.theta1, &L.theta2, &L.omega1, &L.omega2};
    const auto& outl = g.log->smooth.outlier;
    const std::vector<double>& sig = li < fit.noise.size() ? fit.noise[li] : std::vector<double>{};
    const size_t stop = g.stop();
    simulate(g, model, ps, fit.segment_states[k].data(), fit.values.data(), ptr({}), o.max_substep_s,
             [&](size_t row, const double* st) {
               if (row >= stop || outl[row]) return;
               for (int c = 0; c < g.channels; ++c)
                 out[li].e[c][row] = ((*meas[c])[row] - st[c]) / (c < static_cast<int>(sig.size()) ? sig[c] : 1.0);
             });
  }
  return out;
}

AnglePrediction predictAngles(const BipedModel& model, const PreparedLog& log,
                              const OutputErrorOptions& o,
                              const std::vector<std::vector<double>>* segment_states,
                              const std::vector<TorqueSignal>* signals) {
  AnglePrediction ap;
  std::vector<PreparedLog> one;  // makeSegments wants a vector; copy is fine for plots
  one.push_back(log);
  if (signals && signals->size() == 2)
    for (int j = 0; j < 2; ++j) one[0].torque[j] = (*signals)[j];
  const std::vector<Segment> segs =
      makeSegments(one, o.segment_s, o.continuity_angle > 0 && o.continuity_rate > 0);
  const ParameterSet ps = ParameterSet::of({Target::kAnkleDamping});
  const double par[1] = {model.ankle.damping};
  for (size_t k = 0; k < segs.size(); ++k) {
    std::array<double, 4> x0 = initialState(one[0], segs[k].first);
    if (segment_states && k < segment_states->size())
      std::copy_n((*segment_states)[k].begin(), 4, x0.begin());
    simulate(segs[k], model, ps, x0.data(), par, ptr({}), o.max_substep_s, [&](size_t row, const double* s) {
      ap.t.push_back(one[0].log.t[row]);
      ap.measured[0].push_back(one[0].log.theta1[row]);
      ap.measured[1].push_back(one[0].log.theta2[row]);
      ap.predicted[0].push_back(s[0]);
      ap.predicted[1].push_back(s[1]);
    });
    ap.t.push_back(std::nan(""));
    for (int j = 0; j < 2; ++j) {
      ap.measured[j].push_back(std::nan(""));
      ap.predicted[j].push_back(std::nan(""));
    }
  }
  return ap;
}


}  // namespace biped::identify
