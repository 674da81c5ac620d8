#include "biped/report/robustness_output.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/json.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"

namespace biped::report {

std::string robustnessMarkdown(const std::vector<scenario::RobustnessResult>& results, const scenario::RobustnessConfig& c) {
  std::ostringstream o;
  o << "| category | levels |";
  for (auto& r : results) o << " " << r.controller << " |";
  o << "\n|---|---|";
  for (size_t i = 0; i < results.size(); ++i) o << "---|";
  o << "\n";
  char b[64];
  for (size_t k = 0; k < scenario::robustnessCategories().size(); ++k) {
    const auto& info = scenario::robustnessCategoryInfo()[k];
    std::string range;
    if (k == 0) std::snprintf(b, sizeof b, "x%.2f..%.2f", 1 - c.model_range, 1 + c.model_range);
    else std::snprintf(b, sizeof b, "0..%g %s", c.maxLevel(k), info.unit);
    range = b;
    o << "| " << info.name << " | " << range << " |";
    for (auto& r : results) {
      const auto& s = r.scores[k];
      std::snprintf(b, sizeof b, " %.3f (%d/%d) |", s.score(), s.successes, s.trials);
      o << b;
    }
    o << "\n";
  }
  o << "| **mean** | |";
  for (auto& r : results) {
    std::snprintf(b, sizeof b, " **%.3f** |", r.mean());
    o << b;
  }
  o << "\n";
  return o.str();
}

namespace {

// robustness.csv (scores, long format) and robustness_levels.csv (every trial).
void writeRobustnessCsv(const std::string& dir, const std::vector<scenario::RobustnessResult>& results) {
  // Scores, long format: one row per category and controller.
  std::ostringstream csv;
  csv << "category,controller,successes,trials,score\n";
  for (auto& r : results)
    for (auto& s : r.scores)
      csv << io::csvText(s.category) << "," << io::csvText(r.controller) << "," << s.successes << "," << s.trials << ","
          << io::formatDouble(s.score()) << "\n";
  io::writeFileAtomic(io::joinPath(dir, "robustness.csv"), csv.str());

  std::ostringstream lv;
  lv << "controller,category,parameter,level,value,unit,survived,balance_time\n";
  for (auto& r : results)
    for (auto& t : r.trials)
      lv << io::csvText(r.controller) << "," << io::csvText(t.category) << "," << io::csvText(t.parameter) << "," << t.level << ","
         << io::formatDouble(t.value) << "," << io::csvText(t.unit) << "," << (t.survived ? 1 : 0) << ","
         << io::formatDouble(t.balance_time) << "\n";
  io::writeFileAtomic(io::joinPath(dir, "robustness_levels.csv"), lv.str());
}

// robustness.md and robustness.json: the scores per category and controller.
void writeRobustnessSummary(const std::string& dir, const std::vector<scenario::RobustnessResult>& results,
                            const scenario::RobustnessConfig& c, const std::string& base_scenario) {
  std::string md = "# Robustness benchmark\n\nBase scenario " + base_scenario + "; " +
                   std::to_string(c.levels) +
                   " levels per category (model: per parameter); score = share of runs that stayed "
                   "inside the failure bounds.\n\n" +
                   robustnessMarkdown(results, c);
  for (auto& r : results)
    if (!r.skipped_parameters.empty()) {
      md += "\n" + r.controller + ": model parameters that are 0 in the model and were not varied: ";
      for (size_t i = 0; i < r.skipped_parameters.size(); ++i)
        md += (i ? ", " : "") + r.skipped_parameters[i];
      md += "\n";
      break;
    }
  io::writeFileAtomic(io::joinPath(dir, "robustness.md"), md);

  io::Json j = io::Json::object();
  j.set("base_scenario", base_scenario);
  j.set("levels", c.levels);
  io::Json ctls = io::Json::object();
  for (auto& r : results) {
    io::Json s = io::Json::object();
    for (auto& sc : r.scores) s.set(sc.category, sc.score());
    s.set("mean", r.mean());
    ctls.set(r.controller, s);
  }
  j.set("scores", ctls);
  io::writeFileAtomic(io::joinPath(dir, "robustness.json"), j.dump(2) + "\n");
}

void writeRobustnessPictures(const std::string& dir, const std::vector<scenario::RobustnessResult>& results) {
  // Pictures: score bars, and survival share per level for each category.
  std::vector<std::string> cats;
  for (auto& k : scenario::robustnessCategoryInfo()) cats.push_back(k.name);
  std::vector<BarSeries> bars;
  for (auto& r : results) {
    BarSeries b;
    b.label = r.controller;
    for (auto& s : r.scores) b.values.push_back(s.score());
    bars.push_back(b);
  }
  io::writeFileAtomic(io::joinPath(dir, "robustness.svg"),
                      barChartSvg("Robustness score per category (share of successful runs)", cats,
                                          bars, "score [share of runs]", 1.0));
  std::vector<SvgPlot> panels;
  for (size_t k = 0; k < scenario::robustnessCategories().size(); ++k) {
    const auto& info = scenario::robustnessCategoryInfo()[k];
    SvgPlot p(info.title, std::string("level [") + info.unit + "]", "share survived");
    p.size(720, 230).yRange(-0.05, 1.05);
    for (auto& r : results) {
      std::map<int, std::pair<double, int>> by_level;  // level → (sum survived, count)
      std::map<int, double> value;
      for (auto& t : r.trials)
        if (t.category == info.name) {
          by_level[t.level].first += t.survived;
          by_level[t.level].second += 1;
          value[t.level] = t.value;
        }
      Series s;
      s.label = r.controller;
      for (auto& [lvl, sc] : by_level) {
        s.x.push_back(value[lvl]);
        s.y.push_back(sc.first / sc.second);
      }
      // Line and dots at the measured levels, in the controller's own colour.
      static const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"};
      s.color = colors[(&r - results.data()) % 4];
      Series dots = s;
      dots.label.clear();
      dots.markers = true;
      dots.width = 2.0;
      p.add(s).add(dots);
    }
    panels.push_back(p);
  }
  writeStack(io::joinPath(dir, "robustness_levels.svg"), panels,
                     "Survival per disturbance level (model: share of parameters)");
}

}  // namespace

void writeRobustness(const std::string& dir, const std::vector<scenario::RobustnessResult>& results,
                     const scenario::RobustnessConfig& c, const std::string& base_scenario) {
  io::ensureDirectory(dir);
  writeRobustnessCsv(dir, results);
  writeRobustnessSummary(dir, results, c, base_scenario);
  writeRobustnessPictures(dir, results);
}

}  // namespace biped::report
