// biped identify: fit joint (and optionally link) parameters of a model to recorded
// logs; writes the calibrated model, and identify.json, plots and the Ceres summary
// in the report folder.
#include <cstdio>

#include "cli/command.h"
#include "biped/identify/identify.h"
#include "biped/io/atomic_file.h"
#include "biped/io/error.h"
#include "biped/model/model_yaml.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  std::vector<std::string> logs;
  std::vector<std::string> validate;
  std::vector<std::string> compare;
  std::string columns;
  std::string out;
  std::string report;
  identify::IdentifyOptions opt;
};

void run(const Args& a) {
  identify::ParameterSet::parse(a.opt.fit);  // a bad --fit fails before any log is read
  const BipedModel model = a.model.load();
  const identify::ColumnMap map =
      a.columns.empty() ? identify::specColumnMap() : identify::readColumnMap(a.columns);
  std::vector<identify::PreparedLog> logs;
  for (const auto& path : a.logs)
    logs.push_back(identify::prepareLog(identify::readMotionLog(path, map), model, a.opt.differentiator));
  const identify::IdentifyResult r = identify::identify(model, logs, a.opt);
  std::string header = "calibrated by biped identify (method " + a.opt.method + ") from";
  for (const auto& l : a.logs) header += " " + l;
  header += "; prior " + a.model.path;
  writeModel(a.out, r.calibrated, header);
  for (const auto& n : r.log_notes) std::printf("log %s\n", n.c_str());
  if (r.has_equation && r.has_output) {
    std::printf("equation error (start for output error):");
    for (size_t i = 0; i < r.equation.values.size(); ++i)
      std::printf(" %s=%.6g", r.params.params()[i].path.c_str(), r.equation.values[i]);
    std::printf(" (%.3f s)\n", r.equation.seconds);
  }
  if (r.has_output)
    for (size_t i = 0; i < r.output.noise.size(); ++i) {
      std::printf("output error noise levels, %s:", logs[i].log.source.c_str());
      const char* names[4] = {"theta1", "theta2", "omega1", "omega2"};
      for (size_t c = 0; c < r.output.noise[i].size(); ++c)
        std::printf(" %s %.3g", names[c], r.output.noise[i][c]);
      std::printf("\n");
    }
  std::fputs(r.table().c_str(), stdout);
  for (const auto& w : r.warnings) std::fprintf(stderr, "WARNING: %s\n", w.c_str());
  std::printf("wrote %s\n", a.out.c_str());
  io::Json extra = io::Json::object();
  if (!a.validate.empty()) {
    std::vector<identify::PreparedLog> held;
    for (const auto& path : a.validate)
      held.push_back(identify::prepareLog(identify::readMotionLog(path, map), model, a.opt.differentiator));
    std::vector<std::pair<std::string, BipedModel>> models = {{"calibrated (" + a.out + ")", r.calibrated},
                                                              {"prior (" + a.model.path + ")", model}};
    for (const auto& c : a.compare) models.emplace_back(c, loadModel(c));
    const auto rows = identify::validate(models, held);
    std::printf("held-out logs:");
    for (const auto& v : a.validate) std::printf(" %s", v.c_str());
    std::printf("\n%s", identify::validationTable(rows).c_str());
    extra.set("validation", identify::validationJson(rows, a.validate));
  }
  if (!a.report.empty()) {
    identify::writeReport(r, logs, a.report, extra);
    std::printf("report in %s/ (identify.json, ceres_summary.txt, torque_fit.svg, torque_residuals.svg%s)\n",
                a.report.c_str(), r.has_output ? ", angle_fit.svg" : "");
  }
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand("identify",
                                  "Fit joint parameters (stiffness, damping, friction, armature, link "
                                  "inertia) to recorded logs, with standard errors");
  addModelOptions(cmd, args->model);
  auto& o = args->opt;
  cmd->add_option("--log", args->logs, "Recorded log CSV (repeatable)")->required()->take_all();
  cmd->add_option("--validate", args->validate,
                  "Held-out log (repeatable): report how well each model predicts its torques")
      ->take_all();
  cmd->add_option("--compare", args->compare,
                  "Another model file (repeatable) to score on the --validate logs by the same code")
      ->take_all();
  cmd->add_option("--columns", args->columns,
                  "Column map YAML for logs with other column names, units, signs or angle references");
  cmd->add_option("--fit", o.fit,
                  "Comma-separated model fields to fit: {ankle,knee}.{stiffness,damping,coulomb,"
                  "armature}, {shank,trunk}.{mass,com,inertia}")
      ->capture_default_str();
  cmd->add_option("--method", o.method,
                  "equation (inverse dynamics on smoothed derivatives), output (multiple shooting "
                  "through the twin), or both (equation error starts output error)")
      ->check(CLI::IsMember({"equation", "output", "both"}))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Calibrated model YAML to write")->required();
  cmd->add_option("--report", args->report, "Folder for identify.json, plots and the Ceres summary");
  cmd->add_option("--window", o.differentiator.half_window_s,
                  "Differentiator half window H in s (local polynomial over t +- H)")
      ->capture_default_str();
  cmd->add_option("--degree", o.differentiator.degree, "Differentiator polynomial degree")
      ->capture_default_str();
  cmd->add_option("--filter", o.differentiator.filter_s,
                  "Equation error: low-pass both sides of the equation over t +- this many s (0: off)")
      ->capture_default_str();
  cmd->add_option("--rates", o.differentiator.use_rates,
                  "Velocity columns: auto (use them where quieter), angles (ignore them), rates")
      ->check(CLI::IsMember({"auto", "angles", "rates"}))
      ->capture_default_str();
  cmd->add_option("--outlier-z", o.differentiator.outlier_z,
                  "Robust z-score above which a sample is rejected (0: keep all)")
      ->capture_default_str();
  cmd->add_option("--segment", o.output.segment_s, "Output error: segment length in s")
      ->capture_default_str();
  cmd->add_option("--continuity-angle", o.output.continuity_angle,
                  "Output error: allowed angle defect between segments in rad (0: independent segments)")
      ->capture_default_str();
  cmd->add_option("--continuity-rate", o.output.continuity_rate,
                  "Output error: allowed rate defect between segments in rad/s")
      ->capture_default_str();
  cmd->add_option("--substep", o.output.max_substep_s, "Output error: largest RK4 step in s")
      ->capture_default_str();
  cmd->add_option("--huber", o.equation.huber, "Equation error: Huber width in residual sigmas")
      ->capture_default_str();
  cmd->add_flag("--verbose", o.equation.verbose, "Print the Ceres iterations");
  cmd->callback([args] {
    args->opt.output.verbose = args->opt.equation.verbose;
    run(*args);
  });
}

}  // namespace

BIPED_COMMAND("identify", setup);

}  // namespace biped::cli
