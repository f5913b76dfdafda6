#pragma once
// The placement error (9) columns of the results tables `paper` and `sweep` print on stdout: one
// header and one cell format, so their tables read alike.
#include <string>

#include "app/infra/stats.hpp"

namespace sm7::app {

// The columns' header; placement_columns' text is as wide, each number under its word.
inline constexpr const char* kPlacementColumnsHeader =
    "placement error (9), mm:  mean    std    min    max";

// A row's mean, std, min and max of (9), to 0.001 mm ("-" when no trial placed).
std::string placement_columns(const Stats& e);

// "  2/3  ": the trials placed of the trials.
std::string placed_column(int placed, int trials);

}  // namespace sm7::app
