// The twin's own pieces: its inlined sin/cos against libm, and the checks that keep
// ceil(dt / substep) defined.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/simbody_plant.h"
#include "plant/fast_trig.h"

namespace biped {
namespace {

TEST(FastTrig, WithinTwoTenthsOfAFemtoOfLibm) {
  std::mt19937_64 rng(3);
  double worst = 0;
  for (double scale : {1e-9, 1e-3, 0.8, 3.2, 40.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> u(-scale, scale);
    for (int i = 0; i < 200000; ++i) {
      const double x = u(rng);
      double s, c;
      trig::sinCos(x, &s, &c);
      worst = std::max({worst, std::fabs(s - std::sin(x)), std::fabs(c - std::cos(x))});
    }
  }
  EXPECT_LT(worst, 2e-16);
  // Quadrant edges and special values.
  for (double x : {0.0, -0.0, M_PI / 4, M_PI / 2, M_PI, 1.5 * M_PI, -M_PI / 2, 1e5, -1e5}) {
    double s, c;
    trig::sinCos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 2e-16) << x;
    EXPECT_NEAR(c, std::cos(x), 2e-16) << x;
  }
  double s, c;
  trig::sinCos(1e7 + 0.3, &s, &c);  // beyond the fast range: libm
  EXPECT_EQ(s, std::sin(1e7 + 0.3));
  trig::sinCos(NAN, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(TwinSubstep, ZeroNegativeOrNonFiniteSubstepIsRefused) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  for (double bad : {0.0, -0.001, double(NAN), double(INFINITY)}) {
    PlantOptions o;
    o.substep = bad;
    EXPECT_THROW(AnalyticPlant(m, o), InputError) << bad;
  }
  AnalyticPlant p(m);
  for (double bad : {0.0, -0.02, double(NAN), double(INFINITY)}) EXPECT_THROW(p.step(Torque2::Zero(), bad), InputError) << bad;
  PlantOptions tiny;
  tiny.substep = 1e-12;
  AnalyticPlant q(m, tiny);
  EXPECT_THROW(q.step(Torque2::Zero(), 0.02), InputError);  // 2e10 substeps: refused, not looped
  tiny.integrator = "rkm";  // the twin's RK4 at `substep`
  AnalyticPlant r(m, tiny);
  EXPECT_THROW(r.step(Torque2::Zero(), 0.02), InputError);
  EXPECT_NO_THROW(p.step(Torque2::Zero(), 0.02));
  EXPECT_DOUBLE_EQ(p.time(), 0.02);
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

const char* const kRichModel = R"(
shank: {length: 0.25, mass: 0.8, com: 0.12, inertia: 0.004}
trunk: {length: 0.3, mass: 3.0, com: 0.18, inertia: 0.02}
ankle: {stiffness: 2.0, damping: 0.05, coulomb: 0.05, armature: 0.001, torque_limit: 10}
knee: {stiffness: 1.0, damping: 0.03, coulomb: 0.02, armature: 0.0005, torque_limit: 5}
phase: {trunk_mass_double_support: 2.0, trunk_mass_single_support: 3.0, schedule: time,
        transitions: [{start: 0.1, duration: 0.2, to: single}]}
)";

std::vector<State4> run(Plant& p, bool with_energy) {
  std::vector<State4> out;
  p.reset(0, State4(0.05, -0.04, 0.3, -0.2));
  for (int k = 0; k < 25; ++k) {
    if (with_energy) p.energy();
    p.step(Torque2(std::sin(0.9 * k), 0.5 * std::cos(0.4 * k)), 0.02);
    out.push_back(p.state());
  }
  return out;
}

TEST(SimbodySystems, PooledSystemsGiveTheSameBitsAsFreshOnes) {
  // vern7 hands finished systems to a per-thread pool and takes them back for the same
  // (model, mass): a plant on reused systems (after other plants and energy() calls on
  // them) must step exactly like one on systems built fresh (on a new thread).
  const BipedModel paper =
      loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml",
                {"phase.schedule=time", "phase.transitions=[{start: 0.1, duration: 0.2, to: single}]"});
  for (const BipedModel& m : {parseModel(kRichModel, "rich.yaml"), paper}) {
    std::vector<State4> fresh;
    std::thread([&] {
      SimbodyPlant p(m);
      fresh = run(p, false);
    }).join();
    {
      SimbodyPlant warm(m);
      run(warm, true);
    }
    SimbodyPlant reused(m);
    EXPECT_EQ(run(reused, false), fresh);
    EXPECT_EQ(reused.systemsBuilt(), 0);  // every mass of the ramp came from the pool
    EXPECT_GT(reused.massChanges(), 5);
    SimbodyPlant again(m);
    EXPECT_EQ(run(again, true), fresh);  // energy() between steps changes nothing
  }
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

// Steps `m` 50 control steps on the fast derivative (vern7, tight) and on Simbody's
// RKM through realize(Acceleration) (tight), under switching torques and a push;
// returns the largest angle or rate difference, and the two energies at the end.
double fastAgainstRkm(const BipedModel& m, double* energy_fast, double* energy_rkm) {
  PlantOptions fast, ref;
  fast.accuracy = 1e-12;
  ref.integrator = "rkm";
  ref.accuracy = 1e-12;
  SimbodyPlant a(m, fast), b(m, ref);
  a.reset(0, State4(0.2, -0.1, 0.5, -1.0));
  b.reset(0, State4(0.2, -0.1, 0.5, -1.0));
  double worst = 0;
  for (int k = 0; k < 50; ++k) {
    const double push = (k >= 10 && k < 14) ? 15.0 : 0.0;
    a.setBodyForce(push);
    b.setBodyForce(push);
    const Torque2 tau(3 * std::sin(0.5 * k), -2 * std::cos(0.3 * k));
    a.step(tau, 0.02);
    b.step(tau, 0.02);
    worst = std::max(worst, (a.state() - b.state()).cwiseAbs().maxCoeff());
  }
  *energy_fast = a.energy();
  *energy_rkm = b.energy();
  return worst;
}

TEST(SimbodyFastDerivative, StepsLikeSimbodysOwnRealizeAcceleration) {
  // vern7 evaluates u̇ as M⁻¹ (f − c) from Simbody's inverse dynamics and M;
  // RKM goes through realize(Acceleration). Both tight: they must follow the same
  // motion (every force term: springs, dampers, friction, torques, a push).
  const BipedModel m = parseModel(R"(
shank: {length: 0.25, mass: 0.8, com: 0.12, inertia: 0.004}
trunk: {length: 0.3, mass: 3.0, com: 0.18, inertia: 0.02}
ankle: {stiffness: 2.0, damping: 0.05, coulomb: 0.05, armature: 0.001, torque_limit: 10}
knee: {stiffness: 1.0, damping: 0.03, coulomb: 0.02, torque_limit: 5}
)", "unconstrained.yaml");
  double e_fast, e_rkm;
  EXPECT_LT(fastAgainstRkm(m, &e_fast, &e_rkm), 1e-9);
  EXPECT_NEAR(e_fast, e_rkm, 1e-9);
}

TEST(SimbodyFastDerivative, KneeRotorReducedExactlyLikeSimbodysConstrainedDynamics) {
  // With knee armature Simbody has a rotor coupled to the knee angle: RKM integrates
  // the three bodies with the coupling constraint (realize(Acceleration), projection);
  // vern7 the two-coordinate reduction Jᵀ M J u̇ = Jᵀ (f − c). Same motion, same energy
  // (the rotor's ½ a q̇_knee² included).
  const BipedModel m = parseModel(R"(
shank: {length: 0.25, mass: 0.8, com: 0.12, inertia: 0.004}
trunk: {length: 0.3, mass: 3.0, com: 0.18, inertia: 0.02}
ankle: {stiffness: 2.0, damping: 0.05, coulomb: 0.05, armature: 0.001, torque_limit: 10}
knee: {stiffness: 1.0, damping: 0.03, coulomb: 0.02, armature: 0.004, torque_limit: 5}
)", "rotor.yaml");
  double e_fast, e_rkm;
  EXPECT_LT(fastAgainstRkm(m, &e_fast, &e_rkm), 1e-9);
  EXPECT_NEAR(e_fast, e_rkm, 1e-9);
  // The rotor matters: without it the motion differs by far more than the tolerance.
  BipedModel no_rotor = m;
  no_rotor.knee.armature = 0;
  PlantOptions fast;
  fast.accuracy = 1e-12;
  SimbodyPlant with(m, fast), without(no_rotor, fast);
  with.reset(0, State4(0.2, -0.1, 0.5, -1.0));
  without.reset(0, State4(0.2, -0.1, 0.5, -1.0));
  for (int k = 0; k < 50; ++k) {
    with.step(Torque2(0, 2), 0.02);
    without.step(Torque2(0, 2), 0.02);
  }
  EXPECT_GT((with.state() - without.state()).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace biped
