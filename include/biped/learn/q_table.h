#pragma once
// The Q-table of a tabular learner over a StateGrid and a discrete action set, and its
// file (policy.qtable). The table owns its values (float, cells × actions, action
// fastest); the file adds what is needed to run it safely elsewhere: control period,
// the training model's hash and YAML (so differences can be named), the training
// config, a version, and a checksum.
//
// File layout (little-endian): "BQTABLE\n" (8 bytes), u32 format version, u32 header
// length, the header (YAML text: grid edges, actions, dt, model, training config),
// u64 value count, float32 values, u64 FNV-1a checksum of every byte before it.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/learn/state_grid.h"
#include "biped/plant/plant.h"

namespace biped::learn {

// The action set: every (ankle, knee) torque pair of two level lists.
std::vector<Torque2> makeActions(const std::vector<double>& ankle, const std::vector<double>& knee);

class QTable {
 public:
  QTable() = default;
  QTable(StateGrid grid, std::vector<Torque2> actions, float init = 0.0f);

  const StateGrid& grid() const { return grid_; }
  const std::vector<Torque2>& actions() const { return actions_; }
  size_t cells() const { return grid_.cells(); }
  size_t actionCount() const { return actions_.size(); }
  float* row(size_t cell) { return values_.data() + cell * actions_.size(); }
  const float* row(size_t cell) const { return values_.data() + cell * actions_.size(); }
  std::vector<float>& values() { return values_; }
  const std::vector<float>& values() const { return values_; }

  // argmax_a Q[cell, a]; ties go to the smallest torque (|τ1| + |τ2|), then the lower
  // index, so a never-visited cell commands the gentlest action.
  size_t greedy(size_t cell) const;
  float maxValue(size_t cell) const;

  // The same through features (multilinear or box): Q(x, a) = Σ w_i Q[row_i, a].
  float value(const Features& f, size_t action) const;
  // Every action's value into q (actionCount() floats).
  void values(const Features& f, float* q) const;
  size_t greedy(const Features& f) const;
  float maxValue(const Features& f) const;
  // greedy(f), leaving every action's value in q (actionCount() floats), so that
  // maxOf(q) = maxValue(f) without reading the rows again.
  size_t greedy(const Features& f, float* q) const;
  float maxOf(const float* q) const;
  // Index of the action with the smallest |τ1| + |τ2| (ties: the lower index).
  size_t gentlest() const { return preference_.empty() ? 0 : preference_[0]; }
  // The command at f: the greedy action, or (parabolic) its ankle torque moved to the
  // vertex of the parabola through the values of it and its two neighbouring ankle
  // levels at the same knee torque (the learned values read between the levels).
  Torque2 command(const Features& f, bool parabolic) const;
  // The value at that vertex (the largest value a refined command reaches), from the
  // values q of every action: the backup of a table that commands refined torques.
  float refinedMaxOf(const float* q) const;
  // The value a backup takes from q: refinedMaxOf (parabolic) or maxOf.
  float backupOf(const float* q, bool parabolic) const { return parabolic ? refinedMaxOf(q) : maxOf(q); }

 private:
  // The greedy action a's ankle torque refined by the parabola through its neighbours'
  // values, and the parabola's value there (a itself where it has no two neighbours).
  struct Refined {
    Torque2 command;
    double value;
  };
  Refined refine(const float* q, size_t a) const;
  // The best action of one row of values; ties go to the earlier action in preference_.
  size_t argmaxPreferred(const float* q) const;
  StateGrid grid_;
  std::vector<Torque2> actions_;
  std::vector<size_t> preference_;  // action indices by increasing |torque|
  static constexpr size_t kNoLevel = static_cast<size_t>(-1);
  std::vector<size_t> below_, above_;  // the next lower / higher ankle level at the same knee torque (kNoLevel: none)
  std::vector<float> values_;
};

// Provenance carried by a policy file.
struct PolicyInfo {
  double dt = 0.02;             // s, the control period the table was learned at
  std::string model_hash;       // modelHashHex of the training model
  std::string model_yaml;       // modelToYaml of the training model
  std::string config_yaml;      // the resolved training config
  long seed = 0;
  long episodes = 0;            // training episodes behind the table
  long env_steps = 0;           // environment steps behind the table
};

struct Policy {
  QTable table;
  PolicyInfo info;
};

// Version 1: box grids. Version 2 adds multilinear interpolation and the previous-
// command axis (written only when a table uses them, so version-1 tables keep their bytes).
constexpr uint32_t kPolicyFormatVersion = 2;

std::string encodePolicy(const Policy& p);
// Throws InputError naming `source` on a file that is not a policy, is truncated,
// fails its checksum, has an unknown version or an inconsistent layout.
Policy decodePolicy(const std::string& bytes, const std::string& source);
void writePolicy(const std::string& path, const Policy& p);  // atomic
Policy readPolicy(const std::string& path);

// FNV-1a 64 of a byte range.
uint64_t fnv1a64(const char* data, size_t n, uint64_t h = 0xcbf29ce484222325ULL);

}  // namespace biped::learn
