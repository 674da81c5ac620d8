// Training under uncertainty: the randomization draws (deterministic per (seed,
// episode), with the statistics the spec asks for), the identification's uncertainty
// (covariance block, correlation fallback, refusal of foreign parameters), the training
// plant's delay, lag and push against the shared actuator, multilinear features and the
// previous-command axis, the state estimator, and same seed → same bytes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/io/atomic_file.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "biped/learn/estimator.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/randomize.h"
#include "biped/learn/train_seeds.h"
#include "biped/learn/trainer.h"
#include "learn/randomize_yaml.h"
#include "biped/learn/training_episode.h"
#include "biped/model/model_yaml.h"
#include "biped/model/mass_schedule.h"
#include "biped/plant/actuator.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/linearize.h"

namespace biped::learn {
namespace {

// A training draw driven step by step (the trainer's episode, without the learner).
struct TrainingEnv {
  EpisodeSpec nominal, spec;
  Episode ep;
  TrainingEnv(const BipedModel& m, PlantKind kind, const PlantOptions& o, double dt)
      : nominal(nominalTrainingEpisode(m, kind, o, dt, {INFINITY, INFINITY})), spec(nominal), ep(nominal) {}
  void begin(const EpisodeDraw& d, double told, const State4& x0, const Rng& noise) {
    drawnTrainingEpisode(nominal, d, told, spec);
    ep.reset(spec, x0, NoiseStreams::one(noise));
  }
  Torque2 step(const Torque2& u) { return ep.step(u).applied; }
  State4 measure() const { return ep.observation().x; }  // the measurement after the last step
  State4 state() const { return ep.state(); }
  const Plant& plant() const { return ep.plant(); }
};

BipedModel paperModel() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

// The design model of LQR and of the prior: `m` at a constant trunk mass, no Coulomb friction.
BipedModel designModel(const BipedModel& m, double mass) {
  BipedModel d = m;
  d.trunk.mass = mass;
  d.phase.schedule = ScheduleKind::kConstant;
  d.ankle.coulomb = d.knee.coulomb = 0.0;
  return d;
}

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("biped_robust_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

RandomizeSpec specFromYaml(const std::string& yaml) {
  return readRandomize(io::FieldReader(io::parseYaml(yaml, "test"), "test"), RandomizeSpec{});
}

TEST(Randomize, DrawsAreDeterministicPerSeedAndEpisode) {
  const BipedModel m = paperModel();
  const RandomizeSpec s = specFromYaml(
      "model: {ankle.damping: {scale: [0.5, 2]}, shank.mass: {value: [0.4, 0.6]}}\n"
      "sensor_noise: {theta: [0, 0.002], omega: [0, 0.1]}\ntorque_noise: [0, 0.5]\n"
      "delay: [0, 0.01]\nlag: [0, 0.02]\npush: {probability: 0.5, impulse: [0, 1]}\n");
  auto draw = [&](uint64_t seed, uint64_t e) {
    Rng r = Rng::stream(seed, kRandomizeDraw, e);
    return drawEpisode(s, m, r);
  };
  const EpisodeDraw a = draw(1, 17), b = draw(1, 17), c = draw(1, 18), d = draw(2, 17);
  EXPECT_EQ(a.plant_model.ankle.damping, b.plant_model.ankle.damping);
  EXPECT_EQ(a.delay, b.delay);
  EXPECT_EQ(a.sensor_sigma, b.sensor_sigma);
  EXPECT_EQ(a.push_time, b.push_time);
  EXPECT_NE(a.plant_model.ankle.damping, c.plant_model.ankle.damping);
  EXPECT_NE(a.delay, d.delay);
  EXPECT_TRUE(a.model_varied);
}

TEST(Randomize, UniformRangesHaveTheirMeanAndSpread) {
  const BipedModel m = paperModel();
  const RandomizeSpec s = specFromYaml(
      "model: {trunk.com: {scale: [0.8, 1.2]}, ankle.stiffness: {value: [1, 3]}}\n"
      "delay: [0.002, 0.01]\nsensor_noise: {omega: [0, 0.1]}\npush: {probability: 0.25, impulse: [0, 2]}\n");
  const int n = 40000;
  double com = 0, com2 = 0, k = 0, len = 0, dl = 0, lo = 1, hi = 0, om = 0, pushes = 0;
  for (int e = 0; e < n; ++e) {
    Rng r = Rng::stream(3, kRandomizeDraw, e);
    const EpisodeDraw d = drawEpisode(s, m, r);
    com += d.plant_model.trunk.com;
    com2 += d.plant_model.trunk.com * d.plant_model.trunk.com;
    len += d.plant_model.trunk.length / d.plant_model.trunk.com;  // the link scales as a whole
    k += d.plant_model.ankle.stiffness;
    dl += d.delay;
    lo = std::min(lo, d.delay);
    hi = std::max(hi, d.delay);
    om += d.sensor_sigma[2];
    pushes += d.push;
    EXPECT_EQ(d.sensor_sigma[2], d.sensor_sigma[3]);
  }
  const double mean = com / n, var = com2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.2, 0.001);
  // Uniform on [0.16, 0.24]: standard deviation 0.08 / sqrt(12).
  EXPECT_NEAR(std::sqrt(var), 0.08 / std::sqrt(12.0), 0.001);
  EXPECT_NEAR(len / n, 1.0, 1e-12);
  EXPECT_NEAR(k / n, 2.0, 0.02);
  EXPECT_NEAR(dl / n, 0.006, 0.0001);
  EXPECT_GE(lo, 0.002);
  EXPECT_LE(hi, 0.01);
  EXPECT_NEAR(om / n, 0.05, 0.001);
  EXPECT_NEAR(pushes / n, 0.25, 0.01);
}

TEST(Randomize, CurriculumNarrowsTowardTheNominalValue) {
  const BipedModel m = paperModel();
  RandomizeSpec s = specFromYaml("delay: [0, 0.01]\ncurriculum: {start: 0.2, over: 0.5}\n");
  double early = 0, late = 0;
  for (int e = 0; e < 2000; ++e) {
    Rng a = Rng::stream(1, kRandomizeDraw, e), b = Rng::stream(1, kRandomizeDraw, e);
    early = std::max(early, drawEpisode(s, m, a, 0.0).delay);
    late = std::max(late, drawEpisode(s, m, b, 0.75).delay);
  }
  EXPECT_LE(early, 0.002 + 1e-12);
  EXPECT_GT(late, 0.0099);
}

const char* kIdentifyCov = R"({"parameters": {
  "ankle.stiffness": {"value": 0.3, "std_error": 0.02, "ci95": [0.26, 0.34]},
  "ankle.damping": {"value": 0.03, "std_error": 0.004, "ci95": [0.022, 0.038]},
  "knee.damping": {"value": 0.005, "std_error": null, "ci95": null}},
 "covariance": {"parameters": ["ankle.stiffness", "ankle.damping"],
                "matrix": [[4e-4, -4e-5], [-4e-5, 1.6e-5]]}})";

