#include "app/dataset/visib_bins.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "app/infra/format.hpp"
#include "app/infra/stats.hpp"

namespace sm7::app {
using Json = nlohmann::ordered_json;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, int decimals = 6) { return fixed_or_empty(v, decimals); }
Json json_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}
std::string three(const std::vector<double>& e) {
  return e.empty() ? "- / - / -"
                   : num(mean_of(e), 3) + " / " + num(median(e), 3) + " / " + num(max_of(e), 3);
}

}  // namespace

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}
double max_of(const std::vector<double>& v) {
  return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
}

double VisibBin::detection_rate() const {
  return images ? double(detected) / images : kNaN;
}

int visib_bin_of(double visib) {
  return visib >= 1.0 ? kVisibBins
                      : std::clamp(static_cast<int>(visib * kVisibBins), 0, kVisibBins - 1);
}

std::vector<VisibBin> visib_bins(const std::vector<ImageOutcome>& images) {
  std::vector<VisibBin> bins;
  for (int b = 0; b <= kVisibBins; ++b) {
    bins.emplace_back();
    bins.back().lo = b / double(kVisibBins);
    bins.back().hi = b < kVisibBins ? (b + 1) / double(kVisibBins) : 1.0;
  }
  for (const ImageOutcome& o : images) {
    VisibBin& bin = bins[visib_bin_of(o.visib_fract)];
    ++bin.images;
    if (!o.detected) continue;
    ++bin.detected;
    if (o.centre_error_px) bin.centre_errors.push_back(*o.centre_error_px);
    if (o.corner_error_max_px) bin.corner_errors.push_back(*o.corner_error_max_px);
  }
  return bins;
}

std::string visib_bins_csv(const std::vector<VisibBin>& bins, bool with_corners) {
  std::ostringstream csv;
  csv << "visib_fract_lo,visib_fract_hi,images,detected,detection_rate,centre_error_mean_px,centre_"
         "error_median_px,"
         "centre_error_max_px";
  if (with_corners)
    csv << ",corner_error_max_mean_px,corner_error_max_median_px,corner_error_max_max_px";
  csv << '\n';
  for (const VisibBin& b : bins) {
    const std::vector<double>& e = b.centre_errors;
    csv << num(b.lo, 1) << ',' << num(b.hi, 1) << ',' << b.images << ',' << b.detected << ','
        << num(b.detection_rate()) << ',' << num(mean_of(e)) << ',' << num(median(e)) << ','
        << num(max_of(e));
    if (with_corners) {
      const std::vector<double>& c = b.corner_errors;
      csv << ',' << num(mean_of(c)) << ',' << num(median(c)) << ',' << num(max_of(c));
    }
    csv << '\n';
  }
  return csv.str();
}

std::string visib_bins_table(const std::vector<VisibBin>& bins, bool with_corners) {
  std::ostringstream table;
  table << "  visib_fract   images  detected  rate    centre error mean / median / max (px)";
  if (with_corners) table << "  worst corner error mean / median / max (px)";
  table << '\n';
  for (const VisibBin& b : bins) {
    char line[200];
    std::snprintf(line, sizeof(line), "  %-11s %6d %9d  %-6s  %s",
                  b.lo == b.hi ? "1 (whole)  " : (num(b.lo, 1) + " - <" + num(b.hi, 1)).c_str(),
                  b.images, b.detected, b.images ? num(b.detection_rate(), 3).c_str() : "-",
                  three(b.centre_errors).c_str());
    table << line;
    if (with_corners) table << "  " << three(b.corner_errors);
    table << '\n';
  }
  return table.str();
}

Json visib_bins_json(const std::vector<VisibBin>& bins, bool with_corners) {
  Json list = Json::array();
  for (const VisibBin& b : bins) {
    const std::vector<double>& e = b.centre_errors;
    Json j = {{"visib_fract_lo", b.lo},
              {"visib_fract_hi", b.hi},
              {"images", b.images},
              {"detected", b.detected},
              {"detection_rate", json_or_null(b.detection_rate())},
              {"centre_error_mean_px", json_or_null(mean_of(e))},
              {"centre_error_median_px", json_or_null(median(e))},
              {"centre_error_max_px", json_or_null(max_of(e))}};
    if (with_corners) {
      const std::vector<double>& c = b.corner_errors;
      j["corner_error_max_mean_px"] = json_or_null(mean_of(c));
      j["corner_error_max_median_px"] = json_or_null(median(c));
      j["corner_error_max_max_px"] = json_or_null(max_of(c));
    }
    list.push_back(j);
  }
  return list;
}

}  // namespace sm7::app
