#include "biped/model/model_yaml.h"

#include <gtest/gtest.h>

#include <cmath>

#include "biped/core/error.h"
#include "biped/model/mass_schedule.h"

namespace biped {
namespace {

const char* kSmall = R"(
shank: {length: 0.2, mass: 0.5}
trunk: {length: 0.3, mass: 2.0, com: 0.1, inertia: 0.01}
ankle: {stiffness: 1.5, damping: 0.1, torque_limit: 5}
)";

std::string errorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parseModel(text, "m.yaml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelYaml, ReadsFieldsAndDefaults) {
  BipedModel m = parseModel(kSmall, "m.yaml");
  EXPECT_DOUBLE_EQ(m.gravity, 9.81);
  EXPECT_DOUBLE_EQ(m.shank.com, 0.2);  // default: the link length
  EXPECT_DOUBLE_EQ(m.trunk.com, 0.1);
  EXPECT_DOUBLE_EQ(m.ankle.stiffness, 1.5);
  EXPECT_DOUBLE_EQ(m.knee.torque_limit, 0.0);
  EXPECT_DOUBLE_EQ(m.phase.trunk_mass_single_support, 2.0);
}

TEST(ModelYaml, PaperModelHasThePapersValues) {
  BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  EXPECT_DOUBLE_EQ(m.shank.length, 0.2);
  EXPECT_DOUBLE_EQ(m.trunk.length, 0.2);
  EXPECT_DOUBLE_EQ(m.shank.mass, 0.5);
  EXPECT_DOUBLE_EQ(m.phase.trunk_mass_double_support, 4.0);
  EXPECT_DOUBLE_EQ(m.phase.trunk_mass_single_support, 8.5);
  EXPECT_DOUBLE_EQ(m.ankle.stiffness, 0.01);
  EXPECT_DOUBLE_EQ(m.ankle.damping, 0.001);
  EXPECT_DOUBLE_EQ(m.ankle.torque_limit, 10.0);
  EXPECT_DOUBLE_EQ(m.knee.torque_limit, 0.0);
  EXPECT_DOUBLE_EQ(m.control_dt, 0.02);
}

TEST(ModelYaml, SetOverridesAField) {
  BipedModel m = parseModel(kSmall, "m.yaml", {"ankle.stiffness=2.5", "knee.damping=0.03"});
  EXPECT_DOUBLE_EQ(m.ankle.stiffness, 2.5);
  EXPECT_DOUBLE_EQ(m.knee.damping, 0.03);
}

TEST(ModelYaml, RoundTripsThroughItsOwnWriter) {
  BipedModel m = parseModel(kSmall, "m.yaml", {"knee.armature=0.002", "phase.schedule=state"});
  BipedModel back = parseModel(modelToYaml(m), "back.yaml");
  EXPECT_TRUE(differingFields(m, back).empty());
  EXPECT_EQ(modelHash(m), modelHash(back));
  EXPECT_EQ(back.phase.schedule, ScheduleKind::kState);
  // A torque gain is written only where it is not 1, so models without one keep their text.
  EXPECT_EQ(modelToYaml(m).find("torque_gain"), std::string::npos);
  m.knee.torque_gain = 0.85;
  const BipedModel gained = parseModel(modelToYaml(m), "gained.yaml");
  EXPECT_EQ(gained.knee.torque_gain, 0.85);
  EXPECT_EQ(gained.ankle.torque_gain, 1.0);
  EXPECT_NE(errorOf(kSmall, {"knee.torque_gain=0"}).find("knee.torque_gain"), std::string::npos);
}

TEST(ModelYaml, ErrorsNameFileLineAndKey) {
  EXPECT_NE(errorOf(std::string(kSmall) + "ankel: {stiffness: 1}\n").find("unknown key 'ankel' (did you mean 'ankle'?)"), std::string::npos);
  EXPECT_NE(errorOf(kSmall, {"ankle.stifness=3"}).find("unknown key 'ankle.stifness' (did you mean 'ankle.stiffness'?)"), std::string::npos);
  const std::string neg = errorOf("shank: {length: 0.2, mass: -1}\ntrunk: {length: 0.2, mass: 1}\nankle: {}\n");
  EXPECT_NE(neg.find("m.yaml:1: key 'shank.mass'"), std::string::npos) << neg;
  const std::string typ = errorOf("shank: {length: abc, mass: 1}\ntrunk: {length: 0.2, mass: 1}\nankle: {}\n");
  EXPECT_NE(typ.find("key 'shank.length': expected a number, got 'abc'"), std::string::npos) << typ;
  EXPECT_NE(errorOf("trunk: {length: 0.2, mass: 1}\nankle: {}\n").find("key 'shank': missing"), std::string::npos);
  EXPECT_NE(errorOf("shank: [1, 2\n").find("m.yaml:"), std::string::npos);
  EXPECT_NE(errorOf(kSmall, {"ankle.damping=-0.1"}).find("out of range"), std::string::npos);
  EXPECT_NE(errorOf(kSmall, {"ankle.damping=.nan"}).find("finite"), std::string::npos);
}

TEST(MassSchedule, TimeRampIsSmoothAndLandsOnTheMasses) {
  BipedModel m = parseModel(kSmall, "m.yaml",
                            {"phase.trunk_mass_double_support=4", "phase.trunk_mass_single_support=8.5",
                             "phase.schedule=time",
                             "phase.transitions=[{start: 1, duration: 0.5, to: single}, {start: 3, duration: 0.5, to: double}]"});
  MassSchedule s = MassSchedule::fromModel(m);
  EXPECT_DOUBLE_EQ(s.massAt(0.0, 0, 0), 4.0);
  EXPECT_DOUBLE_EQ(s.massAt(1.25, 0, 0), 6.25);  // smoothstep midpoint
  EXPECT_DOUBLE_EQ(s.massAt(2.0, 0, 0), 8.5);
  EXPECT_DOUBLE_EQ(s.massAt(3.5, 0, 0), 4.0);
  // Zero slope at the ends of the ramp.
  EXPECT_NEAR(s.massAt(1.0 + 1e-4, 0, 0) - 4.0, 0.0, 1e-6);
}

TEST(ModelYaml, PhaseTransitionsMustAlternateAsInScenarioFiles) {
  const std::vector<std::string> base = {"phase.trunk_mass_double_support=4",
                                         "phase.trunk_mass_single_support=8.5", "phase.schedule=time"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> v = base;
    v.insert(v.end(), extra.begin(), extra.end());
    return errorOf(kSmall, v);
  };
  const std::string e = with({"phase.start=single", "phase.transitions=[{start: 1, to: single}]"});
  EXPECT_NE(e.find("already in single support"), std::string::npos) << e;
  EXPECT_NE(e.find("m.yaml"), std::string::npos) << e;
  EXPECT_NE(with({"phase.transitions=[{start: 1, to: single}, {start: 2, to: single}]"})
                .find("phases must alternate"),
            std::string::npos);
  EXPECT_EQ(with({"phase.start=single", "phase.transitions=[{start: 1, to: double}]"}), "");
}

TEST(MassSchedule, ARampStartsFromTheMassCarriedSoItNeverJumps) {
  // Built in code (files refuse it): single support, then a second "to single".
  BipedModel m = parseModel(kSmall, "m.yaml",
                            {"phase.trunk_mass_double_support=4", "phase.trunk_mass_single_support=8.5"});
  m.phase.schedule = ScheduleKind::kTime;
  m.phase.start_in_single = true;
  m.phase.transitions = {{1.0, 0.5, true}};
  const MassSchedule s = MassSchedule::fromModel(m);
  double worst = 0;
  for (double t = 0; t < 2.0; t += 0.001) worst = std::max(worst, std::fabs(s.massAt(t + 0.001, 0, 0) - s.massAt(t, 0, 0)));
  EXPECT_LT(worst, 0.05);  // before the fix the ramp started from 4 kg: a 4.5 kg jump at t = 1
  EXPECT_DOUBLE_EQ(s.massAt(1.25, 0, 0), 8.5);
}

TEST(ModelValidate, AModelBuiltInCodeMeetsTheFileRules) {
  BipedModel m = parseModel(kSmall, "m.yaml");
  EXPECT_NO_THROW(m.validate());
  auto error = [](BipedModel x) {
    try {
      x.validate("robot");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BipedModel bad = m;
  bad.ankle.damping = -0.1;
  EXPECT_EQ(error(bad), "robot: key 'ankle.damping': must be >= 0 N m s/rad");
  bad = m;
  bad.trunk.mass = 0;
  EXPECT_NE(error(bad).find("trunk.mass"), std::string::npos);
  bad = m;
  bad.knee.coulomb_velocity = NAN;
  EXPECT_NE(error(bad).find("knee.coulomb_velocity"), std::string::npos);
  bad = m;
  bad.phase.schedule = ScheduleKind::kTime;
  bad.phase.transitions = {{1.0, 0.5, true}, {2.0, 0.5, true}};
  EXPECT_NE(error(bad).find("alternate"), std::string::npos);
}

TEST(MassSchedule, StateShareFollowsTheBodyPosition) {
  MassSchedule s = MassSchedule::stateShare(4.0, 8.5, 0.3, 0.2, 0.2, RampProfile::kLinear);
  EXPECT_DOUBLE_EQ(s.massAt(0, 0, 0), 8.5);  // body over the stance foot
  // Body midway to the other foot (x_b = -0.15 m): double support.
  const double th = std::asin(-0.15 / 0.4);
  EXPECT_NEAR(s.massAt(0, th, th), 4.0, 1e-12);
}

}  // namespace
}  // namespace biped
