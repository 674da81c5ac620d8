// identify.json and the printed table from an IdentifyResult: the keys of docs/formats.md, intervals
// for weakly determined parameters (flagged, not withheld), the covariance block others
// train on, the residual tests under "validation"; and the report folder's files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "biped/identify/recorder.h"
#include "biped/io/atomic_file.h"
#include "biped/model/model_yaml.h"
#include "report/identify_output.h"
#include "../identify/identify_test_util.h"

namespace biped::report {
namespace {

using namespace biped::identify;
using identify::testing::asLog;
using identify::testing::paper;



TEST(IdentifyJson, WeakParameterKeepsItsIntervalAndTheCovarianceBlockIsComplete) {
  // The paper's k = 0.01 N m/rad beside 17.7 N m/rad of gravity stiffness: weakly
  // determined, so flagged, but with its standard error and interval (docs/formats.md).
  const BipedModel m = paper();
  RecordOptions o;
  o.duration_s = 15;
  o.noise = 0.002;
  o.seed = 2;
  o.lqr_mass = 6.25;
  const RecordResult rec = record(m, o);
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping");
  const IdentifyResult r = identify::identify(m, {asLog(rec.measured, m, true)}, io);
  const io::Json j = identify::toJson(identify::resultOf(r));
  const io::Json& k = j["parameters"]["ankle.stiffness"];
  EXPECT_TRUE(k["weakly_determined"].boolean());
  EXPECT_TRUE(k["identifiable"].boolean());
  ASSERT_TRUE(k["std_error"].isNumber());
  ASSERT_EQ(k["ci95"].size(), 2u);
  EXPECT_LT(k["ci95"][0].number(), k["value"].number());
  EXPECT_NE(identifyTable(r).find("weak"), std::string::npos);
  // The covariance block: both parameters, a symmetric matrix whose diagonal is the
  // square of the standard errors.
  const io::Json& c = j["covariance"];
  ASSERT_EQ(c["parameters"].size(), 2u);
  EXPECT_EQ(c["parameters"][0].string(), "ankle.stiffness");
  ASSERT_EQ(c["matrix"].size(), 2u);
  for (size_t a = 0; a < 2; ++a) {
    const std::string pa = c["parameters"][a].string();
    EXPECT_NEAR(std::sqrt(c["matrix"][a][a].number()), j["parameters"][pa]["std_error"].number(), 1e-12);
    for (size_t b = 0; b < 2; ++b) EXPECT_DOUBLE_EQ(c["matrix"][a][b].number(), c["matrix"][b][a].number());
  }
  // Residual tests under "validation"; nothing else there.
  const io::Json& v = j["validation"];
  EXPECT_TRUE(v["done"].boolean());
  EXPECT_TRUE(v["passed"].isNull() == false);
  ASSERT_GT(v["tests"].size(), 0u);
  EXPECT_EQ(v["tests"][0]["autocorrelation"].size(), static_cast<size_t>(v["max_lag_rows"].number()) + 1);
  EXPECT_FALSE(j.has("holdout"));

  char tmpl[] = "/tmp/biped_identify_report_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  writeIdentifyReport(r, identify::resultOf(r), {asLog(rec.measured, m, true)}, dir);
  for (const char* f : {"identify.json", "ceres_summary.txt", "torque_fit.svg", "torque_residuals.svg",
                        "angle_fit.svg", "validation.svg"})
    EXPECT_FALSE(io::readFile(dir + "/" + f).empty()) << f;
  const io::Json back = io::Json::parse(io::readFile(dir + "/identify.json"), "identify.json");
  EXPECT_EQ(back["parameters"]["ankle.damping"]["value"].number(), j["parameters"]["ankle.damping"]["value"].number());
}

}  // namespace
}  // namespace biped::report
