// The bad-input table (README "Bad input"): every reader refuses bad input with one
// line naming the file, the row or key, and what was expected, exits 2, and leaves no
// output behind. One row per case; the README's table lists the same rows.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "cli_test_util.h"

namespace biped {
namespace {

using testing::runBiped;

struct Case {
  const char* name;
  const char* file_name;     // written into the test directory ("" for none)
  const char* file_text;
  const char* command;       // {D} = the test directory
  const char* expect;        // substring of the one error line ({D} expanded)
};

std::string expand(std::string s, const std::string& dir) {
  for (size_t p; (p = s.find("{D}")) != std::string::npos;) s.replace(p, 3, dir);
  return s;
}

const char* kModel = "shank: {length: 0.2, mass: 0.5}\ntrunk: {length: 0.2, mass: 8.5}\nankle: {torque_limit: 10}\n";

const Case kCases[] = {
    {"model: malformed YAML", "m.yaml", "shank: {length: 0.2\n",
     "simulate --model {D}/m.yaml --out {D}/out.csv", "{D}/m.yaml:2: malformed YAML"},
    {"model: unknown key, nearest suggested", "m.yaml", nullptr,
     "simulate --model {D}/m.yaml --set ankle.dampng=1 --out {D}/out.csv",
     "unknown key 'ankle.dampng' (did you mean 'ankle.damping'?)"},
    {"model: wrong type", "m.yaml",
     "shank: {length: 0.2, mass: heavy}\ntrunk: {length: 0.2, mass: 8.5}\nankle: {}\n",
     "simulate --model {D}/m.yaml --out {D}/out.csv",
     "{D}/m.yaml:1: key 'shank.mass': expected a number, got 'heavy'"},
    {"model: negative mass", "m.yaml", nullptr,
     "simulate --model {D}/m.yaml --set shank.mass=-0.5 --out {D}/out.csv",
     "key 'shank.mass' (from --set): expected a mass >= 0 kg, got -0.5"},
    {"model: zero length", "m.yaml", nullptr,
     "simulate --model {D}/m.yaml --set trunk.length=0 --out {D}/out.csv",
     "key 'trunk.length' (from --set): expected a positive number, got 0"},
    {"model: NaN", "m.yaml", nullptr,
     "simulate --model {D}/m.yaml --set ankle.stiffness=.nan --out {D}/out.csv",
     "key 'ankle.stiffness' (from --set): expected a finite number, got '.nan'"},
    {"model: out-of-range value", "m.yaml", nullptr,
     "simulate --model {D}/m.yaml --set ankle.damping=-1 --out {D}/out.csv",
     "key 'ankle.damping' (from --set): value -1 is out of range"},
    {"model: missing section", "m.yaml", "shank: {length: 0.2, mass: 0.5}\nankle: {}\n",
     "simulate --model {D}/m.yaml --out {D}/out.csv", "key 'trunk': missing"},
    {"model: missing file", "", "", "simulate --model {D}/none.yaml --out {D}/out.csv",
     "{D}/none.yaml: cannot open file"},
    {"--set without =", "m.yaml", nullptr, "simulate --model {D}/m.yaml --set ankle.damping --out {D}/out.csv",
     "--set 'ankle.damping': expected PATH=VALUE"},
    {"torque CSV: repeated time", "t.csv", "time,tau1\n0,1\n0.1,2\n0.1,3\n",
     "simulate --model models/paper_biped.yaml --torque-csv {D}/t.csv --out {D}/out.csv",
     "{D}/t.csv:4: column 'time': not strictly increasing"},
    {"torque CSV: NaN cell", "t.csv", "time,tau1\n0,1\n0.1,nan\n",
     "simulate --model models/paper_biped.yaml --torque-csv {D}/t.csv --out {D}/out.csv",
     "{D}/t.csv:3: column 'tau1': value is nan (must be finite)"},
    {"torque CSV: missing column", "t.csv", "time,tau2\n0,1\n",
     "simulate --model models/paper_biped.yaml --torque-csv {D}/t.csv --out {D}/out.csv",
     "{D}/t.csv: missing column 'tau1'"},
    {"torque CSV: duplicated column", "t.csv", "time,tau1,tau1\n0,1,1\n",
     "simulate --model models/paper_biped.yaml --torque-csv {D}/t.csv --out {D}/out.csv",
     "{D}/t.csv:1: column 'tau1' appears twice in the header"},
    {"torque CSV: short row", "t.csv", "time,tau1\n0,1\n0.1\n",
     "simulate --model models/paper_biped.yaml --torque-csv {D}/t.csv --out {D}/out.csv",
     "{D}/t.csv:3: row has 1 cells, header has 2"},
    {"torque CSV: empty", "t.csv", "",
     "simulate --model models/paper_biped.yaml --torque-csv {D}/t.csv --out {D}/out.csv",
     "{D}/t.csv: empty file (no header row)"},
    {"training config: misspelt key", "", "",
     "train --model models/paper_biped.yaml --set learning.gamam=0.9 --out {D}/out",
     "unknown key 'learning.gamam' (did you mean 'learning.gamma'?)"},
    {"sweep: misspelt key", "s.yaml",
     "model: models/paper_biped.yaml\nconfigs: [{name: a}]\nseeds: 1\nthread: 2\n",
     "sweep {D}/s.yaml --out {D}/out", "{D}/s.yaml:4: unknown key 'thread' (did you mean 'threads'?)"},
    {"sweep: duplicated config name", "s.yaml",
     "model: models/paper_biped.yaml\nconfigs: [{name: a}, {name: a}]\nseeds: 1\n",
     "sweep {D}/s.yaml --out {D}/out", "key 'configs[1].name': 'a' appears twice"},
    // The library names the options' fields (IdentifyOptions::output.segment_s, ...);
    // the command line names the flag.
    {"identify: option out of range", "", "",
     "identify --model models/paper_biped.yaml --log {D}/none.csv --segment 0 --out {D}/out.csv",
     "--segment must be > 0 s"},
    {"identify: --prior-sigma on a zero value", "", "",
     "identify --model models/paper_biped.yaml --log {D}/none.csv --fit knee.stiffness --prior-sigma "
     "knee.stiffness=0.1 --out {D}/out.csv",
     "--prior-sigma 'knee.stiffness=0.1': the model's knee.stiffness is 0"},
    {"record: option out of range", "", "", "record --model models/paper_biped.yaml --duration 0 --out {D}/out.csv",
     "--duration must be > 0 s"},
    {"record: logger jitter too large", "", "",
     "record --model models/paper_biped.yaml --log-rate 190 --log-jitter 0.01 --out {D}/out.csv",
     "--log-jitter must be in [0, half the logger step"},
    {"scenario: misspelt key", "sc.yaml", "duration: 1\npushs: []\n",
     "scenario --model models/paper_biped.yaml --controller lqr --scenario {D}/sc.yaml --out {D}/out",
     "{D}/sc.yaml:2: unknown key 'pushs'"},
};

TEST(BadInput, EveryCaseIsRefusedWithOneLineAndNoOutput) {
  const std::string dir = testing::tempDir("badinput");
  int n = 0;
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    std::system(("rm -rf " + dir + "/out " + dir + "/out.csv").c_str());
    if (c.file_name[0]) testing::writeText(dir + "/" + c.file_name, c.file_text ? c.file_text : kModel);
    const auto r = runBiped(expand(c.command, dir));
    EXPECT_EQ(r.code, 2) << r.out;
    // Exactly one error line (warnings may precede it), and it says what is wrong.
    size_t errors = 0, pos = 0;
    while ((pos = r.out.find("biped: error:", pos)) != std::string::npos) ++errors, ++pos;
    EXPECT_EQ(errors, 1u) << r.out;
    const std::string last = r.out.substr(r.out.rfind("biped: error:"));
    EXPECT_EQ(last.find('\n'), last.size() - 1) << "one line: " << r.out;
    EXPECT_NE(last.find(expand(c.expect, dir)), std::string::npos) << r.out;
    EXPECT_FALSE(testing::exists(dir + "/out.csv"));
    EXPECT_FALSE(testing::exists(dir + "/out/policy.qtable"));
    EXPECT_FALSE(testing::exists(dir + "/out/metrics.json"));
    ++n;
  }
  EXPECT_EQ(n, static_cast<int>(sizeof kCases / sizeof kCases[0]));
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

TEST(BadInput, PolicyFilesTruncatedTamperedOrUnfitAreRefused) {
  const std::string dir = testing::tempDir("badpolicy");
  auto r = testing::runBiped("train --model models/paper_biped.yaml --seed 2 --set episodes=30 --set learning.planning.every=0 --out " + dir + "/p");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string good = testing::slurp(dir + "/p/policy.qtable");
  ASSERT_GT(good.size(), 1000u);
  testing::writeText(dir + "/trunc.qtable", good.substr(0, good.size() / 2));
  std::string tampered = good;
  tampered[tampered.size() / 2] ^= 0x01;
  testing::writeText(dir + "/tampered.qtable", tampered);
  testing::writeText(dir + "/text.qtable", "shank: {length: 0.2}\n");
  const std::string eval = "evaluate --model models/paper_biped.yaml --episodes 2 --duration 0.2 --json " + dir + "/e.json ";
  struct { std::string args, expect; } cases[] = {
      {"--policy " + dir + "/trunc.qtable", dir + "/trunc.qtable: truncated policy file"},
      {"--policy " + dir + "/tampered.qtable", dir + "/tampered.qtable: corrupt policy file (checksum mismatch"},
      {"--policy " + dir + "/text.qtable", dir + "/text.qtable:"},
      {"--policy " + dir + "/p/policy.qtable --dt 0.01", "cannot run at dt = 0.01 s"},
  };
  for (auto& c : cases) {
    SCOPED_TRACE(c.args);
    r = testing::runBiped(eval + c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << r.out;
    EXPECT_FALSE(testing::exists(dir + "/e.json"));
  }
  // Another model is a legitimate experiment: it runs, with a warning naming the fields.
  r = testing::runBiped(eval + "--policy " + dir + "/p/policy.qtable --set trunk.mass=4 --set ankle.damping=0.01");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ankle.damping"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("trunk.mass"), std::string::npos) << r.out;
  EXPECT_TRUE(testing::exists(dir + "/e.json"));
}

}  // namespace
}  // namespace biped
