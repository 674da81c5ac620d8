#pragma once
// Shared by the identification tests: the paper model with --set-style overrides, and a
// recorder trajectory as a prepared log (the same numbers `biped record` writes).
#include <string>
#include <vector>

#include "biped/control/trajectory.h"
#include "biped/identify/prepared_log.h"
#include "biped/identify/recorder.h"
#include "cli/identify_options.h"
#include "biped/model/model_yaml.h"

namespace biped::identify::testing {

inline BipedModel paper(const std::vector<std::string>& sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

// A recording of the paper model under its LQR (designed at 6.25 kg), as `biped record
// --duration D --log-rate 200 --noise N --seed S` makes it.
inline RecordOptions recording(double duration_s, double noise, uint64_t seed) {
  RecordOptions o;
  o.duration_s = duration_s;
  o.rate_hz = 200;
  o.noise = noise;
  o.seed = seed;
  o.lqr_mass = 6.25;  // cli::defaultLqrMass of the paper model
  return o;
}

// A recorder trajectory as the log `biped record` writes. `rates`: keep the velocity
// columns; `timing`: how the torque column is read.
inline MotionLog asMotionLog(const Trajectory& tr, bool rates, TorqueTiming timing = TorqueTiming::kZoh,
                             double controller_rate_hz = 0.0) {
  MotionLog log;
  log.source = "recorded";
  log.timing = timing;
  log.controller_rate_hz = controller_rate_hz;
  for (size_t i = 0; i < tr.samples.size(); ++i) {
    const Sample& s = tr.samples[i];
    log.t.push_back(s.t);
    log.theta1.push_back(s.x[0]);
    log.theta2.push_back(s.x[1]);
    if (rates) {
      log.omega1.push_back(s.x[2]);
      log.omega2.push_back(s.x[3]);
    }
    log.tau1.push_back(s.tau[0]);
    log.tau2.push_back(s.tau[1]);
    log.trunk_mass.push_back(s.trunk_mass);
    log.line.push_back(static_cast<int>(i) + 2);
  }
  return log;
}

// The same, prepared for the fits.
inline PreparedLog asLog(const Trajectory& tr, const BipedModel& m, bool rates,
                         const DifferentiatorOptions& d = {}, TorqueTiming timing = TorqueTiming::kZoh,
                         double controller_rate_hz = 0.0) {
  return prepareLog(asMotionLog(tr, rates, timing, controller_rate_hz), m, d);
}

}  // namespace biped::identify::testing
