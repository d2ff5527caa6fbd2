// Counter-based random numbers: a well-mixed hash of a key, so a value depends
// only on what it is for (a particle id, a step), never on the rank or thread.
#pragma once
#include <cstdint>

#include "backend/exec.hpp"

namespace floe {

/// \brief splitmix64 of a 64-bit key.
FLOE_HD inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// \brief A number in [0, 1) from a key.
FLOE_HD inline double unit_random(std::uint64_t key) {
  return double(mix64(key) >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace floe
