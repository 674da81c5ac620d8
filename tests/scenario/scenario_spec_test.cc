// Scenario files: every shipped one loads, and bad input is refused with one line
// naming file:line and key (with a suggestion for misspelt keys).
#include <gtest/gtest.h>

#include <string>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::scenario {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioSpec, EveryShippedScenarioLoads) {
  const BipedModel model = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  for (const char* name : {"dsp_to_ssp", "ssp_to_dsp", "walking_cycle", "push_recovery",
                           "noisy_sensors", "model_mismatch"}) {
    const std::string path = std::string(BIPED_SOURCE_DIR) + "/models/scenarios/" + name + ".yaml";
    ScenarioSpec s = loadScenario(path);
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.duration, 0);
    EXPECT_NO_THROW(s.plantModel(model)) << name;
  }
  // The contents the issue asks for.
  const ScenarioSpec d = loadScenario(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/dsp_to_ssp.yaml");
  const MassSchedule m = d.phase.schedule(model);
  EXPECT_DOUBLE_EQ(m.massAt(0.0, 0, 0), 4.0);
  EXPECT_DOUBLE_EQ(m.massAt(d.phase.transitions[0].start + 0.5, 0, 0), 8.5);
  EXPECT_DOUBLE_EQ(d.phase.transitions[0].duration, 0.5);
  const ScenarioSpec w = loadScenario(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/walking_cycle.yaml");
  EXPECT_GE(w.phase.transitions.size(), 6u);
}

TEST(ScenarioSpec, ReadsEverySection) {
  const ScenarioSpec s = parseScenario(R"(
name: all
duration: 3
dt: 0.01
initial: [0.01, -0.02, 0.1, 0.2]
phase: {schedule: state, step_length: 0.25, profile: linear}
pushes:
  - {time: 1.0, duration: 0.2, impulse: 0.5}
  - {time: 2.0, duration: 0.05, force: -3}
  - {time: 2.5, duration: 0.04, torque: [1.5, 0]}
sensor_noise: {theta1: 0.001, omega2: 0.05}
actuation: {delay_steps: 2, lag: 0.01, torque_noise: 0.1}
mismatch:
  - {field: ankle.damping, scale: 2}
  - {field: trunk.com, value: 0.21}
randomize: {initial: [0.01, 0.01, 0, 0], push_time: 0.1}
failure: {theta1: 0.3, theta2: 0.2}
)",
                                       "all.yaml");
  EXPECT_DOUBLE_EQ(*s.dt, 0.01);
  EXPECT_EQ(s.phase.kind, PhaseSpec::Kind::kState);
  ASSERT_EQ(s.pushes.size(), 3u);
  EXPECT_DOUBLE_EQ(s.pushes[0].force, 2.5);  // 0.5 N s over 0.2 s
  EXPECT_DOUBLE_EQ(s.pushes[1].force, -3.0);
  EXPECT_TRUE(s.pushes[2].is_torque);
  EXPECT_DOUBLE_EQ(s.sensor_noise.sigma[0], 0.001);
  EXPECT_DOUBLE_EQ(s.sensor_noise.sigma[3], 0.05);
  EXPECT_EQ(s.actuation.delay_steps, 2);
  ASSERT_EQ(s.mismatch.size(), 2u);
  EXPECT_TRUE(s.mismatch[0].is_scale);
  EXPECT_FALSE(s.mismatch[1].is_scale);
  EXPECT_DOUBLE_EQ(s.bounds.theta1, 0.3);
}

TEST(ScenarioSpec, UnknownKeysAreRefusedWithASuggestionAndTheLine) {
  std::string e = errorOf("name: x\ndurration: 3\n");
  EXPECT_NE(e.find("s.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'durration'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'duration'"), std::string::npos) << e;

  e = errorOf("pushes:\n  - {time: 1, duration: 0.1, forse: 2}\n");
  EXPECT_NE(e.find("s.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("pushes[0].forse"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'pushes[0].force'"), std::string::npos) << e;

  e = errorOf("sensor_noise: {omega_1: 0.1}\n");
  EXPECT_NE(e.find("did you mean 'sensor_noise.omega1'"), std::string::npos) << e;
}

TEST(ScenarioSpec, BadValuesNameFileLineAndKey) {
  std::string e = errorOf("duration: -1\n");
  EXPECT_NE(e.find("s.yaml:1: key 'duration'"), std::string::npos) << e;

  e = errorOf("pushes:\n  - {time: 1, duration: 0.1}\n");
  EXPECT_NE(e.find("exactly one of force"), std::string::npos) << e;
  e = errorOf("pushes:\n  - {time: 1, force: 2, torque: [1, 0]}\n");
  EXPECT_NE(e.find("exactly one of force"), std::string::npos) << e;
  e = errorOf("duration: 2\npushes:\n  - {time: 3, force: 2}\n");
  EXPECT_NE(e.find("s.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("after the scenario ends"), std::string::npos) << e;

  e = errorOf("mismatch:\n  - {field: ankle.dampin, scale: 2}\n");
  EXPECT_NE(e.find("s.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'ankle.damping'"), std::string::npos) << e;
  e = errorOf("mismatch:\n  - {field: ankle.damping, scale: 2, value: 1}\n");
  EXPECT_NE(e.find("exactly one of value or scale"), std::string::npos) << e;

  e = errorOf("phase:\n  schedule: time\n  transitions:\n    - {start: 1, to: single}\n    - {start: 2, to: single}\n");
  EXPECT_NE(e.find("s.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("phases must alternate"), std::string::npos) << e;
  e = errorOf("phase: {schedule: time}\n");
  EXPECT_NE(e.find("needs at least one transition"), std::string::npos) << e;
  e = errorOf("phase: {schedule: walk}\n");
  EXPECT_NE(e.find("expected one of {model, constant, time, state}"), std::string::npos) << e;

  e = errorOf("actuation: {delay: 0.01, delay_steps: 1}\n");
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  e = errorOf("initial: [0, 0, 0]\n");
  EXPECT_NE(e.find("key 'initial'"), std::string::npos) << e;
  e = errorOf("sensor_noise: {theta1: -0.1}\n");
  EXPECT_NE(e.find("sensor_noise.theta1"), std::string::npos) << e;
}

TEST(ScenarioSpec, AMismatchThatMakesAnInvalidPlantNamesTheScenarioLine) {
  const BipedModel model = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  const ScenarioSpec s = parseScenario("name: x\nmismatch:\n  - {field: trunk.mass, value: -2}\n", "m.yaml");
  try {
    s.plantModel(model);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("m.yaml:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("trunk.mass"), std::string::npos) << msg;
  }
}

TEST(ScenarioSpec, ASpecChangedInCodeIsValidatedByTheRunnerToo) {
  ScenarioSpec s = parseScenario("name: t\nduration: 1.0\nphase: {schedule: constant}\n", "t.yaml");
  EXPECT_NO_THROW(s.validate());
  s.actuation.lag = -0.01;
  try {
    s.validate();
    FAIL() << "accepted a negative lag";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.yaml: key 'actuation.lag': must be >= 0 s");
  }
  s.actuation.lag = 0;
  s.bounds.theta2 = 0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(ScenarioSpec, SetOverridesApply) {
  const ScenarioSpec s =
      parseScenario("duration: 5\n", "s.yaml", {"duration=2.5", "actuation.lag=0.01"});
  EXPECT_DOUBLE_EQ(s.duration, 2.5);
  EXPECT_DOUBLE_EQ(s.actuation.lag, 0.01);
}

}  // namespace
}  // namespace biped::scenario
