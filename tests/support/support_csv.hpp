#pragma once
// Reading the project's CSV files in tests: rows as column name -> field (RFC 4180 quoting), and a
// field as the number it holds.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sm7::app::testing {

using CsvRow = std::map<std::string, std::string>;

// Every row after the header; throws std::runtime_error for a column name the header has twice
// and for a row with another number of fields.
std::vector<CsvRow> read_csv(const std::filesystem::path& path);

// The field as a double (strtod, which reads back to_chars' text exactly); NaN for an empty field;
// throws std::runtime_error for anything else.
double csv_number(const std::string& field);

}  // namespace sm7::app::testing