TEST(Uncertainty, DrawsHaveTheIdentificationsMeanAndCovariance) {
  const std::string path = tempPath("identify_cov.json");
  writeText(path, kIdentifyCov);
  const BipedModel m = paperModel();
  RandomizeSpec s;
  s.uncertainty = readUncertainty(path, m, 1.0);
  ASSERT_EQ(s.uncertainty.parameters.size(), 2u);
  EXPECT_EQ(s.uncertainty.held, std::vector<std::string>{"knee.damping"});
  const int n = 40000;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  for (int e = 0; e < n; ++e) {
    Rng r = Rng::stream(9, kRandomizeDraw, e);
    const EpisodeDraw d = drawEpisode(s, m, r);
    const Eigen::Vector2d v(d.plant_model.ankle.stiffness, d.plant_model.ankle.damping);
    mean += v;
    second += v * v.transpose();
    EXPECT_EQ(d.plant_model.knee.damping, m.knee.damping);  // held: the model's value
  }
  mean /= n;
  const Eigen::Matrix2d cov = second / n - mean * mean.transpose();
  EXPECT_NEAR(mean[0], 0.3, 0.0005);
  EXPECT_NEAR(mean[1], 0.03, 0.0001);
  EXPECT_NEAR(cov(0, 0), 4e-4, 0.2e-4);
  EXPECT_NEAR(cov(1, 1), 1.6e-5, 0.08e-5);
  EXPECT_NEAR(cov(0, 1), -4e-5, 0.3e-5);  // correlation −0.5 survives the draw
  // K scales the spread, not the mean.
  s.uncertainty = readUncertainty(path, m, 2.0);
  double s2 = 0, m2 = 0;
  for (int e = 0; e < n; ++e) {
    Rng r = Rng::stream(9, kRandomizeDraw, e);
    const double k = drawEpisode(s, m, r).plant_model.ankle.stiffness;
    m2 += k;
    s2 += k * k;
  }
  m2 /= n;
  EXPECT_NEAR(std::sqrt(s2 / n - m2 * m2), 0.04, 0.001);
}

