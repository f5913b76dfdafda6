#pragma once
// Numbers as text for tables and CSV files.
#include <charconv>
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
// v with `decimals` decimals, or "" when it is not finite (a CSV file's missing value).
inline std::string fixed_or_empty(double v, int decimals) {
  return std::isfinite(v) ? fixed(v, decimals) : std::string();
}
// The same for a JSON value: "-" unless it is a number.
inline std::string fixed(const Json& v, int decimals) {
  return fixed(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(),
               decimals);
}

// The shortest text that reads back as exactly v (std::to_chars), or "" when v is not finite: the
// figures' data files hold the numbers the results hold, to the bit, and a missing value is empty.
inline std::string exact(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof(buffer), v).ptr;
  return std::string(buffer, end);
}

// A count and its noun, plural unless the count is one: "1 trial", "0 trials", "2 trials".
inline std::string counted(long long n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// A CSV field (RFC 4180): as it is, or quoted with its quotes doubled when it holds a comma, a quote
// or a line break (scenario and dataset names are the user's text).
inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace sm7::app
