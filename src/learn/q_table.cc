#include "biped/learn/q_table.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include <Eigen/Core>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "learn/little_endian.h"

namespace biped::learn {

std::vector<Torque2> makeActions(const std::vector<double>& ankle, const std::vector<double>& knee) {
  std::vector<Torque2> out;
  for (double k : knee)
    for (double a : ankle) out.emplace_back(a, k);
  return out;
}

QTable::QTable(StateGrid grid, std::vector<Torque2> actions, float init)
    : grid_(std::move(grid)), actions_(std::move(actions)) {
  preference_.resize(actions_.size());
  std::iota(preference_.begin(), preference_.end(), 0);
  std::stable_sort(preference_.begin(), preference_.end(), [&](size_t a, size_t b) {
    return actions_[a].cwiseAbs().sum() < actions_[b].cwiseAbs().sum();
  });
  values_.assign(grid_.cells() * actions_.size(), init);
  below_.assign(actions_.size(), kNoLevel);
  above_.assign(actions_.size(), kNoLevel);
  for (size_t a = 0; a < actions_.size(); ++a)
    for (size_t b = 0; b < actions_.size(); ++b) {
      if (actions_[b][1] != actions_[a][1]) continue;
      const double t = actions_[b][0];
      if (t < actions_[a][0] && (below_[a] == kNoLevel || t > actions_[below_[a]][0])) below_[a] = b;
      if (t > actions_[a][0] && (above_[a] == kNoLevel || t < actions_[above_[a]][0])) above_[a] = b;
    }
}

QTable::Refined QTable::refine(const float* q, size_t a) const {
  Refined out{actions_[a], q[a]};
  if (below_[a] == kNoLevel || above_[a] == kNoLevel) return out;
  // The parabola y = y1 + p s + c s² (s = τ − x1) through the greedy level and its two
  // neighbours; y1 is the largest of the three, so a concave one peaks within [x0, x2].
  const double x1 = actions_[a][0], y1 = q[a];
  const double d0 = actions_[below_[a]][0] - x1, d2 = actions_[above_[a]][0] - x1;
  const double s0 = (q[below_[a]] - y1) / d0, s2 = (q[above_[a]] - y1) / d2;
  const double c = (s0 - s2) / (d0 - d2), p = s0 - c * d0;
  if (!(c < 0)) return out;
  const double s = std::min(d2, std::max(d0, -p / (2.0 * c)));
  out.command[0] = x1 + s;
  out.value = y1 + p * s + c * s * s;
  return out;
}

Torque2 QTable::command(const Features& f, bool parabolic) const {
  float q[1024];
  const size_t a = greedy(f, q);
  return parabolic ? refine(q, a).command : actions_[a];
}

float QTable::refinedMaxOf(const float* q) const {
  return static_cast<float>(refine(q, argmaxPreferred(q)).value);
}

size_t QTable::argmaxPreferred(const float* q) const {
  size_t best = preference_[0];
  float v = q[best];
  for (size_t i = 1; i < preference_.size(); ++i) {
    const size_t a = preference_[i];
    if (q[a] > v) { v = q[a]; best = a; }
  }
  return best;
}

size_t QTable::greedy(size_t cell) const { return argmaxPreferred(row(cell)); }

float QTable::maxValue(size_t cell) const { return maxOf(row(cell)); }

float QTable::value(const Features& f, size_t action) const {
  float v = 0.0f;
  for (int i = 0; i < f.count; ++i) v += f.weight[i] * row(f.row[i])[action];
  return v;
}

void QTable::values(const Features& f, float* q) const {
  const size_t na = actions_.size();
  if (f.count == 1) {
    std::copy(row(f.row[0]), row(f.row[0]) + na, q);
    return;
  }
  // Row by row, each action's sum in the rows' order: the same float operations as
  // one action at a time (value()), four actions per instruction (Eigen's packets;
  // without FMA the products and sums round exactly as scalar code).
  Eigen::Map<Eigen::ArrayXf> out(q, static_cast<Eigen::Index>(na));
  out.setZero();
  for (int i = 0; i < f.count; ++i) {
    const float w = f.weight[i];
    if (w == 0.0f) continue;
    out += w * Eigen::Map<const Eigen::ArrayXf>(row(f.row[i]), static_cast<Eigen::Index>(na));
  }
}

size_t QTable::greedy(const Features& f, float* q) const {
  values(f, q);
  return argmaxPreferred(q);
}

float QTable::maxOf(const float* q) const { return *std::max_element(q, q + actions_.size()); }

size_t QTable::greedy(const Features& f) const {
  if (f.count == 1) return greedy(f.row[0]);
  float q[1024];
  return greedy(f, q);
}

float QTable::maxValue(const Features& f) const {
  if (f.count == 1) return maxValue(f.row[0]);
  float q[1024];
  values(f, q);
  return maxOf(q);
}

uint64_t fnv1a64(const char* data, size_t n, uint64_t h) {
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

namespace {

const char kMagic[8] = {'B', 'Q', 'T', 'A', 'B', 'L', 'E', '\n'};

using le::getU32;
using le::getU64;
using le::putU32;
using le::putU64;

std::string num(double v) { return io::formatDouble(v); }

void emitList(YAML::Emitter& e, const std::vector<double>& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << num(x);
  e << YAML::EndSeq;
}

std::string headerYaml(const Policy& p) {
  const StateGrid& g = p.table.grid();
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "biped-qtable";
  e << YAML::Key << "dt" << YAML::Value << num(p.info.dt);
  e << YAML::Key << "coordinates" << YAML::Value << coordinatesName(g.coordinateKind());
  e << YAML::Key << "edges" << YAML::Value << YAML::BeginMap;
  const auto& names = axisNames(g.coordinateKind());
  for (int i = 0; i < 4; ++i) {
    e << YAML::Key << names[i] << YAML::Value;
    emitList(e, g.edges(i));
  }
  if (g.hasMassAxis()) {
    e << YAML::Key << "trunk_mass" << YAML::Value;
    emitList(e, g.edges(4));
  }
  e << YAML::EndMap;
  if (g.coordinateKind() == Coordinates::kEigen) {
    e << YAML::Key << "transforms" << YAML::Value << YAML::BeginSeq;
    for (const auto& T : g.transforms()) {
      std::vector<double> v;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) v.push_back(T(i, j));
      emitList(e, v);
    }
    e << YAML::EndSeq;
  }
  if (g.interpolates())
    e << YAML::Key << "interpolation" << YAML::Value << interpolationName(g.options().interpolation);
  if (g.hasPreviousCommand()) {
    e << YAML::Key << "previous_command" << YAML::Value;
    emitList(e, g.options().previous_command_edges);
  }
  e << YAML::Key << "cells" << YAML::Value << g.cells();
  e << YAML::Key << "actions" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : p.table.actions()) emitList(e, {a[0], a[1]});
  e << YAML::EndSeq;
  e << YAML::Key << "seed" << YAML::Value << p.info.seed;
  e << YAML::Key << "episodes" << YAML::Value << p.info.episodes;
  e << YAML::Key << "env_steps" << YAML::Value << p.info.env_steps;
  e << YAML::Key << "model_hash" << YAML::Value << YAML::DoubleQuoted << p.info.model_hash;
  e << YAML::Key << "model" << YAML::Value << YAML::Literal << p.info.model_yaml;
  e << YAML::Key << "training_config" << YAML::Value << YAML::Literal << p.info.config_yaml;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace

std::string encodePolicy(const Policy& p) {
  const std::string header = headerYaml(p);
  std::string out(kMagic, 8);
  const bool v2 = p.table.grid().interpolates() || p.table.grid().hasPreviousCommand();
  putU32(out, v2 ? kPolicyFormatVersion : 1);
  putU32(out, static_cast<uint32_t>(header.size()));
  out += header;
  const auto& v = p.table.values();
  putU64(out, v.size());
  const size_t at = out.size();
  out.resize(at + 4 * v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    uint32_t bits;
    std::memcpy(&bits, &v[i], 4);
    for (int b = 0; b < 4; ++b) out[at + 4 * i + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  putU64(out, fnv1a64(out.data(), out.size()));
  return out;
}

namespace {

// The file's framing around the header: signature, version, lengths and checksum.
struct PolicyFraming {
  uint32_t version = 0;
  uint32_t hlen = 0;    // header bytes
  uint64_t count = 0;   // values
};

PolicyFraming checkFraming(const std::string& s, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw InputError(source + ": " + what); };
  if (s.size() < 8 || std::memcmp(s.data(), kMagic, 8) != 0)
    fail("not a biped policy file (no BQTABLE signature; expected a policy.qtable written by biped train)");
  if (s.size() < 16) fail("truncated policy file (" + std::to_string(s.size()) + " bytes)");
  const uint32_t version = getU32(s, 8);
  if (version != 1 && version != kPolicyFormatVersion)
    fail("policy format version " + std::to_string(version) + " is not readable by this build (reads " +
         std::to_string(kPolicyFormatVersion) + ")");
  const uint32_t hlen = getU32(s, 12);
  if (s.size() < 16 + static_cast<size_t>(hlen) + 8)
    fail("truncated policy file (header of " + std::to_string(hlen) + " bytes, file has " +
         std::to_string(s.size()) + ")");
  const uint64_t count = getU64(s, 16 + hlen);
  const size_t expected = 16 + static_cast<size_t>(hlen) + 8 + 4 * count + 8;
  if (count > (uint64_t{1} << 34) || s.size() < expected)
    fail("truncated policy file (" + std::to_string(s.size()) + " bytes, the header announces " +
         std::to_string(expected) + ")");
  if (s.size() > expected)
    fail("corrupt policy file (" + std::to_string(s.size() - expected) + " unexpected bytes at the end)");
  const uint64_t stored = getU64(s, expected - 8);
  if (stored != fnv1a64(s.data(), expected - 8))
    fail("corrupt policy file (checksum mismatch: changed or damaged after it was written)");
  return {version, hlen, count};
}

// The header's state grid: coordinates, edges, eigen transforms, interpolation and
// previous-command bins, checked against its cell count.
StateGrid readPolicyGrid(io::FieldReader& r, uint32_t version) {
  Coordinates coords;
  try {
    coords = parseCoordinates(r.string("coordinates"));
  } catch (const std::invalid_argument& e) {
    r.fail("coordinates", e.what());
  }
  std::array<std::vector<double>, 4> edges;
  std::vector<double> mass_edges;
  {
    io::FieldReader e = r.child("edges");
    const auto& names = axisNames(coords);
    for (int i = 0; i < 4; ++i) edges[i] = e.numbers(names[i]);
    mass_edges = e.numbers("trunk_mass", std::vector<double>{});
    e.finish();
  }
  std::vector<Eigen::Matrix4d> transforms;
  if (coords == Coordinates::kEigen) {
    YAML::Node t = r.raw("transforms");
    if (!t.IsSequence()) r.fail("transforms", "expected a list of 4x4 matrices (16 numbers each)");
    for (size_t k = 0; k < t.size(); ++k) {
      Eigen::Matrix4d T;
      if (!t[k].IsSequence() || t[k].size() != 16) r.fail("transforms", "expected 16 numbers per matrix");
      try {
        for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = t[k][i].as<double>();
      } catch (const YAML::Exception&) {
        r.fail("transforms", "element " + std::to_string(k) + ": expected numbers");
      }
      transforms.push_back(T);
    }
  }
  GridOptions options;
  if (version >= 2) {
    if (r.has("interpolation")) {
      try {
        options.interpolation = parseInterpolation(r.string("interpolation"));
      } catch (const std::invalid_argument&) {
        r.fail("interpolation", "expected 'multilinear' or 'quadratic'");
      }
      options.interpolate = true;
    }
    options.previous_command_edges = r.numbers("previous_command", std::vector<double>{});
  }
  StateGrid grid;
  try {
    grid = StateGrid(coords, edges, mass_edges, transforms, options);
  } catch (const std::invalid_argument& e) {
    r.fail("edges", e.what());
  }
  const long cells = r.integer("cells", std::nullopt, 1);
  if (static_cast<size_t>(cells) != grid.cells())
    r.fail("cells", "the edges make " + std::to_string(grid.cells()) + " cells, the header says " +
                        std::to_string(cells));
  return grid;
}

// The header's action list, [tau1, tau2] pairs.
std::vector<Torque2> readPolicyActions(io::FieldReader& r) {
  std::vector<Torque2> actions;
  YAML::Node a = r.raw("actions");
  if (!a.IsSequence() || a.size() == 0) r.fail("actions", "expected a list of [tau1, tau2] pairs");
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].IsSequence() || a[i].size() != 2)
      r.fail("actions", "element " + std::to_string(i) + ": expected [tau1, tau2]");
    try {
      actions.emplace_back(a[i][0].as<double>(), a[i][1].as<double>());
    } catch (const YAML::Exception&) {
      r.fail("actions", "element " + std::to_string(i) + ": expected two numbers");
    }
    if (!actions.back().allFinite()) r.fail("actions", "element " + std::to_string(i) + ": not finite");
  }
  return actions;
}

}  // namespace

