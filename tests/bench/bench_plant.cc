// The plants' cost and accuracy, side by side with the settings of before vern7 in the
// same run (the "today" rows: Simbody's RKM at accuracy 1e-5, the twin's RK4 at 2 ms,
// both reachable as --integrator rkm [--substep 0.002]).
// - one 0.02 s control step, LQR-balanced near upright (the old table);
// - one control step under the default policy (its switching torque), with evaluations
//   per step and the local error of a control step against a tight reference;
// - mass-ramp steps apart from constant-mass steps (the topology rebuild, simbody #685);
// - the two workloads users wait for: `evaluate` of the default policy (200 episodes
//   of 10 s) and a 100-run walking_cycle batch, one thread, with their results as
//   counters (unchanged accuracy means unchanged outcomes, within integration error).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "biped/control/lqr.h"
#include "biped/core/random.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/q_table.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/simbody_plant.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"
#include "plant/verner7.h"

namespace {

using namespace biped;

const BipedModel& paper() {
  static const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  return m;
}

const learn::QPolicyController& defaultPolicy() {
  static const learn::QPolicyController p = [] {
    learn::Policy pol =
        learn::readPolicy(std::string(BIPED_SOURCE_DIR) + "/models/training/default_policy.qtable");
    return learn::QPolicyController(std::make_shared<const learn::QTable>(std::move(pol.table)));
  }();
  return p;
}

PlantOptions options(const std::string& integrator, double accuracy, double substep = 0.02,
                     double fixed = 0.0) {
  PlantOptions o;
  o.integrator = integrator;
  o.accuracy = accuracy;
  o.substep = substep;
  o.fixed_step = fixed;
  return o;
}

// The reference: Simbody's RKM at accuracy 1e-12 (as in the table before vern7).
PlantOptions referenceOptions() { return options("rkm", 1e-12); }

// Max |θ| error over 10 s of LQR-balanced motion of `m` at control period dt (a
// push-sized start) against the reference, each plant in its own closed loop (the loop
// is stable, so differences measure integration error rather than the open-loop
// instability).
double errorOver10s(Plant& p, const BipedModel& m, const LqrController& lqr, double dt) {
  SimbodyPlant ref(m, referenceOptions());
  const State4 x0(0.1, -0.05, 0.5, -0.5);
  p.reset(0, x0);
  ref.reset(0, x0);
  LqrController c = lqr;  // stateless: one law for both loops
  double worst = 0;
  for (long k = 0, steps = std::lround(10.0 / dt); k < steps; ++k) {
    p.step(c.act({p.time(), p.state(), p.trunkMass()}), dt);
    ref.step(c.act({ref.time(), ref.state(), ref.trunkMass()}), dt);
    worst = std::max(worst, (p.state().head<2>() - ref.state().head<2>()).cwiseAbs().maxCoeff());
  }
  return worst;
}

// The paper model's row: LQR designed at 6.25 kg, 20 ms.
double errorOver10s(Plant& p) {
  static const LqrController lqr = LqrController::design(paper(), 6.25, 0.02);
  return errorOver10s(p, paper(), lqr, 0.02);
}

// The local error of one control step under the default policy at 8.5 kg: the plant
// runs its own episodes (its step-size memory as in use); each step is repeated from
// the same state and torque on the reference. Max and RMS over 5 episodes.
void policyLocalError(Plant& p, double* max_err, double* rms_err) {
  SimbodyPlant ref(paper(), referenceOptions());
  p.setSchedule(MassSchedule::constant(8.5));
  ref.setSchedule(MassSchedule::constant(8.5));
  learn::EvalSpec spec;
  spec.seed = 77;  // not the evaluation's seed (1000): these starts only measure error
  auto ctl = defaultPolicy().clone();
  double worst = 0, sum2 = 0;
  long n = 0;
  for (int e = 0; e < 5; ++e) {
    p.reset(0, learn::evaluationStart(spec, e));
    for (int k = 0; k < 500; ++k) {
      const State4 x = p.state();
      const Torque2 tau = ctl->act({p.time(), x, 8.5});
      ref.reset(p.time(), x);
      p.step(tau, 0.02);
      ref.step(tau, 0.02);
      const double d = (p.state().head<2>() - ref.state().head<2>()).cwiseAbs().maxCoeff();
      worst = std::max(worst, d);
      sum2 += d * d;
      ++n;
    }
  }
  *max_err = worst;
  *rms_err = std::sqrt(sum2 / n);
  p.setSchedule(MassSchedule::fromModel(paper()));
}

void runLqrSteps(benchmark::State& st, Plant& p) {
  LqrController lqr = LqrController::design(paper(), 6.25, 0.02);
  p.reset(0, State4(0.05, -0.03, 0, 0));
  long k = 0;
  for (auto _ : st) {
    if (++k % 500 == 0) p.reset(0, State4(0.05, -0.03, 0, 0));
    const Torque2 tau = lqr.act({p.time(), p.state(), p.trunkMass()});
    p.step(tau, 0.02);
    benchmark::DoNotOptimize(p.state());
  }
  st.counters["err_rad_10s"] = errorOver10s(p);
  st.SetItemsProcessed(st.iterations());
}

void BM_AnalyticStep(benchmark::State& st, std::string integrator, double substep) {
  AnalyticPlant p(paper(), options(integrator, 1e-5, substep));
  runLqrSteps(st, p);
}
BENCHMARK_CAPTURE(BM_AnalyticStep, rk4_1ms, std::string("rkm"), 0.001)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AnalyticStep, rk4_2ms_today, std::string("rkm"), 0.002)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AnalyticStep, rk4_4ms, std::string("rkm"), 0.004)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AnalyticStep, vern7_1e-5, std::string("vern7"), 0.02)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AnalyticStep, dp5_1e-5, std::string("dp5"), 0.02)->Unit(benchmark::kMicrosecond);

