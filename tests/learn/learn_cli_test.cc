// biped train / evaluate / simulate --controller POLICY as a user runs them: same seed
// same bytes, --resume same bytes, damaged policy files refused with one line, a
// different model warned about by field, --set routed to the model or the config.
#include <gtest/gtest.h>

#include <algorithm>

#include "../cli/cli_test_util.h"
#include "biped/io/json.h"

namespace biped {
namespace {

using testing::exists;
using testing::runBiped;
using testing::slurp;

// Seconds, not minutes: a small eigen grid, short episodes.
const char* const kTiny = R"(episodes: 400
max_steps: 100
state:
  mode1: {bins: 8, range: 0.1, ratio: 1.2}
  mode2: {bins: 8, range: 0.05, ratio: 1.2}
  mode3: {bins: 3, range: 0.06, ratio: 1}
  mode4: {bins: 3, range: 0.1, ratio: 1}
check: {every: 200, episodes: 5}
learning: {planning: {horizon: 1}}
progress_every: 50
checkpoint_every: 100
)";

std::string tinyConfig(const std::string& dir) {
  const std::string path = dir + "/tiny.yaml";
  testing::writeText(path, kTiny);
  return path;
}

std::string train(const std::string& config, const std::string& out, const std::string& extra = "") {
  return "train --model models/paper_biped.yaml --config " + config + " --seed 7 --out " + out + " " + extra;
}

TEST(TrainCli, SameSeedSameBytesAndAllOutputs) {
  const std::string dir = testing::tempDir("learn-same");
  const std::string cfg = tinyConfig(dir);
  auto a = runBiped(train(cfg, dir + "/a"));
  ASSERT_EQ(a.code, 0) << a.out;
  auto b = runBiped(train(cfg, dir + "/b"));
  ASSERT_EQ(b.code, 0) << b.out;
  for (const char* f : {"policy.qtable", "progress.csv", "checks.csv", "config.yaml"}) {
    ASSERT_TRUE(exists(dir + "/a/" + f)) << f;
    EXPECT_TRUE(slurp(dir + "/a/" + f) == slurp(dir + "/b/" + f)) << f << " differs between runs";
  }
  EXPECT_NE(slurp(dir + "/a/config.yaml").find("seed: 7"), std::string::npos);
  const io::Json s = io::Json::parse(slurp(dir + "/a/summary.json"), "summary.json");
  EXPECT_EQ(s["episodes"].number(), 400);
  EXPECT_GT(s["env_steps"].number(), 400);
  EXPECT_GT(s["wall_time_s"].number(), 0);
  const std::string progress = slurp(dir + "/a/progress.csv");
  EXPECT_NE(progress.find("episode,steps,return,epsilon,alpha,balance_time,env_steps"), std::string::npos);
  auto c = runBiped(train(cfg, dir + "/c", "--set learning.gamma=0.9"));
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_FALSE(slurp(dir + "/c/policy.qtable") == slurp(dir + "/a/policy.qtable"));
  EXPECT_NE(slurp(dir + "/c/config.yaml").find("gamma: 0.9\n"), std::string::npos);
}

TEST(TrainCli, ValuesAboveTheRewardsBoundAreWarnedAboutAndAveragedSweepsStayBelow) {
  // summary.json's value_range against value_bound; the warning exactly when above.
  const std::string dir = testing::tempDir("learn-bound");
  const std::string cfg = tinyConfig(dir);
  for (const std::string& states : {"sampled", "averaged"}) {
    // A 16 x 16 x 4 x 4 table at one trunk mass, 60 sweeps from no prior.
    auto r = runBiped(train(cfg, dir + "/" + states,
                            "--set learning.prior=none --set actions.readout=greedy --set episodes=60 "
                            "--set state.mode1.bins=16 --set state.mode2.bins=16 --set state.mode3.bins=4 "
                            "--set state.mode4.bins=4 --set trunk_mass.random=false --set state.mass=none "
                            "--set adapt_to_model=false --set learning.planning.states=" + states));
    ASSERT_EQ(r.code, 0) << r.out;
    const io::Json s = io::Json::parse(slurp(dir + "/" + states + "/summary.json"), "summary.json");
    const double hi = s["value_range"][1].number(), bound = s["value_bound"].number();
    EXPECT_LE(s["value_range"][0].number(), hi);
    EXPECT_EQ(bound, 0.0);  // no step reward, failure -1
    const bool warned = r.out.find("WARNING: the table's largest value") != std::string::npos;
    EXPECT_EQ(warned, hi > bound) << states << ": largest value " << hi;
    if (states == "averaged") EXPECT_LE(hi, bound);
    else EXPECT_GT(hi, bound) << "the tiny table's sampled sweeps no longer run away";
  }
}

TEST(TrainCli, StopThenResumeGivesTheUninterruptedBytes) {
  const std::string dir = testing::tempDir("learn-resume");
  const std::string cfg = tinyConfig(dir);
  auto whole = runBiped(train(cfg, dir + "/whole"));
  ASSERT_EQ(whole.code, 0) << whole.out;
  auto stop = runBiped(train(cfg, dir + "/part", "--stop-after 170"));
  ASSERT_EQ(stop.code, 0) << stop.out;
  EXPECT_FALSE(exists(dir + "/part/policy.qtable"));
  ASSERT_TRUE(exists(dir + "/part/checkpoint.qckpt"));
  auto resumed = runBiped(train(cfg, dir + "/part", "--resume"));
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_TRUE(slurp(dir + "/part/policy.qtable") == slurp(dir + "/whole/policy.qtable"));
  EXPECT_TRUE(slurp(dir + "/part/progress.csv") == slurp(dir + "/whole/progress.csv"));
  // Resuming with another config is refused, naming the checkpoint.
  auto other = runBiped(train(cfg, dir + "/part", "--resume --set learning.gamma=0.5"));
  EXPECT_NE(other.code, 0);
  EXPECT_NE(other.out.find("checkpoint.qckpt: checkpoint of another training config"), std::string::npos)
      << other.out;
}

TEST(TrainCli, SetRoutesModelFieldsToTheModelAndBadKeysAreNamed) {
  const std::string dir = testing::tempDir("learn-set");
  const std::string cfg = tinyConfig(dir);
  auto r = runBiped(train(cfg, dir + "/m", "--set trunk.mass=4 --set episodes=50"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(slurp(dir + "/m/config.yaml").find("episodes: 50\n"), std::string::npos);
  const std::string header = slurp(dir + "/m/policy.qtable").substr(0, 4000);
  EXPECT_NE(header.find("mass: 4 "), std::string::npos) << "the training model has trunk.mass 4";
  auto bad = runBiped(train(cfg, dir + "/x", "--set learning.gama=0.9"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("unknown key 'learning.gama' (did you mean 'learning.gamma'?)"), std::string::npos)
      << bad.out;
  auto badmodel = runBiped(train(cfg, dir + "/y", "--set ankle.dampng=0.1"));
  EXPECT_EQ(badmodel.code, 2);
  EXPECT_NE(badmodel.out.find("paper_biped.yaml"), std::string::npos) << badmodel.out;
}

TEST(TrainCli, UncertaintyTrainsOnTheIdentificationAndRefusesForeignParameters) {
  // --uncertainty: the same seed gives the same bytes, the draws are recorded in
  // config.yaml, and an identify.json naming a parameter the model does not have is
  // refused in one line naming the file and the key, with nothing written.
  const std::string dir = testing::tempDir("learn-uncertainty");
  const std::string cfg = tinyConfig(dir);
  const std::string good = dir + "/identify.json";
  testing::writeText(good, R"({"parameters": {"ankle.stiffness": {"value": 0.3, "std_error": 0.05},
    "ankle.damping": {"value": 0.03, "std_error": 0.004}}, "correlation": [[1, -0.6], [-0.6, 1]],
    "rms_residual": 0.01, "samples": 1000, "converged": true})");
  auto a = runBiped(train(cfg, dir + "/a", "--uncertainty " + good));
  ASSERT_EQ(a.code, 0) << a.out;
  auto b = runBiped(train(cfg, dir + "/b", "--uncertainty " + good));
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_TRUE(slurp(dir + "/a/policy.qtable") == slurp(dir + "/b/policy.qtable"));
  const std::string resolved = slurp(dir + "/a/config.yaml");
  EXPECT_NE(resolved.find("parameters: [ankle.stiffness, ankle.damping]"), std::string::npos) << resolved;
  auto plain = runBiped(train(cfg, dir + "/p"));
  ASSERT_EQ(plain.code, 0) << plain.out;
  EXPECT_FALSE(slurp(dir + "/p/policy.qtable") == slurp(dir + "/a/policy.qtable"));

  const std::string bad = dir + "/identify_bad.json";
  testing::writeText(bad, R"({"parameters": {"ankle.stiffness": {"value": 0.3, "std_error": 0.05},
    "hip.stiffness": {"value": 1.0, "std_error": 0.1}}})");
  auto r = runBiped(train(cfg, dir + "/bad", "--uncertainty " + bad));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("parameters.hip.stiffness"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(exists(dir + "/bad/policy.qtable"));
}

TEST(EvaluateCli, PolicyJsonKeysWarningsAndRefusals) {
  const std::string dir = testing::tempDir("learn-eval");
  const std::string cfg = tinyConfig(dir);
  ASSERT_EQ(runBiped(train(cfg, dir + "/t")).code, 0);
  const std::string pol = dir + "/t/policy.qtable";
  const std::string eval = "evaluate --model models/paper_biped.yaml --episodes 4 --duration 1 --seed 99 ";
  auto ok = runBiped(eval + "--policy " + pol + " --json " + dir + "/e.json");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(ok.out.find("warning"), std::string::npos) << ok.out;
  const io::Json j = io::Json::parse(slurp(dir + "/e.json"), "e.json");
  for (const char* k : {"success_rate", "mean_balance_time", "amplitude_theta1", "amplitude_theta2", "episodes"})
    EXPECT_TRUE(j.has(k)) << k;
  EXPECT_EQ(j["episodes"].number(), 4);
  EXPECT_EQ(j["plant"].string(), "simbody");

  auto other = runBiped(eval + "--policy " + pol + " --set ankle.damping=0.01 --json " + dir + "/o.json");
  ASSERT_EQ(other.code, 0) << other.out;
  EXPECT_NE(other.out.find("warning"), std::string::npos);
  EXPECT_NE(other.out.find("ankle.damping (0.001 -> 0.01)"), std::string::npos) << other.out;

  auto dt = runBiped(eval + "--policy " + pol + " --dt 0.01 --json " + dir + "/d.json");
  EXPECT_EQ(dt.code, 2);
  EXPECT_NE(dt.out.find("dt = 0.02 s and cannot run at dt = 0.01 s"), std::string::npos) << dt.out;
  EXPECT_FALSE(exists(dir + "/d.json"));

  const std::string bytes = slurp(pol);
  testing::writeText(dir + "/cut.qtable", bytes.substr(0, bytes.size() - 100));
  auto cut = runBiped(eval + "--policy " + dir + "/cut.qtable --json " + dir + "/c.json");
  EXPECT_EQ(cut.code, 2);
  EXPECT_NE(cut.out.find("cut.qtable: truncated policy file"), std::string::npos) << cut.out;
  EXPECT_EQ(std::count(cut.out.begin(), cut.out.end(), '\n'), 1) << "one line: " << cut.out;
  std::string flipped = bytes;
  flipped[bytes.size() - 50] ^= 0x10;
  testing::writeText(dir + "/flip.qtable", flipped);
  auto flip = runBiped(eval + "--policy " + dir + "/flip.qtable --json " + dir + "/f.json");
  EXPECT_EQ(flip.code, 2);
  EXPECT_NE(flip.out.find("checksum mismatch"), std::string::npos) << flip.out;

  // The same file drives simulate through --controller.
  auto sim = runBiped("simulate --model models/paper_biped.yaml --plant analytic --duration 0.5 --controller " +
                      pol + " --out " + dir + "/s.csv");
  EXPECT_EQ(sim.code, 0) << sim.out;
  auto none = runBiped("simulate --model models/paper_biped.yaml --controller " + dir +
                       "/missing.qtable --out " + dir + "/n.csv");
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.out.find("unknown controller"), std::string::npos) << none.out;
}

TEST(EvaluateCli, LqrBalancesEveryStart) {
  const std::string dir = testing::tempDir("learn-lqr");
  auto r = runBiped("evaluate --model models/paper_biped.yaml --controller lqr --episodes 6 --duration 2 "
                    "--json " + dir + "/l.json");
  ASSERT_EQ(r.code, 0) << r.out;
  const io::Json j = io::Json::parse(slurp(dir + "/l.json"), "l.json");
  EXPECT_EQ(j["success_rate"].number(), 1.0);
  EXPECT_EQ(j["mean_balance_time"].number(), 2.0);
}

}  // namespace
}  // namespace biped
