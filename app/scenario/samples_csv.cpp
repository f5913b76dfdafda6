// Vision samples from a CSV file (see the header for the format).
#include "app/scenario/samples_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <string_view>

#include "app/infra/errors.hpp"
#include "app/infra/files.hpp"

namespace sm7::app {
namespace {

enum Column { kFx, kFy, kFz, kXc, kYc, kWeight, kColumnCount };

// Where column c's number goes in a sample.
double& field_of(vision::Sample& s, Column c) {
  double* const fields[kColumnCount] = {&s.F_mm.x(),     &s.F_mm.y(),     &s.F_mm.z(),
                                        &s.pixel_px.x(), &s.pixel_px.y(), &s.weight};
  return *fields[c];
}
// the names steps.csv gives these quantities (docs/names.md); the pixel's names before, still read.
constexpr std::array<std::string_view, kColumnCount> kNames = {
    "Fx_mm", "Fy_mm", "Fz_mm", "detected_x_px", "detected_y_px", "weight"};
constexpr std::array<std::string_view, kColumnCount> kOldNames = {"", "", "", "Xc_px", "Yc_px", ""};
constexpr const char* kExpectedHeader =
    "a header of Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px[,weight]";

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw UserError(path_ + ":" + std::to_string(line) + ": " + what);
  }

  // Which column each header field is; every required one must appear once.
  std::vector<Column> header(std::string_view line, int line_no) const {
    std::vector<Column> columns;
    std::array<bool, kColumnCount> seen{};
    for (std::string_view name : split(line)) {
      std::optional<Column> column;
      for (int c = 0; c < kColumnCount; ++c) {
        if (name == kNames[c] || (!kOldNames[c].empty() && name == kOldNames[c])) {
          column = static_cast<Column>(c);
        }
      }
      if (!column) {
        fail(line_no, "unknown column '" + std::string(name) + "', expected " + kExpectedHeader);
      }
      if (seen[*column]) {
        const std::string also = kOldNames[*column].empty()
                                     ? ""
                                     : " (" + std::string(kOldNames[*column]) +
                                           " is the old name of " + std::string(kNames[*column]) +
                                           ")";
        fail(line_no,
             "column '" + std::string(name) + "' appears twice" + also + ", expected each once");
      }
      seen[*column] = true;
      columns.push_back(*column);
    }
    for (int c = 0; c < kWeight; ++c) {
      if (!seen[c]) {
        fail(line_no,
             "missing column '" + std::string(kNames[c]) + "', expected " + kExpectedHeader);
      }
    }
    return columns;
  }

  double number(std::string_view field, Column column, int line_no) const {
    const std::string name(kNames[column]);
    if (field.empty()) fail(line_no, "column " + name + " is empty, expected a number");
    std::string_view digits = field;
    if (digits.front() == '+' && digits.size() > 1 && digits[1] != '-') digits.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec == std::errc::result_out_of_range) {
      fail(line_no, "column " + name + ": '" + std::string(field) +
                        "' is out of range, expected a finite number");
    }
    if (ec != std::errc() || end != digits.data() + digits.size()) {
      fail(line_no,
           "column " + name + ": '" + std::string(field) + "' is not a number, expected a number");
    }
    if (!std::isfinite(value)) {
      fail(line_no, "column " + name + ": '" + std::string(field) +
                        "' is not finite, expected a finite number");
    }
    if (column == kWeight && value < 0.0) {
      fail(line_no, "column weight: " + std::string(field) + " is negative, expected >= 0");
    }
    return value;
  }

 private:
  std::string path_;
};

}  // namespace

std::vector<vision::Sample> parse_samples_csv(std::istream& in, const std::string& path) {
  const Reader reader(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  if (!lines.empty() && lines[0].starts_with("\xEF\xBB\xBF")) lines[0].erase(0, 3);
  // blank lines at the end are fine; elsewhere they are an error.
  while (!lines.empty() && trim(lines.back()).empty()) lines.pop_back();
  if (lines.empty()) reader.fail(1, std::string("empty file, expected ") + kExpectedHeader);

  const std::vector<Column> columns = reader.header(lines[0], 1);
  if (lines.size() == 1) {
    reader.fail(2, "no data rows, expected at least one sample after the header");
  }
  std::vector<vision::Sample> samples;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    if (trim(lines[i]).empty()) {
      reader.fail(line_no, "blank line, expected a row of " + std::to_string(columns.size()) +
                               " numbers (blank lines only at the end)");
    }
    const std::vector<std::string_view> fields = split(lines[i]);
    if (fields.size() != columns.size()) {
      reader.fail(line_no, std::to_string(fields.size()) + " fields, expected " +
                               std::to_string(columns.size()) + " as in the header");
    }
    vision::Sample s;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const double v = reader.number(fields[k], columns[k], line_no);
      field_of(s, columns[k]) = v;
    }
    samples.push_back(s);
  }
  return samples;
}

std::vector<vision::Sample> read_samples_csv(const std::string& path) {
  std::string problem = file_problem(path);
  std::ifstream in(path, std::ios::binary);
  if (problem.empty() && !in) problem = "cannot be read";
  if (!problem.empty())
    throw UserError(path + ": " + problem + ", expected a CSV file with " + kExpectedHeader);
  return parse_samples_csv(in, path);
}

}  // namespace sm7::app
