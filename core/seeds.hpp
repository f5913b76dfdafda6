#pragma once
// Every random draw comes from a seed: each trial, image and noise sample gets its own seed derived
// from (scenario seed, trial, step, camera, ...) by hashing, so a result depends only on those
// numbers, never on the order in which workers happen to run or on the platform.
#include <cstdint>
#include <initializer_list>

namespace sm7 {

// splitmix64's finaliser (Steele, Lea and Flood 2014): a bijective 64-bit mix. The one copy in the
// project; kept here rather than taken from a library because the exact constants define every
// seed the project has ever written.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// The seed at `path` below `base`: derive_seed(scenario seed, {trial}), derive_seed(trial seed,
// {stream, step, camera}).
inline std::uint64_t derive_seed(std::uint64_t base, std::initializer_list<std::uint64_t> path) {
  std::uint64_t s = mix64(base);
  for (const std::uint64_t p : path) s = mix64(s ^ mix64(p + 0x632BE59BD9B4E019ULL));
  return s;
}

}  // namespace sm7
