#pragma once
// Helpers shared by the report tests: scratch directories, files, a trajectory, a browser.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "biped/report/plots.h"

namespace biped::report::test {

// A fresh, empty directory under /tmp named after the test and this process.
inline std::string tmpDir(const std::string& name) {
  const std::string d = "/tmp/biped-report-test-" + name + "-" + std::to_string(::getpid());
  const int rc = std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  EXPECT_EQ(rc, 0) << d;
  return d;
}

inline void put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

inline std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

// 2 s of a damped sway at 50 Hz, a held torque, and the trunk mass stepping 4 -> 8.5 kg.
inline TrajectoryData dampedTrajectory() {
  TrajectoryData d;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.02, a = 0.03 * std::exp(-t) * std::cos(6 * t);
    d.t.push_back(t);
    d.theta1.push_back(a);
    d.theta2.push_back(-a);
    d.omega1.push_back(-0.18 * std::exp(-t));
    d.omega2.push_back(0);
    d.tau1.push_back(i % 10 < 5 ? 0.5 : -0.5);
    d.tau2.push_back(0);
    d.trunk_mass.push_back(i < 50 ? 4.0 : 8.5);
  }
  return d;
}

// The same trajectory as a trajectory CSV (docs/formats.md).
inline std::string trajectoryCsv(const TrajectoryData& d) {
  std::string s = "time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass\n";
  for (size_t i = 0; i < d.t.size(); ++i)
    s += std::to_string(d.t[i]) + "," + std::to_string(d.theta1[i]) + "," + std::to_string(d.theta2[i]) + "," +
         std::to_string(d.omega1[i]) + "," + std::to_string(d.omega2[i]) + "," + std::to_string(d.tau1[i]) + "," +
         std::to_string(d.tau2[i]) + "," + std::to_string(d.trunk_mass[i]) + "\n";
  return s;
}

// Debian's chromium (or another Chrome) in PATH, or "".
inline std::string findBrowser() {
  for (const char* b : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string cmd = std::string("command -v ") + b + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return b;
  }
  return "";
}

// Headless Chromium as the machine's notes say it works here (root, closed network): no
// sandbox, no GPU, no background networking, a fresh profile. `action` is --dump-dom or
// --screenshot=PNG; returns what the browser printed on stdout.
inline std::string runBrowser(const std::string& browser, const std::string& html, const std::string& action,
                              const std::string& window = "1200,1600") {
  const std::string profile = html + ".profile";
  const std::string cmd = "timeout 90 " + browser +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                          "--disable-background-networking --disable-component-update --disable-sync "
                          "--user-data-dir='" + profile + "' --window-size=" + window + " " + action +
                          " 'file://" + html + "' 2>/dev/null";
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    ADD_FAILURE() << "popen failed: " << cmd;
    return out;
  }
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ::pclose(p);
  std::system(("rm -rf '" + profile + "'").c_str());
  return out;
}

}  // namespace biped::report::test
