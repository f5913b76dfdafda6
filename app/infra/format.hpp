#pragma once
// Numbers as text for tables and CSV files.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "app/infra/json_util.hpp"

namespace sm7::app {

// v with `decimals` decimals ("%.*f"), or "-" when it is not finite.
inline std::string fixed(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}
// The same for a JSON value: "-" unless it is a number.
inline std::string fixed(const Json& v, int decimals) {
  return fixed(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(),
               decimals);
}

}  // namespace sm7::app
