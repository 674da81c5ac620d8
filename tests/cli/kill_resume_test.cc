// A training killed with SIGKILL and resumed from its last checkpoint ends with the
// same policy.qtable bytes as an uninterrupted run with the same seed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli_test_util.h"

namespace biped {
namespace {

using testing::exists;
using testing::runBiped;

// Long enough (a few seconds) that the kill lands mid-run, with frequent checkpoints.
const std::string kTrainArgs =
    "train --model models/paper_biped.yaml --seed 5 --set episodes=25000 --set checkpoint_every=500 "
    "--set learning.planning.every=0 --set learning.alpha.start=0.2 --set check.every=10000";

TEST(KillResume, SigkillThenResumeGivesTheUninterruptedBytes) {
  const std::string dir = testing::tempDir("killresume");
  auto r = runBiped(kTrainArgs + " --out " + dir + "/whole");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string whole = testing::slurp(dir + "/whole/policy.qtable");
  ASSERT_FALSE(whole.empty());

  const std::string out = dir + "/killed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::chdir(BIPED_SOURCE_DIR);
    ::execl("/bin/sh", "sh", "-c", (std::string(BIPED_EXE) + " " + kTrainArgs + " --out " + out +
                                    " >/dev/null 2>&1").c_str(),
            nullptr);
    ::_exit(127);
  }
  // Kill it hard once it has written a checkpoint, before it has finished.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!exists(out + "/checkpoint.qckpt") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGKILL);
  ::system(("pkill -9 -f -- '--out " + out + "' 2>/dev/null").c_str());
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(exists(out + "/checkpoint.qckpt"));
  ASSERT_FALSE(exists(out + "/policy.qtable")) << "the run finished before the kill; make it longer";

  r = runBiped(kTrainArgs + " --out " + out + " --resume");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(testing::slurp(out + "/policy.qtable") == whole)
      << "resumed policy differs from the uninterrupted one";
}

}  // namespace
}  // namespace biped
