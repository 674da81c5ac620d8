// Closed-loop checks of the two plants under LQR: the Simbody plant and the twin agree
// while balanced through a trunk-mass ramp, and an episode does not depend on the
// episodes run before it on the same plant. Small inline models; no output snapshots.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/control/lqr.h"
#include "biped/control/trajectory.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/simbody_plant.h"

namespace biped {
namespace {

BipedModel paperModel(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

TEST(PlantAgreement, LqrBalancedWithRampFor2s) {
  // Damping, springs, Coulomb friction and a 4 → 8.5 kg trunk ramp.
  BipedModel m = paperModel({"ankle.stiffness=0.5", "ankle.damping=0.05", "ankle.coulomb=0.05",
                             "knee.stiffness=0.3", "knee.damping=0.02", "knee.coulomb=0.01",
                             "phase.schedule=time",
                             "phase.transitions=[{start: 0.4, duration: 0.5, to: single}]"});
  LqrController lqr = LqrController::design(m, 6.25, 0.02);
  PlantOptions twin;
  twin.substep = 2.5e-4;
  PlantOptions ref;
  ref.accuracy = 1e-10;
  AnalyticPlant a(m, twin);
  SimbodyPlant s(m, ref);
  const State4 x0(0.04, -0.03, 0.1, 0.0);
  Trajectory ta = rollout(a, lqr, x0, 2.0, 0.02);
  Trajectory ts = rollout(s, lqr, x0, 2.0, 0.02);
  ASSERT_EQ(ta.samples.size(), ts.samples.size());
  double worst = 0;
  for (size_t i = 0; i < ta.samples.size(); ++i) {
    worst = std::max(worst, (ta.samples[i].x.head<2>() - ts.samples[i].x.head<2>()).cwiseAbs().maxCoeff());
    EXPECT_DOUBLE_EQ(ta.samples[i].trunk_mass, ts.samples[i].trunk_mass);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(s.massChanges(), 10);  // the ramp really changed Simbody's mass properties
  EXPECT_DOUBLE_EQ(s.trunkMass(), 8.5);
}

TEST(PlantReset, AnEpisodeDoesNotDependOnTheEpisodesBeforeIt) {
  // Evaluations reuse one plant per thread; an episode's result must not depend on which
  // episodes ran on it before (else results would depend on the thread count).
  BipedModel m = paperModel({"ankle.coulomb=0.02"});
  LqrController lqr = LqrController::design(m, 6.25, 0.02);
  for (PlantKind kind : {PlantKind::kSimbody, PlantKind::kAnalytic}) {
    auto used = makePlant(kind, m);
    used->setSchedule(MassSchedule::constant(4.0));
    rollout(*used, lqr, State4(0.01, 0.02, 0, 0), 1.0, 0.02);        // another mass
    used->setSchedule(MassSchedule::fromModel(m));
    rollout(*used, lqr, State4(0.08, -0.06, 0.4, -0.3), 3.0, 0.02);  // same mass, other motion
    auto fresh = makePlant(kind, m);
    const State4 x0(0.03, -0.02, 0.1, 0.05);
    const Trajectory a = rollout(*used, lqr, x0, 2.0, 0.02);
    const Trajectory b = rollout(*fresh, lqr, x0, 2.0, 0.02);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (size_t i = 0; i < a.samples.size(); ++i)
      ASSERT_EQ(a.samples[i].x, b.samples[i].x) << plantKindName(kind) << " sample " << i;
  }
}

TEST(Rollout, EveryRowCarriesTheScheduleMassTheLastIncluded) {
  // A run that ends inside a 4 → 8.5 kg ramp: the last row's mass is the schedule's at
  // its own time, not the one the plant held over the last step.
  BipedModel m = paperModel({"phase.schedule=time",
                             "phase.transitions=[{start: 0.2, duration: 0.5, to: single}]"});
  const LqrController lqr = LqrController::design(m, 6.25, 0.02);
  LqrController ctl = lqr;
  AnalyticPlant a(m);
  const Trajectory t = rollout(a, ctl, State4(0.01, 0.0, 0.0, 0.0), 0.5, 0.02);
  for (const auto& row : t.samples)
    EXPECT_DOUBLE_EQ(row.trunk_mass, a.schedule().massAt(row.t, row.x[0], row.x[1])) << row.t;
  EXPECT_GT(t.samples.back().trunk_mass, t.samples[t.samples.size() - 2].trunk_mass);
}

}  // namespace
}  // namespace biped
