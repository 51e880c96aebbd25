// Independent seeds derived from one: the index-th output of splitmix64 (Steele, Lea and Flood
// 2014) started at `seed`. Nearby seeds give unrelated streams, where seed + k would make the
// runs at seed and seed + 1 share all but one of their draws.
#pragma once

#include <cstdint>

namespace demcal {

constexpr std::uint64_t splitmix64_output(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + (index + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace demcal
