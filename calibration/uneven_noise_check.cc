// Diagnostic of docs/identify.md (noise on uneven steps; built only on request:
// `cmake --build build --target uneven_noise_check`, then build/uneven_noise_check): on one log of
// calibration/uneven_study.sh (convention a, ankle 10 ms late), the output-error cost at
// the truth, profiles of ankle.damping and ankle.delay, covariance variants, and fits of
// the same true trajectory with other angle noise.
// Usage (from the repository root; BIPED_MODEL overrides models/paper_biped.yaml):
//        uneven_noise_check LOG all|profile|delay REWEIGHT          (REWEIGHT 0: fixed noise levels)
//        uneven_noise_check LOG mc REWEIGHT SEED N [PERM env]       (SEED: the log's --seed)
//        uneven_noise_check LOG mc REWEIGHT SEED 0 OUT.csv          (dump truth and noise)
// mc: the log's own noise sign-flipped (r = -1), then N fresh N(0, 0.002 rad) draws on the
// recorded true trajectory (the torque column unchanged); PERM=1..6 rearranges the log's
// own noise instead (reversed, channels swapped, shifted 1 / 100 rows, one channel fresh);
// MC_FROM=K starts at draw K (the draws are streams SEED·100 + K).
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <string>
#include <vector>
#include "biped/identify/identify.h"
#include "biped/identify/output_error.h"
#include "biped/identify/prepared_log.h"
#include "biped/identify/motion_log.h"
#include "biped/model/model_yaml.h"
#include "biped/identify/recorder.h"
#include "biped/core/random.h"
using namespace biped;
using namespace biped::identify;

static void print(const char* tag, const ParameterSet& ps, const FitResult& f) {
  std::printf("%-28s common %.4f cost %.4f conv %d |", tag, f.common_cost, f.cost, (int)f.converged);
  for (size_t i = 0; i < ps.size(); ++i) {
    double se = i < f.uncertainty.params.size() ? f.uncertainty.params[i].std_error : 0;
    std::printf(" %s=%.6g(%.3g)", ps.params()[i].path.c_str(), f.values[i], se);
  }
  std::printf(" infl %.3f\n", f.uncertainty.inflation);
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: uneven_noise_check LOG [all|profile|delay|mc] [REWEIGHT] ... (see the header)\n");
    return 2;
  }
  const std::string logpath = argv[1];
  const std::string mode = argc > 2 ? argv[2] : "all";
  const int reweight = argc > 3 ? std::atoi(argv[3]) : 0;
  std::vector<std::string> truth = {"ankle.stiffness=2.5", "ankle.damping=0.15", "knee.stiffness=1.0",
                                    "knee.damping=0.03", "ankle.delay=0.01"};
  BipedModel model = loadModel(std::string(std::getenv("BIPED_MODEL") ? std::getenv("BIPED_MODEL") : "models/paper_biped.yaml"), truth);
  ColumnMap map = specColumnMap();
  map.timing = TorqueTiming::kHeldSampled;
  map.controller_rate_hz = 200;
  IdentifyOptions io;
  std::vector<PreparedLog> logs;
  logs.push_back(prepareLog(readMotionLog(logpath, map), model, io.differentiator));
  ParameterSet ps5 = ParameterSet::parse("ankle.stiffness,ankle.damping,knee.stiffness,knee.damping,ankle.delay");
  OutputErrorOptions o = io.output;
  o.reweight_passes = reweight;
  const std::vector<double> tv = ps5.values(model);
  if (mode == "mc") {
    RecordOptions ro;
    ro.duration_s = 20; ro.rate_hz = 200; ro.log_rate_hz = 200; ro.log_jitter_s = 0.001;
    ro.excitation.kind = "multisine"; ro.excitation.amplitude = 1.5; ro.noise = 0.002;
    ro.seed = std::atoi(argv[4]); ro.lqr_mass = 6.25;
    RecordResult rr = record(model, ro);
    const int n = std::atoi(argv[5]);
    const MotionLog base = readMotionLog(logpath, map);
    if (n == 0) {
      FILE* fo = std::fopen(argv[6], "w");
      std::fprintf(fo, "t,th1,th2,om1,om2,e1,e2,tau1\n");
      for (size_t i = 0; i < base.size(); ++i) {
        const auto& x = rr.truth.samples[i].x;
        std::fprintf(fo, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", base.t[i], x[0], x[1], x[2], x[3],
                     base.theta1[i] - x[0], base.theta2[i] - x[1], base.tau1[i]);
      }
      std::fclose(fo);
      return 0;
    }
    o.reweight_passes = 1;
    const int from = std::getenv("MC_FROM") ? std::atoi(std::getenv("MC_FROM")) : (std::getenv("PERM") ? 0 : -1);
    for (int r = from; r < n; ++r) {
      MotionLog L = base;
      Rng g = Rng::stream(777, 5, static_cast<uint64_t>(ro.seed * 100 + (r < 0 ? 0 : r)));
      const size_t N = L.size();
      // The log's own noise at row k of channel c (its angle minus the true one).
      auto E = [&](size_t k, int c) { return (c == 0 ? base.theta1[k] : base.theta2[k]) - rr.truth.samples[k].x[c]; };
      for (size_t i = 0; i < N; ++i) {
        // r = -1: the log's own noise, sign flipped (the same law); r >= 0: fresh noise
        double a1, a2;
        if (std::getenv("PERM")) {
          const int pm = std::atoi(std::getenv("PERM"));
          if (pm == 1) { a1 = E(N - 1 - i, 0); a2 = E(N - 1 - i, 1); }        // reversed
          else if (pm == 2) { a1 = E(i, 1); a2 = E(i, 0); }                    // channels swapped
          else if (pm == 3) { a1 = E((i + 1) % N, 0); a2 = E((i + 1) % N, 1); } // shifted one row
          else if (pm == 4) { a1 = E((i + 100) % N, 0); a2 = E((i + 100) % N, 1); }
          else if (pm == 5) { a1 = E(i, 0); a2 = 0.002 * g.normal(); }         // theta1 own, theta2 fresh
          else { a1 = 0.002 * g.normal(); a2 = E(i, 1); }                       // theta1 fresh, theta2 own
        } else {
          a1 = r < 0 ? -E(i, 0) : 0.002 * g.normal();
          a2 = r < 0 ? -E(i, 1) : 0.002 * g.normal();
        }
        L.theta1[i] = rr.truth.samples[i].x[0] + a1;
        L.theta2[i] = rr.truth.samples[i].x[1] + a2;
      }
      std::vector<PreparedLog> lg;
      lg.push_back(prepareLog(L, model, io.differentiator));
      FitResult f = fitOutputError(model, ps5, lg, tv, o);
      char tag[40]; std::snprintf(tag, sizeof tag, "mc %d", r);
      print(tag, ps5, f);
    }
    return 0;
  }
  // fit from truth, then once more from its end (the cap of 100 iterations)
  FitResult fit = fitOutputError(model, ps5, logs, tv, o);
  print("fit from truth (sandwich)", ps5, fit);
  fit = fitOutputError(model, ps5, logs, fit.values, o);
  print("refit from there", ps5, fit);
  if (mode == "delay") goto delay;
  {
    OutputErrorOptions op = o; op.sandwich = false;
    FitResult f = fitOutputError(model, ps5, logs, fit.values, op);
    print("fit, plain covariance", ps5, f);
  }
  {
    OutputErrorOptions of = o; of.fix_parameters = true;
    FitResult f = fitOutputError(model, ps5, logs, tv, of);
    print("params fixed at truth", ps5, f);
  }
  // delay fixed at the fitted value: 4-parameter fit
  {
    BipedModel m = model; ps5.apply(m, fit.values);
    ParameterSet ps4 = ParameterSet::parse("ankle.stiffness,ankle.damping,knee.stiffness,knee.damping");
    FitResult f = fitOutputError(m, ps4, logs, ps4.values(m), o);
    print("delay fixed at fit", ps4, f);
    OutputErrorOptions op = o; op.sandwich = false;
    f = fitOutputError(m, ps4, logs, ps4.values(m), op);
    print("delay fixed at fit, plain", ps4, f);
    BipedModel mt = model;
    f = fitOutputError(mt, ps4, logs, ps4.values(mt), o);
    print("delay fixed at truth", ps4, f);
  }