TEST(Uncertainty, FallsBackToCorrelationTimesStandardErrors) {
  const std::string path = tempPath("identify_corr.json");
  writeText(path, R"({"parameters": {
    "ankle.stiffness": {"value": 0.3, "std_error": 0.02},
    "knee.stiffness": {"value": 0.008, "std_error": null},
    "ankle.damping": {"value": 0.03, "std_error": 0.004}},
   "correlation": [[1, 0.9, 0.8], [0.9, 1, 0.1], [0.8, 0.1, 1]]})");
  const Uncertainty u = readUncertainty(path, paperModel(), 1.0);
  ASSERT_EQ(u.parameters, (std::vector<std::string>{"ankle.stiffness", "ankle.damping"}));
  EXPECT_NEAR(u.covariance[0][0], 4e-4, 1e-15);
  EXPECT_NEAR(u.covariance[1][1], 1.6e-5, 1e-15);
  EXPECT_NEAR(u.covariance[0][1], 0.8 * 0.02 * 0.004, 1e-15);
  EXPECT_EQ(u.held, std::vector<std::string>{"knee.stiffness"});
}

TEST(Uncertainty, RefusesParametersThatAreNotModelFields) {
  const std::string path = tempPath("identify_bad.json");
  writeText(path, R"({"parameters": {"ankle.stiffness": {"value": 0.3, "std_error": 0.02},
                                      "hip.stiffness": {"value": 1.0, "std_error": 0.1}}})");
  try {
    readUncertainty(path, paperModel(), 1.0);
    FAIL() << "accepted a parameter that is not a model field";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("hip.stiffness"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  writeText(path, R"({"parameters": {"ankle.stiffness": {"value": 0.3, "std_error": 0.02}},
                      "covariance": {"parameters": ["ankle.stiffness"], "matrix": [[-1]]}})");
  EXPECT_THROW(readUncertainty(path, paperModel(), 1.0), InputError);
}

TEST(Uncertainty, DrawsAreClippedAtPhysicalBounds) {
  const std::string path = tempPath("identify_wide.json");
  writeText(path, R"({"parameters": {"ankle.damping": {"value": 0.001, "std_error": 0.01}}})");
  RandomizeSpec s;
  s.uncertainty = readUncertainty(path, paperModel(), 1.0);
  int clipped = 0;
  for (int e = 0; e < 1000; ++e) {
    Rng r = Rng::stream(1, kRandomizeDraw, e);
    const double c = drawEpisode(s, paperModel(), r).plant_model.ankle.damping;
    ASSERT_GE(c, 0.0);
    clipped += c == 0.0;
  }
  EXPECT_GT(clipped, 300);  // about 46 % of N(0.001, 0.01²) lies below 0
}

TEST(Randomize, ResolvedYamlReadsBackToTheSameSpec) {
  const std::string path = tempPath("identify_cov2.json");
  writeText(path, kIdentifyCov);
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.randomize = specFromYaml("model: {ankle.damping: {scale: [0.5, 2]}}\ndelay: [0, 0.01]\n");
  c.randomize.uncertainty = readUncertainty(path, paperModel(), 1.5);
  c.estimator.kind = EstimatorKind::kKalman;
  c.estimator.sigma_push = 5.5;
  c.estimator.gate = 9.2;
  c.check.initial = true;
  c.interpolate = true;
  c.previous_command_edges = {-1, 0, 1};
  c.reward.torque_rate_cost = 0.5;
  const std::string y = trainConfigToYaml(c);
  const TrainConfig back = parseTrainConfig(y, "resolved");
  EXPECT_EQ(trainConfigToYaml(back), y);
  EXPECT_EQ(back.randomize.uncertainty.parameters, c.randomize.uncertainty.parameters);
  EXPECT_EQ(back.randomize.uncertainty.scale, 1.5);
  EXPECT_EQ(back.estimator.sigma_push, 5.5);
  EXPECT_EQ(back.estimator.gate, 9.2);
  EXPECT_TRUE(back.check.initial);
}