Policy decodePolicy(const std::string& s, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw InputError(source + ": " + what); };
  const PolicyFraming framing = checkFraming(s, source);
  const uint32_t hlen = framing.hlen;
  const uint64_t count = framing.count;
  const std::string header = s.substr(16, hlen);
  io::FieldReader r(io::parseYaml(header, source + " (header)"), source + " (header)");
  if (r.string("format") != "biped-qtable") r.fail("format", "expected 'biped-qtable'");
  Policy p;
  p.info.dt = r.positive("dt");
  StateGrid grid = readPolicyGrid(r, framing.version);
  std::vector<Torque2> actions = readPolicyActions(r);
  p.info.seed = r.integer("seed", 0L);
  p.info.episodes = r.integer("episodes", 0L);
  p.info.env_steps = r.integer("env_steps", 0L);
  p.info.model_hash = r.string("model_hash");
  p.info.model_yaml = r.string("model");
  p.info.config_yaml = r.string("training_config", std::string());
  r.finish();
  if (count != grid.cells() * actions.size())
    fail("layout mismatch: " + std::to_string(count) + " values for " + std::to_string(grid.cells()) +
         " cells x " + std::to_string(actions.size()) + " actions");
  p.table = QTable(std::move(grid), std::move(actions));
  auto& v = p.table.values();
  const size_t at = 16 + hlen + 8;
  for (size_t i = 0; i < v.size(); ++i) {
    const uint32_t bits = getU32(s, at + 4 * i);
    std::memcpy(&v[i], &bits, 4);
    if (!std::isfinite(v[i])) fail("corrupt policy file (value " + std::to_string(i) + " is not finite)");
  }
  return p;
}

void writePolicy(const std::string& path, const Policy& p) { io::writeFileAtomic(path, encodePolicy(p)); }

Policy readPolicy(const std::string& path) { return decodePolicy(io::readFile(path), path); }

}  // namespace biped::learn