delay:
  if (mode == "delay") {
    ParameterSet ps4 = ParameterSet::parse("ankle.stiffness,ankle.damping,knee.stiffness,knee.damping");
    const double d0 = argc > 4 ? std::atof(argv[4]) : fit.values[4];
    for (int k = -12; k <= 12; ++k) {
      const double d = d0 + k * 0.5e-4;
      BipedModel m = model; ps5.apply(m, fit.values);
      m.ankle.delay = d;
      FitResult f = fitOutputError(m, ps4, logs, ps4.values(m), o);
      std::printf("delay %.5f ms: common %.4f | ", d * 1e3, f.common_cost);
      print("", ps4, f);
    }
  }
  if (mode == "all" || mode == "profile") {
    ParameterSet ps4 = ParameterSet::parse("ankle.stiffness,knee.stiffness,knee.damping,ankle.delay");
    const double c0 = fit.values[1], se = fit.uncertainty.params[1].std_error;
    std::vector<double> grid;
    for (int k = -4; k <= 4; ++k) grid.push_back(c0 + k * se);
    grid.push_back(0.15);
    for (double v : grid) {
      BipedModel m = model; ps5.apply(m, fit.values);
      m.ankle.damping = v;
      FitResult f = fitOutputError(m, ps4, logs, ps4.values(m), o);
      std::printf("profile c=%.6f (z %+.2f): 2*dcommon %.3f  2*dcost %.3f | ", v, (v - c0) / se,
                  2 * (f.common_cost - fit.common_cost), 2 * (f.cost - fit.cost));
      print("", ps4, f);
    }
  }
  return 0;
}