// The training plant drives the shared actuator (plant/actuator.h, the scenario runner's
// too): the same commands give the same trajectory as an ActuatedPlant, and a push is
// the impulse it should be.
TEST(TrainingEnv, DelayLagAndPushAreThoseOfTheSharedActuator) {
  const BipedModel m = paperModel();
  ActuationParams ap;
  ap.delay = {0.013, 0.013};
  ap.lag = 0.007;
  ActuatedPlant ref(makePlant(PlantKind::kAnalytic, m), ap);
  ref.setSchedule(MassSchedule::constant(m.initialTrunkMass()));
  ref.reset(0.0, State4(0.02, -0.01, 0, 0));
  TrainingEnv env(m, PlantKind::kAnalytic, {}, m.control_dt);
  EpisodeDraw d;
  d.plant_model = m;
  d.delay = 0.013;
  d.lag = 0.007;
  env.begin(d, m.initialTrunkMass(), State4(0.02, -0.01, 0, 0), Rng(1));
  for (int k = 0; k < 50; ++k) {
    const Torque2 u(std::sin(0.7 * k) * 3.0, 0.0);
    ref.step(u, m.control_dt);
    env.step(u);
    ASSERT_LT((env.state() - ref.state()).norm(), 1e-12) << "step " << k;
  }
  // A push of J N s on an otherwise free plant changes the body's momentum by about J.
  EpisodeDraw p;
  p.plant_model = m;
  p.push = true;
  p.push_time = 0.013;
  p.push_duration = 0.05;
  p.push_force = 4.0;  // 0.2 N s
  TrainingEnv a(m, PlantKind::kAnalytic, {}, 0.02), b(m, PlantKind::kAnalytic, {}, 0.02);
  a.begin(p, 8.5, State4::Zero(), Rng(1));
  EpisodeDraw none = p;
  none.push = false;
  b.begin(none, 8.5, State4::Zero(), Rng(1));
  for (int k = 0; k < 4; ++k) {
    a.step(Torque2::Zero());
    b.step(Torque2::Zero());
  }
  EXPECT_GT((a.state() - b.state()).norm(), 1e-2);  // the push moved it
  // The hand-cut reference: force on [0.013, 0.063) s exactly.
  auto plant = makePlant(PlantKind::kAnalytic, m);
  plant->setSchedule(MassSchedule::constant(8.5));
  plant->reset(0.0, State4::Zero());
  plant->step(Torque2::Zero(), 0.013);
  plant->setBodyForce(4.0);
  plant->step(Torque2::Zero(), 0.007);
  plant->step(Torque2::Zero(), 0.02);
  plant->step(Torque2::Zero(), 0.02);
  plant->step(Torque2::Zero(), 0.003);
  plant->setBodyForce(0.0);
  plant->step(Torque2::Zero(), 0.017);
  EXPECT_LT((a.state() - plant->state()).norm(), 1e-9);
}

TEST(Randomize, DelayAndLagRangesNoLqrBalancesAreFlagged) {
  // The ranges of the runs that collapsed (delay U(0, 10 ms), lag U(0, 15 ms), drawn
  // independently): most of the rectangle is beyond LQR even linearly, so those
  // episodes teach only failure. A range LQR survives throughout is not flagged.
  const BipedModel m = paperModel();
  const std::vector<double> masses = {4.0, 8.5};
  const double wide = unbalanceableActuationShare(specFromYaml("delay: [0, 0.01]\nlag: [0, 0.015]"), m, 0.02, masses);
  EXPECT_GT(wide, 0.6);
  EXPECT_LT(wide, 1.0);
  EXPECT_EQ(unbalanceableActuationShare(specFromYaml("delay: [0, 0.002]\nlag: [0, 0.004]"), m, 0.02, masses), 0.0);
  EXPECT_EQ(unbalanceableActuationShare(specFromYaml("torque_noise: [0, 1]"), m, 0.02, masses), 0.0);
}

TEST(Features, MultilinearWeightsInterpolateBetweenNodes) {
  std::array<std::vector<double>, 4> e = {std::vector<double>{-1, 0, 1}, {-1, 1}, {}, {-2, 2}};
  GridOptions o;
  o.interpolate = true;
  o.previous_command_edges = {-0.5, 0.5};
  const StateGrid g(Coordinates::kAngles, e, {}, {}, o);
  EXPECT_EQ(g.cells(), 3u * 2u * 1u * 2u * 3u);
  Features f;
  g.features(State4(0.25, 0.0, 5.0, 3.0), 0.0, 0.9, f);
  EXPECT_EQ(f.count, 8);  // the axis without edges is one node
  double sum = 0;
  for (int i = 0; i < f.count; ++i) sum += f.weight[i];
  EXPECT_NEAR(sum, 1.0, 1e-6);
  // A table linear in θ1 is read back exactly between the nodes; clamped outside.
  QTable t(g, makeActions({0.0}, {0.0}));
  for (size_t r = 0; r < g.cells(); ++r) t.row(r)[0] = static_cast<float>(g.rowCoordinates(r)[0]);
  EXPECT_NEAR(t.value(f, 0), 0.25, 1e-6);
  g.features(State4(-3.0, 0.0, 0.0, 0.0), 0.0, 0.0, f);
  EXPECT_NEAR(t.value(f, 0), -1.0, 1e-6);
  // The previous command picks its bin.
  EXPECT_EQ(g.bins(f.row[0])[5], 1u);
  g.features(State4::Zero(), 0.0, 0.9, f);
  EXPECT_EQ(g.bins(f.row[0])[5], 2u);
  EXPECT_NEAR(g.rowPreviousCommand(f.row[0]), 1.0, 1e-12);
}

