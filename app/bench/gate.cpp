#include "app/bench/gate.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"

namespace sm7::bench {

using app::UserError;

Json load_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(path + ": cannot read the baseline");
  try {
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw UserError(path + ": not a JSON baseline (" + e.what() + ")");
  }
}

namespace {

const Json* find_condition(const Json& doc, const std::string& name) {
  if (!doc.contains("conditions") || !doc["conditions"].is_array()) return nullptr;
  for (const auto& c : doc["conditions"]) {
    if (c.value("condition", "") == name) return &c;
  }
  return nullptr;
}

// The comparison: a table row per metric, and whether anything failed.
struct Gate {
  std::ostringstream table;
  Json checks = Json::array();
  int failures = 0;

  void row(const std::string& cond, const std::string& metric, const Json& old_v, const Json& new_v,
           int decimals, const std::string& verdict, bool failed) {
    std::string change = "-";
    if (old_v.is_number() && new_v.is_number()) {
      const double o = old_v.get<double>(), n = new_v.get<double>();
      char b[64];
      if (o != 0.0) {
        std::snprintf(b, sizeof(b), "%+.2f%%", 100.0 * (n - o) / std::fabs(o));
      } else {
        std::snprintf(b, sizeof(b), "%+.*f", decimals, n - o);
      }
      change = b;
    }
    char line[256];
    std::snprintf(line, sizeof(line), "%-12s %-34s %12s %12s %10s  %s\n", cond.c_str(),
                  metric.c_str(), app::fixed(old_v, decimals).c_str(),
                  app::fixed(new_v, decimals).c_str(), change.c_str(), verdict.c_str());
    table << line;
    Json c;
    c["condition"] = cond;
    c["metric"] = metric;
    c["old"] = old_v;
    c["new"] = new_v;
    c["verdict"] = verdict;
    checks.push_back(c);
    failures += failed ? 1 : 0;
  }

  // Larger is worse.
  void error_metric(const std::string& cond, const std::string& metric, const Json& old_v,
                    const Json& new_v) {
    if (!old_v.is_number() || !new_v.is_number()) {
      const bool failed = old_v.is_number() && !new_v.is_number();
      row(cond, metric, old_v, new_v, 4, failed ? "REGRESSION (no value)" : "ok", failed);
      return;
    }
    const double o = old_v.get<double>(), n = new_v.get<double>();
    const double limit = o + kAccuracyAbsTol + kAccuracyRelTol * std::fabs(o);
    const bool failed = n > limit;
    const bool better = n < o - kAccuracyAbsTol - kAccuracyRelTol * std::fabs(o);
    row(cond, metric, old_v, new_v, 4, failed ? "REGRESSION" : better ? "better" : "ok", failed);
  }

  // Smaller is worse; must not drop.
  void count_metric(const std::string& cond, const std::string& metric, const Json& old_v,
                    const Json& new_v) {
    const bool failed =
        !new_v.is_number() || (old_v.is_number() && new_v.get<double>() < old_v.get<double>());
    const bool better =
        old_v.is_number() && new_v.is_number() && new_v.get<double>() > old_v.get<double>();
    row(cond, metric, old_v, new_v, 0, failed ? "REGRESSION" : better ? "better" : "ok", failed);
  }

  void time_metric(const std::string& cond, const Json& old_v, const Json& new_v) {
    bool failed = false;
    std::string verdict = "ok";
    if (old_v.is_number() && new_v.is_number() && old_v.get<double>() > 0.0) {
      const double factor = new_v.get<double>() / old_v.get<double>();
      failed = factor > kTimeRatioFactor;
      char b[64];
      std::snprintf(b, sizeof(b), "%s (x%.2f, limit x%.1f)", failed ? "SLOWER" : "ok", factor,
                    kTimeRatioFactor);
      verdict = b;
    }
    row(cond, "time per trial / reference", old_v, new_v, 2, verdict, failed);
  }
};

}  // namespace

int compare(const Json& old_doc, const Json& new_doc, const std::string& baseline_path,
            Json& comparison) {
  // A key a document lacks (a paper suite has no "method") reads as null.
  auto suite = [](const Json& doc, const char* key) {
    return doc.contains("suite") && doc.at("suite").contains(key) ? doc.at("suite").at(key)
                                                                   : Json(nullptr);
  };
  for (const char* key : {"trials_per_condition", "seed", "scenario", "method"}) {
    // A seed is a string in every file, a number in baselines written before: compared as seeds.
    const auto differ = [&](const Json& a, const Json& b) {
      if (std::string(key) != "seed") return a != b;
      try {
        return app::seed_from_json(a, "suite.seed") != app::seed_from_json(b, "suite.seed");
      } catch (const std::invalid_argument&) {
        return true;
      }
    };
    if (differ(suite(old_doc, key), suite(new_doc, key))) {
      throw UserError(baseline_path + ": the baseline's suite." + key + " is " +
                      suite(old_doc, key).dump() + ", this run's " + suite(new_doc, key).dump() +
                      ": compare like with like, or write a new baseline with --update-baseline");
    }
  }
  Gate g;
  char head[256];
  std::snprintf(head, sizeof(head), "%-12s %-34s %12s %12s %10s  %s\n", "condition", "metric",
                "old", "new", "change", "verdict");
  g.table << head;
  for (const auto& c : new_doc["conditions"]) {
    const std::string name = c["condition"].get<std::string>();
    const Json* o = find_condition(old_doc, name);
    if (!o) {
      throw UserError(baseline_path + ": no condition " + name +
                      " in the baseline; write one with --update-baseline");
    }
    g.count_metric(name, "trials placed", (*o)["trials_placed"], c["trials_placed"]);
    // The accuracy metrics where larger is worse: (label, field, statistic).
    static const char* const kErrors[][3] = {
        {"placement error (9) mean, mm", "placement_error_rms_mm", "mean"},
        {"placement error (9) max, mm", "placement_error_rms_mm", "max"},
        {"fit error (8) mean, px", "fit_rms_px", "mean"},
        {"fit error (8) max, px", "fit_rms_px", "max"},
        {"detector centre error mean, px", "detector_centre_error_px", "mean"},
        {"detector centre error max, px", "detector_centre_error_px", "max"}};
    for (const auto& [label, field, statistic] : kErrors)
      g.error_metric(name, label, (*o)[field][statistic], c[field][statistic]);
    g.count_metric(name, "detections", (*o)["detections"], c["detections"]);
    g.time_metric(name, (*o)["time_ratio"], c["time_ratio"]);
  }
  std::cout << g.table.str();
  comparison["baseline"] = baseline_path;
  comparison["accuracy_tolerance"] = {{"relative", kAccuracyRelTol}, {"absolute", kAccuracyAbsTol}};
  comparison["time_ratio_factor"] = kTimeRatioFactor;
  comparison["checks"] = g.checks;
  comparison["failures"] = g.failures;
  return g.failures;
}

}  // namespace sm7::bench
