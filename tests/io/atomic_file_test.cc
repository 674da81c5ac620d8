// io::writeFileAtomic / readFile: whole or nothing, even when the writer is killed
// mid-write; errors name the path.
#include <gtest/gtest.h>

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "biped/io/atomic_file.h"
#include "biped/core/error.h"

namespace biped::io {
namespace {

std::string tempDir(const std::string& name) {
  const std::string dir = "/tmp/biped-io-test-" + name + "-" + std::to_string(::getpid());
  std::system(("rm -rf " + dir).c_str());
  ensureDirectory(dir + "/sub/deeper");
  return dir;
}

int filesIn(const std::string& dir) {
  int n = 0;
  DIR* d = ::opendir(dir.c_str());
  while (dirent* e = ::readdir(d))
    if (e->d_name[0] != '.') ++n;
  ::closedir(d);
  return n;
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporaryFiles) {
  const std::string dir = tempDir("write");
  const std::string path = joinPath(dir, "out.txt");
  writeFileAtomic(path, "first");
  EXPECT_EQ(readFile(path), "first");
  writeFileAtomic(path, {"sec", "", "ond"});
  EXPECT_EQ(readFile(path), "second");
  writeFileAtomic(path, "");
  EXPECT_EQ(readFile(path), "");
  EXPECT_EQ(filesIn(dir), 2);  // out.txt and sub/
  EXPECT_EQ(joinPath(dir + "/", "x"), dir + "/x");
  EXPECT_EQ(joinPath("", "x"), "x");
}

TEST(AtomicFile, ErrorsNameThePathAndLeaveNothing) {
  const std::string dir = tempDir("errors");
  try {
    writeFileAtomic(dir + "/missing/out.txt", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/missing/out.txt: cannot write"), std::string::npos);
  }
  EXPECT_THROW(readFile(dir + "/nope.txt"), InputError);
  EXPECT_THROW(readFile(dir), InputError);  // a directory is not a file
  writeFileAtomic(dir + "/plain", "x");
  EXPECT_THROW(ensureDirectory(dir + "/plain"), std::runtime_error);
}

TEST(AtomicFile, AWriterKilledAtAnyMomentLeavesOldOrNewContentWhole) {
  const std::string dir = tempDir("kill");
  const std::string path = joinPath(dir, "big.txt");
  const std::string a(4 << 20, 'a'), b(6 << 20, 'b');
  writeFileAtomic(path, a);
  for (int round = 0; round < 8; ++round) {
    const pid_t child = ::fork();
    if (child == 0) {
      for (;;) {
        writeFileAtomic(path, b);
        writeFileAtomic(path, a);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(15 + 11 * round));
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    const std::string now = readFile(path);
    ASSERT_TRUE(now == a || now == b) << "round " << round << ": " << now.size() << " bytes";
  }
}

TEST(ReadFile, ReadsLargeAndNonRegularFiles) {
  const std::string dir = tempDir("read");
  std::string big(3 << 20, 'x');
  for (size_t i = 0; i < big.size(); i += 4096) big[i] = static_cast<char>('a' + i % 26);
  writeFileAtomic(dir + "/big", big);
  EXPECT_EQ(readFile(dir + "/big"), big);
  EXPECT_FALSE(readFile("/proc/self/status").empty());  // size 0 in stat, content on read
}

}  // namespace
}  // namespace biped::io