TEST(Policy, InterpolatedTableWithPreviousCommandRoundTrips) {
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 200;
  c.max_steps = 50;
  c.interpolate = true;
  c.previous_command_edges = {-0.75, 0.75};
  c.check.every = 0;
  c.check.keep_best = false;
  Trainer t(c, paperModel());
  t.run(c.episodes);
  const Policy p = t.policy();
  const std::string bytes = encodePolicy(p);
  const Policy back = decodePolicy(bytes, "mem");
  EXPECT_EQ(encodePolicy(back), bytes);
  EXPECT_TRUE(back.table.grid().interpolates());
  EXPECT_EQ(back.table.grid().options().previous_command_edges, c.previous_command_edges);
  // A box-grid table without the new features keeps format version 1.
  TrainConfig plain = c;
  plain.interpolate = false;
  plain.previous_command_edges.clear();
  Trainer t2(plain, paperModel());
  t2.run(10);
  const std::string b2 = encodePolicy(t2.policy());
  EXPECT_EQ(static_cast<unsigned char>(b2[8]), 1u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 2u);
}

TEST(Estimator, RecoversRatesFromCleanAnglesUnderRateNoise) {
  const BipedModel m = paperModel();
  EstimatorSpec spec;
  spec.kind = EstimatorKind::kKalman;
  spec.sigma_theta = 0.0005;
  spec.sigma_omega = 0.3;
  auto lqr = std::make_unique<LqrController>(LqrController::design(m, 8.5, 0.02));
  EstimatingController ctl(lqr->clone(), m, 0.02, spec);
  TrainingEnv env(m, PlantKind::kAnalytic, {}, 0.02);
  EpisodeDraw d;
  d.plant_model = m;
  d.sensor_sigma = {0.0, 0.0, 0.3, 0.3};
  env.begin(d, 8.5, State4(0.03, -0.02, 0.1, -0.1), Rng::stream(1, kRandomizeNoise, 0));
  StateEstimator est(m, 0.02, spec);
  double err_meas = 0, err_est = 0;
  const int n = 250;
  for (int k = 0; k < n; ++k) {
    const State4 y = env.measure();
    const State4 xh = est.update(y, 8.5);
    if (k > 10) {
      err_meas += (y - env.state()).tail<2>().squaredNorm();
      err_est += (xh - env.state()).tail<2>().squaredNorm();
    }
    const Torque2 u = env.plant().clampTorque(lqr->act({0.0, xh, 8.5}));
    est.commanded(u);
    env.step(u);
  }
  EXPECT_LT(std::sqrt(err_est), 0.25 * std::sqrt(err_meas));
  EXPECT_LT(std::fabs(env.state()[0]), 0.02);  // and LQR balances on the estimate
}

// The filter against the linear system it is designed for: the discretized twin at
// 8.5 kg driven by ankle-torque noise σ_τ and a random trunk force σ_push, measured
// with σ_θ, σ_ω. The filter that knows the force (σ_push) estimates the rates better
// than the σ_τ-only one (Kalman: the matched filter has the smallest error), and its
// steady gain is the fixed point of the filter Riccati equation.
TEST(Estimator, PushAwareFilterIsTheBetterOneWhenTheTrunkIsPushed) {
  const BipedModel m = paperModel();
  const double dt = 0.02, mass = 8.5, s_tau = 0.5, s_push = 4.0;
  AnalyticPlant p(designModel(m, mass));
  p.reset(0.0, State4::Zero());
  const DiscreteModel d = discretizeZoh(linearize(p), dt);
  const Eigen::Vector4d push = pushResponse(p, dt);
  const auto K = LqrController::design(m, mass, dt).gain();
  EstimatorSpec plain;
  plain.kind = EstimatorKind::kKalman;
  plain.sigma_theta = 0.002;
  plain.sigma_omega = 0.05;
  plain.sigma_torque = s_tau;
  EstimatorSpec aware = plain;
  aware.sigma_push = s_push;
  auto run = [&](const EstimatorSpec& spec) {
    StateEstimator est(m, dt, spec);
    Rng rng(7);
    State4 x(0.01, -0.01, 0, 0);
    double err = 0;
    for (int k = 0; k < 4000; ++k) {
      State4 y = x;
      for (int i = 0; i < 4; ++i) y[i] += rng.normal() * (i < 2 ? plain.sigma_theta : plain.sigma_omega);
      const State4 xh = est.update(y, mass);
      if (k > 20) err += (xh - x).tail<2>().squaredNorm();
      Torque2 u(-(K.row(0) * xh)(0), 0.0);  // LQR on the estimate
      est.commanded(u);
      x = d.Ad * x + d.Bd * u + d.Bd.col(0) * (s_tau * rng.normal()) + push * (s_push * rng.normal());
    }
    return std::sqrt(err);
  };
  const double e_plain = run(plain), e_aware = run(aware);
  EXPECT_LT(e_aware, 0.8 * e_plain) << e_aware << " vs " << e_plain;
  // The steady gain: L = P⁻(P⁻ + R)⁻¹ with P⁻ = A (I − L) P⁻ Aᵀ + W.
  StateEstimator est(m, dt, aware);
  const Eigen::Matrix4d L = est.gain(mass);
  const Eigen::Matrix4d W = d.Bd.col(0) * d.Bd.col(0).transpose() * (s_tau * s_tau) +
                            push * push.transpose() * (s_push * s_push);
  const Eigen::Matrix4d R = Eigen::Vector4d(4e-6, 4e-6, 2.5e-3, 2.5e-3).asDiagonal();
  const Eigen::Matrix4d Pm = (Eigen::Matrix4d::Identity() - L).inverse() * L * R;  // from L's definition
  const Eigen::Matrix4d rhs = d.Ad * (Eigen::Matrix4d::Identity() - L) * Pm * d.Ad.transpose() + W;
  EXPECT_LT((rhs - Pm).norm(), 1e-6 * Pm.norm());
}

