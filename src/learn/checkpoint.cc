// Training checkpoints (learn/trainer.h): a YAML header with every counter, progress
// row and check, the model hash and the resolved config, then the table and the best
// table as little-endian floats, and an FNV-1a checksum over everything before it.
#include <yaml-cpp/yaml.h>

#include <cstring>
#include <sstream>

#include "biped/core/error.h"
#include "biped/io/csv.h"
#include "biped/io/format.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "io/yaml_fields.h"
#include "learn/little_endian.h"

namespace biped::learn {

namespace {

const char kCheckpointMagic[8] = {'B', 'Q', 'C', 'H', 'K', 'P', 'T', '\n'};
constexpr uint32_t kCheckpointVersion = 2;  // 2: checks carry their amplitude

using le::putU32;
using le::putU64;
void putFloats(std::string& s, const std::vector<float>& v) {
  putU64(s, v.size());
  const size_t at = s.size();
  s.resize(at + 4 * v.size());
  if (!v.empty()) std::memcpy(&s[at], v.data(), 4 * v.size());  // little-endian hosts only
}

std::string num(double v) { return io::formatDouble(v); }

}  // namespace

std::string Trainer::checkpoint() const {
  std::ostringstream h;
  h << "episode: " << episode_ << "\n";
  h << "env_steps: " << env_steps_ << "\n";
  h << "longest: " << longest_ << "\n";
  h << "block: [" << block_n_ << ", " << num(block_steps_) << ", " << num(block_return_) << ", "
    << num(block_time_) << "]\n";
  h << "best: [" << num(best_score_) << ", " << best_episode_ << ", " << best_env_steps_ << "]\n";
  h << "progress:\n";
  for (const auto& r : rows_)
    h << "  - [" << r.episode << ", " << num(r.steps) << ", " << num(r.ret) << ", " << num(r.epsilon)
      << ", " << num(r.alpha) << ", " << num(r.balance_time) << ", " << r.env_steps << "]\n";
  h << "checks:\n";
  for (const auto& c : checks_) {
    h << "  - [" << c.episode << ", " << num(c.score) << ", " << num(c.amplitude);
    for (double s : c.success) h << ", " << num(s);
    h << "]\n";
  }
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "model_hash" << YAML::Value << YAML::DoubleQuoted << model_hash_;
  e << YAML::Key << "config" << YAML::Value << YAML::Literal << trainConfigToYaml(config_);
  e << YAML::Key << "state" << YAML::Value << YAML::Literal << h.str();
  e << YAML::EndMap;
  const std::string header = std::string(e.c_str()) + "\n";
  std::string out(kCheckpointMagic, 8);
  putU32(out, kCheckpointVersion);
  putU32(out, static_cast<uint32_t>(header.size()));
  out += header;
  putFloats(out, table_.values());
  putFloats(out, best_values_);
  putU64(out, fnv1a64(out.data(), out.size()));
  return out;
}

void Trainer::restore(const std::string& s, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  if (s.size() < 24 || std::memcmp(s.data(), kCheckpointMagic, 8) != 0)
    fail("not a biped training checkpoint");
  if (le::get(s, 8, 4) != kCheckpointVersion) fail("checkpoint format version not readable by this build");
  if (le::get(s, s.size() - 8, 8) != fnv1a64(s.data(), s.size() - 8))
    fail("corrupt checkpoint (checksum mismatch); delete it to start over");
  const size_t hlen = le::get(s, 12, 4);
  if (16 + hlen + 8 > s.size()) fail("truncated checkpoint");
  YAML::Node root = io::parseYaml(s.substr(16, hlen), source);
  if (root["model_hash"].as<std::string>() != model_hash_)
    fail("checkpoint of another model (hash " + root["model_hash"].as<std::string>() + ", this model " +
         model_hash_ + "); resume with the same model, or start over without the checkpoint");
  if (root["config"].as<std::string>() != trainConfigToYaml(config_))
    fail("checkpoint of another training config (see its config: section); resume with the same "
         "config, seed and overrides, or start over without the checkpoint");
  YAML::Node st = YAML::Load(root["state"].as<std::string>());
  size_t at = 16 + hlen;
  auto floats = [&](std::vector<float>& v) {
    if (at + 8 > s.size() - 8) fail("truncated checkpoint");
    const size_t n = le::get(s, at, 8);
    at += 8;
    if (at + 4 * n > s.size() - 8) fail("truncated checkpoint");
    v.resize(n);
    if (n) std::memcpy(v.data(), &s[at], 4 * n);
    at += 4 * n;
  };
  std::vector<float> values, best;
  floats(values);
  floats(best);
  if (values.size() != table_.values().size()) fail("checkpoint table size does not match the config");
  try {
    episode_ = st["episode"].as<long>();
    env_steps_ = st["env_steps"].as<long>();
    longest_ = st["longest"].as<long>();
    block_n_ = st["block"][0].as<long>();
    block_steps_ = st["block"][1].as<double>();
    block_return_ = st["block"][2].as<double>();
    block_time_ = st["block"][3].as<double>();
    best_score_ = st["best"][0].as<double>();
    best_episode_ = st["best"][1].as<long>();
    best_env_steps_ = st["best"][2].as<long>();
    rows_.clear();
    for (const auto& r : st["progress"]) {
      ProgressRow p;
      p.episode = r[0].as<long>();
      p.steps = r[1].as<double>();
      p.ret = r[2].as<double>();
      p.epsilon = r[3].as<double>();
      p.alpha = r[4].as<double>();
      p.balance_time = r[5].as<double>();
      p.env_steps = r[6].as<long>();
      rows_.push_back(p);
    }
    checks_.clear();
    for (const auto& r : st["checks"]) {
      CheckRow c;
      c.episode = r[0].as<long>();
      c.score = r[1].as<double>();
      c.amplitude = r[2].as<double>();
      for (size_t i = 3; i < r.size(); ++i) c.success.push_back(r[i].as<double>());
      checks_.push_back(c);
    }
  } catch (const YAML::Exception& e) {
    fail(std::string("corrupt checkpoint state: ") + e.what());
  }
  table_.values() = values;
  best_values_ = best;
}

}  // namespace biped::learn