void BM_SimbodyStep(benchmark::State& st, std::string integrator, double accuracy, double fixed) {
  SimbodyPlant p(paper(), options(integrator, accuracy, 0.02, fixed));
  runLqrSteps(st, p);
}
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_1e-6, std::string("rkm"), 1e-6, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_1e-5_today, std::string("rkm"), 1e-5, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_fixed_10ms, std::string("rkm"), 0.5, 0.01)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, vern7_1e-5, std::string("vern7"), 1e-5, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, dp5_1e-5, std::string("dp5"), 1e-5, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, dp5_1e-6, std::string("dp5"), 1e-6, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, dp5_3e-5, std::string("dp5"), 3e-5, 0.0)->Unit(benchmark::kMicrosecond);

// A real robot with friction: DFKI's double pendulum (models/dfki_c1.yaml: smoothed
// Coulomb friction of 0.25 / 0.19 N m over 0.016 rad/s, viscous damping, the knee rotor),
// LQR-balanced from a push-sized start, one control step at `dt`, against the paper
// model's row above (vern7_1e-5, 20 ms). At rest the friction's slope makes the leg's
// fastest mode about -1100 /s: one vern7 step spans it at the model's own 2 ms, not at
// 20 ms. Counters: evaluations per step; the largest angle error over 10 s against
// Simbody's RKM at 1e-12, each plant in its own closed loop.
void BM_FrictionStep(benchmark::State& st, std::string model_file, double dt) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/" + model_file);
  const double mass = m.initialTrunkMass();
  LqrController lqr = LqrController::design(m, mass, dt);
  SimbodyPlant p(m, options("vern7", 1e-5));
  const State4 x0(0.1, -0.05, 0.5, -0.5);
  const long steps = std::lround(10.0 / dt);
  p.reset(0, x0);
  long k = 0;
  const long evals0 = p.evaluations();
  for (auto _ : st) {
    if (++k % steps == 0) p.reset(0, x0);
    p.step(lqr.act({p.time(), p.state(), p.trunkMass()}), dt);
    benchmark::DoNotOptimize(p.state());
  }
  st.counters["evals_per_step"] = double(p.evaluations() - evals0) / k;
  st.counters["err_rad_10s"] = errorOver10s(p, m, lqr, dt);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_FrictionStep, dfki_c1_2ms, std::string("dfki_c1.yaml"), 0.002)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FrictionStep, dfki_c1_20ms, std::string("dfki_c1.yaml"), 0.02)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FrictionStep, paper_20ms, std::string("paper_biped.yaml"), 0.02)->Unit(benchmark::kMicrosecond);