// The gated filter: with only the noise it assumes, its gate (χ²(2) 99.9 % = 13.8)
// opens in about 0.1 % of the steps and it is the σ_τ filter; after a trunk push it
// opens and follows the push faster than the σ_τ filter does.
TEST(Estimator, GateOpensOnAPushAndRarelyOtherwise) {
  const BipedModel m = paperModel();
  const double dt = 0.02, mass = 8.5;
  EstimatorSpec plain;
  plain.kind = EstimatorKind::kKalman;
  plain.sigma_theta = 0.002;
  plain.sigma_omega = 0.05;
  plain.sigma_torque = 2.0;
  EstimatorSpec gated = plain;
  gated.sigma_push = 20.0;
  gated.gate = 13.8;
  const auto K = LqrController::design(m, mass, dt).gain();
  // LQR on the estimate over 10 s on the twin; returns the rate error after the push.
  auto run = [&](const EstimatorSpec& spec, double impulse, long* openings) {
    TrainingEnv env(m, PlantKind::kAnalytic, {}, dt);
    EpisodeDraw draw;
    draw.plant_model = m;
    draw.sensor_sigma = {plain.sigma_theta, plain.sigma_theta, plain.sigma_omega, plain.sigma_omega};
    draw.push = impulse > 0;
    draw.push_time = 2.0;
    draw.push_duration = 0.1;
    draw.push_force = impulse / 0.1;
    env.begin(draw, mass, State4(0.01, -0.01, 0, 0), Rng::stream(3, kRandomizeNoise, 0));
    StateEstimator est(m, dt, spec);
    double err = 0;
    for (int k = 0; k < 500; ++k) {
      const State4 xh = est.update(env.measure(), mass);
      if (k >= 100 && k < 115) err += (xh - env.state()).tail<2>().squaredNorm();
      const Torque2 u = env.plant().clampTorque(Torque2(-(K.row(0) * xh)(0), 0.0));
      est.commanded(u);
      env.step(u);
    }
    *openings = est.gateOpenings();
    return std::sqrt(err);
  };
  long quiet = 0, pushed = 0, none = 0;
  run(gated, 0.0, &quiet);
  EXPECT_LE(quiet, 5);  // of 500 steps
  const double e_gated = run(gated, 0.6, &pushed), e_plain = run(plain, 0.6, &none);
  EXPECT_GE(pushed, 1);
  EXPECT_EQ(none, 0);
  EXPECT_LT(e_gated, 0.7 * e_plain) << e_gated << " vs " << e_plain;
}

// check.initial: the starting table (here the LQR prior) is checked at episode 0, and
// keep-best keeps it when training only makes it worse (built so: a reward that pays
// for falling, failure 0 against −0.05 per step survived, learned with α 1).
TEST(Trainer, KeepBestKeepsTheStartingTableWhenTrainingSpoilsIt) {
  TrainConfig c = TrainConfig::defaults();
  c.prior = Prior::kLqr;  // a starting table that balances
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 300;
  c.max_steps = 200;
  c.alpha = {1.0, 1.0, ScheduleShape::kConstant, 1.0};
  c.epsilon = {0.5, 0.5, ScheduleShape::kConstant, 1.0};
  c.reward.failure = 0.0;
  c.reward.step = -0.05;
  c.estimator = EstimatorSpec{};
  c.randomize = RandomizeSpec{};
  c.check.every = 300;
  c.check.episodes = 10;
  c.check.initial = true;
  Trainer t(c, paperModel());
  t.run(c.episodes);
  ASSERT_EQ(t.checks().size(), 2u);
  EXPECT_EQ(t.checks()[0].episode, 0);
  EXPECT_GT(t.checks()[0].score, t.checks()[1].score);
  EXPECT_EQ(t.bestEpisode(), 0);
  EXPECT_EQ(t.policy().table.values(), t.initialTable().values());
  // Without the initial check the trained (worse) table is all keep-best has; the
  // starting table's check is still on record (the learning's share), not a candidate.
  c.check.initial = false;
  Trainer u(c, paperModel());
  u.run(c.episodes);
  ASSERT_EQ(u.checks().size(), 2u);
  ASSERT_NE(u.startCheck(), nullptr);
  EXPECT_EQ(u.startCheck()->score, t.checks()[0].score);
  EXPECT_EQ(u.bestEpisode(), 300);
  EXPECT_NE(u.policy().table.values(), u.initialTable().values());
}

