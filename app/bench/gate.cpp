#include "app/bench/gate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

namespace {

// A suite key of a document; a key it lacks (a paper suite has no "method") reads as null.
Json suite_key(const Json& doc, const char* key) {
  return doc.contains("suite") && doc.at("suite").contains(key) ? doc.at("suite").at(key)
                                                                : Json(nullptr);
}

// The names of a list of conditions, for a message ("a, b"); "none" when there are none.
std::string names_of(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

std::vector<std::string> condition_names(const Json& list) {
  std::vector<std::string> names;
  if (!list.is_array()) return names;
  for (const auto& n : list) names.push_back(n.is_string() ? n.get<std::string>() : n.dump());
  return names;
}

// The names of `a` that `b` lacks.
std::vector<std::string> missing_from(const std::vector<std::string>& a,
                                      const std::vector<std::string>& b) {
  std::vector<std::string> out;
  for (const auto& n : a)
    if (std::find(b.begin(), b.end(), n) == b.end()) out.push_back(n);
  return out;
}

[[noreturn]] void refuse(const std::string& baseline_path, const std::string& what) {
  throw UserError(baseline_path + ": " + what +
                  ": compare like with like, or write a new baseline with --update-baseline");
}

}  // namespace

void check_same_suite(const Json& old_doc, const Json& new_doc, const std::string& baseline_path) {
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
    const Json o = suite_key(old_doc, key), n = suite_key(new_doc, key);
    if (differ(o, n)) {
      refuse(baseline_path, std::string("the baseline's suite.") + key + " is " + o.dump() +
                                ", this run's " + n.dump());
    }
  }
  // The conditions, in the suite's order: a run of part of the suite (or more) is another suite.
  const Json o = suite_key(old_doc, "conditions"), n = suite_key(new_doc, "conditions");
  if (o != n) {
    const auto old_names = condition_names(o), new_names = condition_names(n);
    const auto lacks = missing_from(old_names, new_names),
               extra = missing_from(new_names, old_names);
    std::string what = "the baseline's suite.conditions is [" + names_of(old_names) +
                       "], this run's [" + names_of(new_names) + "]";
    if (!lacks.empty()) what += " (this run lacks " + names_of(lacks) + ")";
    if (!extra.empty()) what += " (the baseline lacks " + names_of(extra) + ")";
    if (lacks.empty() && extra.empty()) what += " (another order)";
    refuse(baseline_path, what);
  }
}

int compare(const Json& old_doc, const Json& new_doc, const std::string& baseline_path,
            Json& comparison) {
  check_same_suite(old_doc, new_doc, baseline_path);
  // Every measured condition of the baseline (its list, not only its suite's header) is in this
  // run, with the same number of trials.
  if (!old_doc.contains("conditions") || !old_doc["conditions"].is_array()) {
    throw UserError(baseline_path + ": conditions: expected an array of measured conditions");
  }
  for (const auto& c : old_doc["conditions"]) {
    const std::string name = c.value("condition", "");
    const Json* n = find_condition(new_doc, name);
    if (!n)
      refuse(baseline_path, "the baseline measured condition '" + name + "', this run did not");
    const auto trials = [](const Json& d) { return d.contains("trials") ? d["trials"] : Json(); };
    if (trials(c) != trials(*n)) {
      refuse(baseline_path, "condition " + name + ": the baseline ran " + trials(c).dump() +
                                " trials, this run " + trials(*n).dump());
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
