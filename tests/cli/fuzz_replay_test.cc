// Replays the fuzz corpus seeds and every saved fuzz finding (tests/data/fuzz/<target>/)
// through the readers: each input must parse or be refused with InputError.
#include <dirent.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/model/model_yaml.h"

namespace biped {
namespace {

std::vector<std::string> filesIn(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') out.push_back(dir + "/" + e->d_name);
    ::closedir(d);
  }
  return out;
}

std::vector<std::string> inputsFor(const std::string& target) {
  auto a = filesIn(std::string(BIPED_SOURCE_DIR) + "/tests/fuzz/corpus/" + target);
  auto b = filesIn(std::string(BIPED_TEST_DATA) + "/fuzz/" + target);
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(FuzzReplay, CsvInputsParseOrAreRefused) {
  auto inputs = inputsFor("csv");
  ASSERT_FALSE(inputs.empty());
  for (const auto& f : inputs) {
    try {
      io::CsvTable::parse(io::readFile(f), f);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

TEST(FuzzReplay, ModelInputsParseOrAreRefused) {
  auto inputs = inputsFor("model_yaml");
  ASSERT_FALSE(inputs.empty());
  for (const auto& f : inputs) {
    try {
      parseModel(io::readFile(f), f);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace biped