TEST(Trainer, RandomizedTrainingIsDeterministic) {
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 400;
  c.max_steps = 60;
  c.axes[0] = {8, 0.1, 1.2, {}};
  c.axes[1] = {8, 0.05, 1.2, {}};
  c.check = {200, 10, {4.0, 8.5}, true, 10};
  c.randomize = specFromYaml(
      "model: {ankle.damping: {scale: [0.5, 2]}}\nsensor_noise: {omega: [0, 0.05]}\n"
      "torque_noise: [0, 0.3]\ndelay: [0, 0.01]\nlag: [0, 0.01]\npush: {probability: 0.3, impulse: [0, 0.5]}\n");
  c.estimator.kind = EstimatorKind::kKalman;
  c.interpolate = true;
  c.previous_command_edges = {-0.75, 0.75};
  c.reward.torque_rate_cost = 0.01;
  c.seed = 4;
  auto bytes = [&](const TrainConfig& cfg) {
    Trainer t(cfg, paperModel());
    t.run(cfg.episodes);
    return encodePolicy(t.policy());
  };
  const std::string a = bytes(c), b = bytes(c);
  EXPECT_EQ(a, b);
  TrainConfig other = c;
  other.seed = 5;
  EXPECT_NE(bytes(other), a);
}

TEST(Trainer, LqrPriorMakesTheUntrainedTableBalance) {
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 1;
  c.prior = Prior::kLqr;
  c.interpolate = true;
  c.check.every = 0;
  c.check.keep_best = false;
  Trainer t(c, paperModel());
  // No learning at all: the prior's greedy policy (quantized discounted LQR).
  EpisodeDraw d;
  d.plant_model = paperModel();
  const long steps = t.greedyEpisode(d, 8.5, State4(0.03, -0.02, 0, 0), Rng(1));
  EXPECT_EQ(steps, c.max_steps);
  TrainConfig none = c;
  none.prior = Prior::kNone;
  Trainer t0(none, paperModel());
  EXPECT_LT(t0.greedyEpisode(d, 8.5, State4(0.03, -0.02, 0, 0), Rng(1)), 20);
}

// learning.prior_gain: lag_margin raises each mass bin's rate cost until its prior's
// gain has, on the linearized twin at the bin's mass, at least the lag margin of the
// mid-mass design there; per_bin's heavy bin has less (why the policy's torque response
// was one level below LQR's, docs/learn.md); mid_mass gives every bin the mid-mass gain.
// Printed too: the margins at the bin's edges (clipped to the training mass range).
// A model where raising the rate cost cannot reach the margin (the default config's
// 4–8.5 kg range on the DFKI pendulum, whose links weigh about 0.5 kg): that bin falls
// back to the mid-mass design, which has the margin by definition, instead of refusing
// to train; the other bins keep their own design, and the prior is still built.
TEST(Trainer, LagMarginFallsBackToTheMidMassDesignWhereNoRateCostReachesIt) {
  const BipedModel dfki = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/dfki_c1.yaml");
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 1;
  c.adapt_to_model = false;  // the paper's mass range on a robot it does not fit
  const std::vector<PriorBinDesign> bins = priorDesign(c, dfki);
  ASSERT_EQ(bins.size(), 3u);
  int fallbacks = 0;
  for (const PriorBinDesign& b : bins) {
    if (!b.mid_mass_fallback) continue;
    ++fallbacks;
    EXPECT_DOUBLE_EQ(b.design_mass, 6.25);
    EXPECT_DOUBLE_EQ(b.rate_factor, 1.0);
    EXPECT_EQ(b.gain, bins[1].gain);  // the 6.25 kg bin's own design = the mid-mass design
  }
  EXPECT_GE(fallbacks, 1);
  EXPECT_FALSE(bins[1].mid_mass_fallback);
  Trainer t(c, dfki);
  t.run(1);
  EXPECT_EQ(t.episode(), 1);
  // On the paper model no bin falls back (the default policy's design).
  for (const PriorBinDesign& b : priorDesign(c, paperModel())) EXPECT_FALSE(b.mid_mass_fallback);
}

