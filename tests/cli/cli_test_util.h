#pragma once
// Runs build/biped as a user would and captures exit code and output.
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>

namespace biped::testing {

struct RunResult {
  int code = -1;
  std::string out;  // stdout and stderr, interleaved
};

inline RunResult runBiped(const std::string& args) {
  const std::string cmd = std::string("cd ") + BIPED_SOURCE_DIR + " && " + BIPED_EXE + " " + args + " 2>&1";
  RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    r.out = "popen failed: " + cmd;
    return r;  // code stays -1: every caller's exit-code check fails
  }
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string tempDir(const std::string& name) {
  std::string dir = std::string("/tmp/biped-test-") + name + "-" + std::to_string(::getpid());
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  return dir;
}

inline bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace biped::testing
