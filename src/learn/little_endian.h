#pragma once
// Little-endian integers in byte strings: the binary formats of learn/ (policy.qtable,
// checkpoints) write their counts, lengths and hashes with these, whatever the host.
#include <cstdint>
#include <string>

namespace biped::learn::le {

// Appends the low `bytes` bytes of v, least significant first.
inline void put(std::string& s, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void putU32(std::string& s, uint32_t v) { put(s, v, 4); }
inline void putU64(std::string& s, uint64_t v) { put(s, v, 8); }

// Reads `bytes` bytes at `at` (the caller has checked the length).
inline uint64_t get(const std::string& s, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}
inline uint32_t getU32(const std::string& s, size_t at) { return static_cast<uint32_t>(get(s, at, 4)); }
inline uint64_t getU64(const std::string& s, size_t at) { return get(s, at, 8); }

}  // namespace biped::learn::le
