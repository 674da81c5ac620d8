// `biped record` and `biped identify` end to end: the files docs/formats.md describes, with its
// keys, the same bytes for the same seed, and one-line errors for bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "biped/io/atomic_file.h"
#include "biped/io/json.h"
#include "biped/model/model_yaml.h"

namespace {

std::string tmpDir() {
  static const std::string d = [] {
    char tmpl[] = "/tmp/biped_identify_cli_XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  return d;
}

struct Result {
  int status;
  std::string out, err;
};

Result run(const std::string& args) {
  const std::string out = tmpDir() + "/stdout.txt", err = tmpDir() + "/stderr.txt";
  const std::string cmd = std::string(BIPED_EXE) + " " + args + " > " + out + " 2> " + err;
  const int rc = std::system(cmd.c_str());
  return {WEXITSTATUS(rc), biped::io::readFile(out), biped::io::readFile(err)};
}

const std::string kModel = std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml";
const std::string kSets = " --set ankle.stiffness=2.5 --set ankle.damping=0.15 --set knee.damping=0.03";

TEST(IdentifyCli, RecordThenIdentifyWritesTheirOutputs) {
  const std::string log = tmpDir() + "/log.csv";
  Result r = run("record --model " + kModel + kSets +
              " --duration 10 --rate 200 --excitation multisine --noise 0.002 --seed 4 --out " + log);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string first = biped::io::readFile(log);
  EXPECT_NE(first.find("time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass\n"), std::string::npos);
  // Same seed, same bytes; another seed, other noise.
  ASSERT_EQ(run("record --model " + kModel + kSets +
                " --duration 10 --rate 200 --excitation multisine --noise 0.002 --seed 4 --out " + log + "2")
                .status,
            0);
  EXPECT_EQ(first, biped::io::readFile(log + "2"));
  ASSERT_EQ(run("record --model " + kModel + kSets +
                " --duration 10 --rate 200 --excitation multisine --noise 0.002 --seed 5 --out " + log + "3")
                .status,
            0);
  EXPECT_NE(first, biped::io::readFile(log + "3"));

  const std::string out = tmpDir() + "/calibrated.yaml", rep = tmpDir() + "/report";
  r = run("identify --model " + kModel + " --log " + log +
          " --fit ankle.stiffness,ankle.damping,knee.damping --out " + out + " --report " + rep);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ankle.stiffness"), std::string::npos);
  EXPECT_NE(r.out.find("std_error"), std::string::npos);
  const biped::io::Json j = biped::io::Json::parse(biped::io::readFile(rep + "/identify.json"), "identify.json");
  for (const char* k : {"ankle.stiffness", "ankle.damping", "knee.damping"}) {
    const biped::io::Json& p = j["parameters"][k];
    ASSERT_TRUE(p["value"].isNumber()) << k;
    ASSERT_TRUE(p["std_error"].isNumber()) << k;
    ASSERT_EQ(p["ci95"].size(), 2u) << k;
    EXPECT_LT(p["ci95"][0].number(), p["value"].number());
    EXPECT_GT(p["ci95"][1].number(), p["value"].number());
  }
  EXPECT_TRUE(j["rms_residual"].isNumber());
  EXPECT_EQ(j["samples"].number(), 2001);
  EXPECT_TRUE(j["converged"].boolean());
  const biped::BipedModel cal = biped::loadModel(out);
  EXPECT_NEAR(cal.ankle.stiffness, j["parameters"]["ankle.stiffness"]["value"].number(), 1e-9);
  EXPECT_NEAR(cal.ankle.stiffness, 2.5, 0.1);
  EXPECT_EQ(cal.shank.mass, 0.5);  // fields not fitted are the prior's
  for (const char* f : {"ceres_summary.txt", "torque_fit.svg", "torque_residuals.svg", "angle_fit.svg"})
    EXPECT_FALSE(biped::io::readFile(rep + "/" + f).empty()) << f;
}

TEST(IdentifyCli, BadLogGivesOneLineNamingFileRowColumn) {
  const std::string bad = tmpDir() + "/bad.csv";
  {
    std::ofstream f(bad);
    f << "time,theta1,theta2,tau1\n0,0,0,0\n0.01,0,0,0\n0.005,0,0,0\n";  // line 4 goes back
    for (int i = 3; i < 30; ++i) f << 0.01 * i << ",0,0,0\n";
  }
  const std::string out = tmpDir() + "/never.yaml";
  Result r = run("identify --model " + kModel + " --log " + bad + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(bad + ":4: column 'time'"), std::string::npos) << r.err;
  std::ifstream never(out);
  EXPECT_FALSE(never.good());  // nothing half-written

  r = run("identify --model " + kModel + " --log " + bad + " --fit ankle.stifness --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("ankle.stifness"), std::string::npos) << r.err;

  // A bad --prior-sigma entry: one line naming it, before any log is read.
  r = run("identify --model " + kModel + " --log " + bad + " --prior-sigma ankle.damping=0.1,links=x --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--prior-sigma 'links=x'"), std::string::npos) << r.err;

  // Per-log torque offsets are an equation-error term: refused with output error, and
  // `auto` only where the cross-validation chooses.
  r = run("identify --model " + kModel + " --log " + bad + " --log-offsets per_log --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--log-offsets per_log: an equation-error term, needs --method equation"), std::string::npos)
      << r.err;
  r = run("identify --model " + kModel + " --log " + bad + " --method equation --log-offsets auto --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--log-offsets auto: needs --settings auto"), std::string::npos) << r.err;
  // The joints' weights likewise: equation error only, `auto` where the cross-validation chooses.
  r = run("identify --model " + kModel + " --log " + bad + " --joint-weights pooled --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--joint-weights pooled: weighs the equations of equation error"), std::string::npos) << r.err;
  r = run("identify --model " + kModel + " --log " + bad + " --method equation --joint-weights auto --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--joint-weights auto: needs --settings auto"), std::string::npos) << r.err;
  r = run("identify --model " + kModel + " --log " + bad + " --window-candidates 0.02 0.04 --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--filter-candidates: need --settings auto"), std::string::npos) << r.err;
  // Prior widths to choose among: only where the cross-validation chooses, and a bad one
  // named before any log is read.
  r = run("identify --model " + kModel + " --log " + bad + " --prior-sigma-candidates links=0.1 --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--prior-sigma-candidates: needs --settings auto"), std::string::npos) << r.err;
  r = run("identify --model " + kModel + " --log " + bad + " --log " + bad + " --settings auto --fit ankle.damping " +
          "--prior-sigma-candidates links=0.1 ankle.damping=-1 --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--prior-sigma 'ankle.damping=-1'"), std::string::npos) << r.err;
}

TEST(IdentifyCli, RecordFailsLoudlyWhenTheRobotFalls) {
  const Result r = run("record --model " + kModel + " --duration 10 --rate 200 --excitation multisine "
                    "--amplitude 9 --noise 0.002 --seed 1 --out " + tmpDir() + "/fell.csv");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("fell"), std::string::npos) << r.err;
  std::ifstream never(tmpDir() + "/fell.csv");
  EXPECT_FALSE(never.good());
}

}  // namespace