// The twin's control steps on a friction model as a planning sweep meets them: 200
// rollouts of 10 steps from states drawn over the failure box (|θ1| < 0.2, |θ2| < 0.1,
// |ω| < 1) under ankle torques drawn in ±2 N m, each step from the state a tight
// reference reached (the same inputs for every variant). vern7 at 1e-5 in equal
// substeps (`equal`, the twin's way on smooth models) or unequal ones (`unequal`, its way
// where the model has Coulomb friction). Counters: evaluations per step, and the max and
// RMS over the steps of a step's error against vern7 at 1e-12.
void BM_TwinSweepSteps(benchmark::State& st, std::string model_file, bool unequal) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/" + model_file);
  const AnalyticPlant p(m);
  // The twin's derivative at a held torque, as the integrators take it.
  auto derivativeAt = [&p](const Torque2& tau) {
    return [&p, tau](const double* y, double* d) {
      const State4 r4 = p.derivative(State4(y[0], y[1], y[2], y[3]), tau);
      for (int i = 0; i < 4; ++i) d[i] = r4[i];
    };
  };
  struct Input {
    State4 x, reference;
    Torque2 tau;
    bool first;  // a rollout's first step: the substep memory starts at 1
  };
  std::vector<Input> in;
  Rng rng(7);
  for (int r = 0; r < 200; ++r) {
    State4 x;  // drawn one by one: the order of a constructor's arguments is unspecified
    x[0] = rng.uniform(-0.2, 0.2);
    x[1] = rng.uniform(-0.1, 0.1);
    x[2] = rng.uniform(-1, 1);
    x[3] = rng.uniform(-1, 1);
    int n = 1;
    for (int k = 0; k < 10; ++k) {
      const Torque2 tau(rng.uniform(-2, 2), 0.0);
      auto f = derivativeAt(tau);
      State4 y = x;
      long ev = 0;
      verner7::integrate<4>(f, y.data(), 0.02, 1e-12, &n, 1, 1 << 16, &ev);
      in.push_back({x, y, tau, k == 0});
      x = y;
    }
  }
  long evaluations = 0;
  double worst = 0, sum2 = 0;
  for (auto _ : st) {
    int n = 1;
    worst = sum2 = 0;
    for (const Input& s : in) {
      if (s.first) n = 1;
      auto f = derivativeAt(s.tau);
      State4 y = s.x;
      const bool ok = unequal ? verner7::integrateAdaptive<4>(f, y.data(), 0.02, 1e-5, &n, 1, 4096, &evaluations)
                              : verner7::integrate<4>(f, y.data(), 0.02, 1e-5, &n, 1, 4096, &evaluations);
      if (!ok) st.SkipWithError("the integrator gave up");
      const double e = (y.head<2>() - s.reference.head<2>()).cwiseAbs().maxCoeff();
      worst = std::max(worst, e);
      sum2 += e * e;
    }
    benchmark::DoNotOptimize(worst);
  }
  st.counters["evals_per_step"] = double(evaluations) / (double(st.iterations()) * in.size());
  st.counters["err_max_rad"] = worst;
  st.counters["err_rms_rad"] = std::sqrt(sum2 / in.size());
  st.SetItemsProcessed(st.iterations() * in.size());
}
BENCHMARK_CAPTURE(BM_TwinSweepSteps, rich_leg_equal, std::string("robots/rich_leg.yaml"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwinSweepSteps, rich_leg_unequal, std::string("robots/rich_leg.yaml"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwinSweepSteps, dfki_c1_equal, std::string("dfki_c1.yaml"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwinSweepSteps, dfki_c1_unequal, std::string("dfki_c1.yaml"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwinSweepSteps, paper_equal, std::string("paper_biped.yaml"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwinSweepSteps, paper_unequal, std::string("paper_biped.yaml"), true)->Unit(benchmark::kMillisecond);

// One control step under the default policy (8.5 kg, 10 s episodes from the
// evaluation's random starts): the step `evaluate` pays.
void BM_PolicyStep(benchmark::State& st, std::string kind, std::string integrator, double accuracy,
                   double substep) {
  auto p = makePlant(plantKindFrom(kind), paper(), options(integrator, accuracy, substep));
  p->setSchedule(MassSchedule::constant(8.5));
  auto ctl = defaultPolicy().clone();
  learn::EvalSpec spec;
  long k = 0, episode = 0;
  const auto* sp = dynamic_cast<SimbodyPlant*>(p.get());
  const long evals0 = sp ? sp->evaluations() : 0;
  for (auto _ : st) {
    if (k++ % 500 == 0) p->reset(0, learn::evaluationStart(spec, episode++));
    p->step(ctl->act({p->time(), p->state(), 8.5}), 0.02);
    benchmark::DoNotOptimize(p->state());
  }
  if (sp && (integrator == "vern7" || integrator == "dp5")) st.counters["evals_per_step"] = double(sp->evaluations() - evals0) / k;
  double mx, rms;
  policyLocalError(*p, &mx, &rms);
  st.counters["local_err_max"] = mx;
  st.counters["local_err_rms"] = rms;
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_rkm_1e-5_today, std::string("simbody"), std::string("rkm"), 1e-5, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_vern7_1e-5, std::string("simbody"), std::string("vern7"), 1e-5, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_vern7_3e-6, std::string("simbody"), std::string("vern7"), 3e-6, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_dp5_1e-5, std::string("simbody"), std::string("dp5"), 1e-5, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_dp5_1e-6, std::string("simbody"), std::string("dp5"), 1e-6, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_dp5_3e-5, std::string("simbody"), std::string("dp5"), 3e-5, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_dp5_1e-4, std::string("simbody"), std::string("dp5"), 1e-4, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, simbody_dp5_3e-4, std::string("simbody"), std::string("dp5"), 3e-4, 0.02)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, twin_rk4_2ms_today, std::string("analytic"), std::string("rkm"), 1e-5, 0.002)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyStep, twin_vern7_1e-5, std::string("analytic"), std::string("vern7"), 1e-5, 0.02)
    ->Unit(benchmark::kMicrosecond);

// Steps whose trunk mass differs from the previous step's (a ramp of 4 → 8.5 kg over
// the whole episode: every step a new mass), against constant-mass steps (8.5 kg),
// LQR-balanced. "warm": the same ramp again, so vern7 finds every mass's system in
// its pool; "cold": a new ramp each episode (no mass met before).
void BM_MassStep(benchmark::State& st, std::string integrator, int mode) {
  // mode 0: constant mass; 1: ramp, same each episode; 2: ramp, shifted each episode
  SimbodyPlant p(paper(), options(integrator, 1e-5));
  LqrController lqr = LqrController::design(paper(), 6.25, 0.02);
  long k = 0, episode = 0;
  auto schedule = [&](long e) {
    if (mode == 0) return MassSchedule::constant(8.5);
    const double from = mode == 1 ? 4.0 : 4.0 + 1e-6 * e;
    return MassSchedule::ramps(from, {{0.0, 10.0, from, 8.5}}, RampProfile::kLinear);
  };
  for (auto _ : st) {
    if (k++ % 500 == 0) {
      p.setSchedule(schedule(episode++));
      p.reset(0, State4(0.03, -0.02, 0, 0));
    }
    p.step(lqr.act({p.time(), p.state(), p.trunkMass()}), 0.02);
    benchmark::DoNotOptimize(p.state());
  }
  st.counters["systems_built_per_step"] = double(p.systemsBuilt()) / k;
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_MassStep, rkm_today_constant, std::string("rkm"), 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MassStep, rkm_today_ramp, std::string("rkm"), 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MassStep, vern7_constant, std::string("vern7"), 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MassStep, vern7_ramp_warm, std::string("vern7"), 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MassStep, vern7_ramp_cold, std::string("vern7"), 2)->Unit(benchmark::kMicrosecond);

// `biped evaluate --policy models/training/default_policy.qtable` (200 episodes of 10 s
// at 8.5 kg from seed 1000), one thread.
void BM_Evaluate200(benchmark::State& st, std::string integrator, double accuracy) {
  learn::EvalSpec spec;
  spec.seed = 1000;
  spec.trunk_mass = 8.5;
  spec.plant_options = options(integrator, accuracy);
  learn::EvalResult r;
  for (auto _ : st) r = learn::evaluateController(paper(), defaultPolicy(), spec);
  st.counters["success_rate"] = r.success_rate;
  st.counters["amplitude_theta1"] = r.amplitude_theta1;
  st.counters["amplitude_theta2"] = r.amplitude_theta2;
  st.counters["us_per_step"] = benchmark::Counter(100000.0 * st.iterations(),
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Evaluate200, rkm_1e-5_today, std::string("rkm"), 1e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_Evaluate200, vern7_1e-5, std::string("vern7"), 1e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_Evaluate200, dp5_1e-5, std::string("dp5"), 1e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_Evaluate200, dp5_3e-5, std::string("dp5"), 3e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_Evaluate200, dp5_1e-6, std::string("dp5"), 1e-6)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_Evaluate200, vern7_1e-10_reference, std::string("vern7"), 1e-10)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// `biped scenario --scenario models/scenarios/walking_cycle.yaml --runs 100 --seed 1
// --policy ... --threads 1`: 100 randomized 8.5 s runs, six support cycles each (180 of
// 425 steps on a mass ramp).
void BM_WalkingCycle100(benchmark::State& st, std::string integrator, double accuracy) {
  const auto spec = scenario::loadScenario(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/walking_cycle.yaml");
  scenario::RunOptions opt;
  opt.plant_options = options(integrator, accuracy);
  std::vector<scenario::RunResult> r;
  for (auto _ : st) r = scenario::runBatch(spec, paper(), paper(), defaultPolicy(), 100, 1, 1, opt);
  double survived = 0, peak = 0, cycle = 0;
  for (const auto& x : r) {
    survived += x.metrics.survived;
    peak += x.metrics.peak_theta1;
    cycle += x.metrics.limit_cycle_theta1;
  }
  st.counters["survival_rate"] = survived / r.size();
  st.counters["mean_peak_theta1"] = peak / r.size();
  st.counters["mean_limit_cycle_theta1"] = cycle / r.size();
}
BENCHMARK_CAPTURE(BM_WalkingCycle100, rkm_1e-5_today, std::string("rkm"), 1e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_WalkingCycle100, vern7_1e-5, std::string("vern7"), 1e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_WalkingCycle100, dp5_1e-5, std::string("dp5"), 1e-5)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_WalkingCycle100, vern7_1e-10_reference, std::string("vern7"), 1e-10)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
