#include "support_csv.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "support_cli.hpp"

namespace sm7::app::testing {
namespace {

// The records of a CSV text, each a list of fields.
std::vector<std::vector<std::string>> records(const std::string& text) {
  std::vector<std::vector<std::string>> out;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"', ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      record.push_back(field), field.clear();
    } else if (c == '\n') {
      record.push_back(field), field.clear();
      out.push_back(record), record.clear();
    } else {
      field += c;
    }
  }
  if (!field.empty() || !record.empty()) record.push_back(field), out.push_back(record);
  return out;
}

}  // namespace

std::vector<CsvRow> read_csv(const std::filesystem::path& path) {
  const auto all = records(read_text(path));
  if (all.empty()) throw std::runtime_error(path.string() + ": no header");
  for (std::size_t c = 0; c < all[0].size(); ++c)
    for (std::size_t d = c + 1; d < all[0].size(); ++d)
      if (all[0][c] == all[0][d])
        throw std::runtime_error(path.string() + ": column '" + all[0][c] +
                                 "' twice in the header");
  std::vector<CsvRow> rows;
  for (std::size_t r = 1; r < all.size(); ++r) {
    if (all[r].size() != all[0].size())
      throw std::runtime_error(path.string() + ": row " + std::to_string(r) + " has " +
                               std::to_string(all[r].size()) + " fields, the header " +
                               std::to_string(all[0].size()));
    CsvRow row;
    for (std::size_t c = 0; c < all[0].size(); ++c) row[all[0][c]] = all[r][c];
    rows.push_back(row);
  }
  return rows;
}

double csv_number(const std::string& field) {
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size())
    throw std::runtime_error("not a number: '" + field + "'");
  return v;
}

}  // namespace sm7::app::testing