TEST(Trainer, LagMarginPriorKeepsTheMidMassGainsLagMarginInEveryBin) {
  const BipedModel model = paperModel();
  auto linAt = [&](double mass) { return designLinearization(model, mass); };
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 1;
  EXPECT_EQ(c.prior_gain, PriorGain::kLagMargin);  // the default
  const double dt = model.control_dt;
  c.prior_gain = PriorGain::kPerBin;
  const std::vector<PriorBinDesign> per_bin = priorDesign(c, model);
  c.prior_gain = PriorGain::kLagMargin;
  const std::vector<PriorBinDesign> margin = priorDesign(c, model);
  c.prior_gain = PriorGain::kMidMass;
  const std::vector<PriorBinDesign> mid = priorDesign(c, model);
  ASSERT_EQ(per_bin.size(), 3u);
  ASSERT_EQ(margin.size(), 3u);
  ASSERT_EQ(mid.size(), 3u);
  const Eigen::Matrix<double, 2, 4> K_mid = per_bin[1].gain;  // the 6.25 kg bin = the mid mass
  EXPECT_DOUBLE_EQ(per_bin[1].mass, 6.25);
  const std::vector<std::vector<double>> served = {{4.0, 4.25, 5.25}, {5.25, 6.25, 7.25}, {7.25, 8.25, 8.5}};
  for (size_t b = 0; b < 3; ++b) {
    EXPECT_EQ(mid[b].gain, K_mid);
    EXPECT_GE(margin[b].rate_factor, 1.0);
    for (double m : served[b]) {
      const LinearModel lin = linAt(m);
      const double need = lagMargin(lin, K_mid, dt);
      const double got = lagMargin(lin, margin[b].gain, dt);
      const double had = lagMargin(lin, per_bin[b].gain, dt);
      std::printf("bin %.2f kg at %.2f kg: factor %.4g, lag margin %.2f ms (per_bin %.2f, mid-mass gain %.2f); "
                  "radius %.4f (per_bin %.4f, mid %.4f)\n",
                  margin[b].mass, m, margin[b].rate_factor, 1e3 * got, 1e3 * had, 1e3 * need,
                  closedLoopRadius(lin, margin[b].gain, dt, {}), closedLoopRadius(lin, per_bin[b].gain, dt, {}),
                  closedLoopRadius(lin, K_mid, dt, {}));
      if (m == margin[b].mass) EXPECT_GE(got, need - 1e-6) << margin[b].mass << " kg bin";
      if (m == margin[b].mass && margin[b].rate_factor > 1.0) EXPECT_LT(got, need + 1e-4);  // the least that does
    }
  }
  // The rule is not idle: the heavy bin's own design has less margin at 8.5 kg.
  EXPECT_LT(lagMargin(linAt(8.5), per_bin[2].gain, dt), lagMargin(linAt(8.5), K_mid, dt) - 1e-3);
  EXPECT_GT(margin[2].rate_factor, 1.0);
  EXPECT_EQ(margin[1].rate_factor, 1.0);
  EXPECT_EQ(margin[1].gain, K_mid);
}

TEST(Trainer, GreedyCheckAmplitudeIsTheEvaluatorsLimitCycle) {
  // The check's residual amplitude is what evaluate reports for the same table, start
  // and plant; with amplitude_weight the score pays for it.
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 1;
  c.prior = Prior::kLqr;
  c.interpolate = true;
  c.estimator = EstimatorSpec{};  // the evaluator below runs the bare table
  c.check.every = 0;
  c.check.keep_best = false;
  Trainer t(c, paperModel());
  EvalSpec spec = t.checkSpec(8.5);
  spec.episodes = 5;
  const auto table = std::make_shared<const QTable>(t.table());
  const EvalResult r = evaluateController(paperModel(), QPolicyController(table, "q-policy", c.parabolic_readout), spec);
  EpisodeDraw d;
  d.plant_model = paperModel();
  int compared = 0;
  for (long i = 0; i < spec.episodes; ++i) {
    double amp = -1.0;
    const long steps = t.greedyEpisode(d, 8.5, evaluationStart(spec, i), Rng(1), &amp);
    const EpisodeOutcome& o = r.outcomes[i];
    EXPECT_EQ(steps >= c.max_steps, o.success) << i;
    if (!o.success) continue;
    EXPECT_NEAR(amp, std::max(o.amplitude_theta1, o.amplitude_theta2), 1e-12) << i;
    EXPECT_GT(amp, 0.0);
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

TEST(Trainer, AnUnreadableCheckpointIsAnErrorNotARestart) {
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 20;
  c.max_steps = 20;
  c.check.every = 0;
  c.check.keep_best = false;
  const std::string ck = tempPath("unreadable_checkpoint");
  std::filesystem::create_directories(ck);  // exists, but no file can be read from it
  MultiTrainOptions o;
  o.resume = true;
  o.checkpoint_path = [&](size_t) { return ck; };
  EXPECT_THROW(trainSeeds(c, paperModel(), {1}, o), InputError);
  std::filesystem::remove_all(ck);
  // A garbage file is refused too.
  writeText(ck, "not a checkpoint");
  EXPECT_THROW(trainSeeds(c, paperModel(), {1}, o), InputError);
  std::filesystem::remove(ck);
  // Absent: a fresh start.
  EXPECT_NO_THROW(trainSeeds(c, paperModel(), {1}, o));
}

}  // namespace
}  // namespace biped::learn
