// Every CSV the program writes reads with Python's csv module header-first: each
// subcommand that writes CSV runs on a tiny setting, then a Python script reads every
// *.csv under the outputs with csv.reader and checks the first row is a header (names,
// not numbers or a '#' comment) and every row has as many cells as the header.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cli_test_util.h"

namespace biped {
namespace {

using testing::runBiped;

const char* const kTinyTraining = R"(episodes: 100
max_steps: 50
state:
  mode1: {bins: 6, range: 0.1, ratio: 1.2}
  mode2: {bins: 6, range: 0.05, ratio: 1.2}
  mode3: {bins: 3, range: 0.06, ratio: 1}
  mode4: {bins: 3, range: 0.1, ratio: 1}
check: {every: 50, episodes: 2}
learning: {planning: {horizon: 1}}
progress_every: 25
checkpoint_every: 50
)";

const char* const kTinySweep = R"(
model: models/paper_biped.yaml
configs:
  - {name: g0.8, set: {episodes: 40, learning.gamma: 0.8, learning.planning.every: 0}}
seeds: [3]
evaluate: {episodes: 2, seed: 9, plant: analytic, duration: 0.5, trunk_masses: [4, 8.5]}
threads: 1
)";

// Reads every CSV under argv[1]; prints one line per file, "BAD ..." for a failure.
const char* const kReader = R"(import csv, os, sys
expected = {
  "sim.csv": "time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass",
  "rec.csv": "time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass",
  "trajectory.csv": "time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass",
  "progress.csv": "episode,steps,return,epsilon,alpha,balance_time,env_steps",
}
bad = 0
files = 0
for root, _, names in os.walk(sys.argv[1]):
  for name in sorted(names):
    if not name.endswith(".csv"):
      continue
    path = os.path.join(root, name)
    files += 1
    with open(path, newline="") as f:
      rows = list(csv.reader(f))
    problem = ""
    if not rows:
      problem = "empty"
    else:
      header = rows[0]
      if any(not h or h.lstrip()[0] in "#+-.0123456789" for h in header):
        problem = "first row is not a header: %r" % header
      elif name in expected and ",".join(header) != expected[name]:
        problem = "header %r, expected %r" % (",".join(header), expected[name])
      elif len(rows) < 2:
        problem = "no data rows"
      else:
        for i, r in enumerate(rows[1:], 2):
          if len(r) != len(header):
            problem = "row %d has %d cells, header %d" % (i, len(r), len(header))
            break
          if r and r[0].startswith("#"):
            problem = "row %d is a comment" % i
            break
      if not problem:
        with open(path, newline="") as f:
          first = next(csv.DictReader(f))
        if list(first.keys()) != header:
          problem = "DictReader keys differ from the header"
    print(("BAD " if problem else "ok ") + os.path.relpath(path, sys.argv[1]) + (": " + problem if problem else ""))
    bad += bool(problem)
print("files %d bad %d" % (files, bad))
sys.exit(1 if bad or files == 0 else 0)
)";

TEST(CsvOutputs, EveryCsvTheCliWritesReadsWithPythonsCsvModuleHeaderFirst) {
  if (std::system("python3 -c 'import csv' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  const std::string d = testing::tempDir("csv-outputs");
  std::system(("mkdir -p " + d + "/out").c_str());
  testing::writeText(d + "/tiny.yaml", kTinyTraining);
  testing::writeText(d + "/s.yaml", kTinySweep);
  const std::string m = "--model models/paper_biped.yaml ";
  const std::vector<std::string> commands = {
      "simulate " + m + "--plant analytic --duration 1 --out " + d + "/out/sim.csv --plots " + d +
          "/out/simplots",
      "record " + m + "--duration 3 --rate 100 --excitation multisine --seed 1 --out " + d + "/out/rec.csv",
      "identify " + m + "--log " + d + "/out/rec.csv --fit ankle.stiffness,ankle.damping --out " + d +
          "/out/cal.yaml --report " + d + "/out/identify",
      "train " + m + "--config " + d + "/tiny.yaml --seed 1 --out " + d + "/out/train",
      "evaluate " + m + "--controller lqr --episodes 2 --duration 1 --json " + d + "/out/e.json --plots " +
          d + "/out/evalplots",
      "scenario " + m + "--controller lqr --plant analytic --scenario models/scenarios/dsp_to_ssp.yaml "
          "--set scenario.duration=1 --runs 3 --out " + d + "/out/scenario",
      "robustness " + m + "--controller lqr --plant analytic --quick --set scenario.duration=1 --out " + d +
          "/out/robustness",
      "sweep " + d + "/s.yaml --out " + d + "/out/sweep",
      "reproduce-paper --config " + d + "/tiny.yaml --seeds 1 --working-seeds 1 --episodes 50 "
          "--working-episodes 50 --eval-episodes 2 --out " + d + "/out/paper",
  };
  for (const auto& c : commands) {
    const auto r = runBiped(c);
    ASSERT_EQ(r.code, 0) << c << "\n" << r.out;
  }
  testing::writeText(d + "/read.py", kReader);
  FILE* p = ::popen(("python3 " + d + "/read.py " + d + "/out 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  EXPECT_EQ(::pclose(p), 0) << out;
  // The CSVs of every subcommand are among them.
  for (const char* f : {"ok sim.csv", "ok rec.csv", "ok train/progress.csv", "ok evalplots/trajectory.csv",
                        "ok scenario/trajectory.csv", "ok robustness/robustness.csv",
                        "ok robustness/robustness_levels.csv", "ok sweep/results.csv", "ok paper/results.csv"})
    EXPECT_NE(out.find(f), std::string::npos) << f << "\n" << out;
  // Metadata that used to be a '#' line is in a JSON file beside the CSV.
  EXPECT_TRUE(testing::exists(d + "/out/sim.meta.json"));
  EXPECT_TRUE(testing::exists(d + "/out/rec.meta.json"));
  EXPECT_TRUE(testing::exists(d + "/out/evalplots/trajectory.meta.json"));
}

}  // namespace
}  // namespace biped
