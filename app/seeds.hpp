#pragma once
// Every random draw comes from the scenario's seed: each trial, image and noise sample gets its own
// seed derived from (scenario seed, trial, step, camera, ...) by hashing, so a result depends only on
// those numbers, never on the order in which workers happen to run.
#include <cstdint>
#include <initializer_list>

namespace sm7::app {

// splitmix64's finaliser: a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

inline std::uint64_t derive_seed(std::uint64_t base, std::initializer_list<std::uint64_t> path) {
  std::uint64_t s = mix64(base);
  for (const std::uint64_t p : path) s = mix64(s ^ mix64(p + 0x632BE59BD9B4E019ULL));
  return s;
}

// Streams of derived seeds, one per purpose, so adding a draw of one kind never shifts another.
enum class SeedStream : std::uint64_t { kToolImage = 1, kTargetImage = 2, kTargetProjection = 3 };

}  // namespace sm7::app
