#pragma once
// The purposes a trial draws random numbers for, each its own stream of derived seeds
// (core/seeds.hpp), so adding a draw of one kind never shifts another.
#include <cstdint>

#include "core/seeds.hpp"

namespace sm7::app {

enum class SeedStream : std::uint64_t { kToolImage = 1, kTargetImage = 2, kTargetProjection = 3 };

}  // namespace sm7::app
