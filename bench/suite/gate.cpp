#include "bench/suite/gate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/version.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"
#include "app/infra/stage_times.hpp"
#include "app/infra/staged_output.hpp"
#include "app/rig/trial.hpp"

namespace sm7::app {

namespace {

constexpr int kReferenceRepeats = 5;

// The reference workload: fixed single-threaded work that shares no code with the project (a 3 x 3
// box filter over a 640 x 480 image, 280 passes, ~50 ms here), so a change to the project cannot
// move it and the suite's times divided by it compare across machines and loads.
double reference_workload_s() {
  constexpr int w = 640, h = 480;
  std::vector<std::uint16_t> a(w * h), b(w * h);
  std::uint64_t x = 0x9e3779b97f4a7c15ULL;
  for (auto& v : a)
    x = x * 6364136223846793005ULL + 1442695040888963407ULL,
    v = static_cast<std::uint16_t>(x >> 56);
  const auto start = std::chrono::steady_clock::now();
  for (int pass = 0; pass < 280; ++pass) {
    for (int r = 1; r < h - 1; ++r) {
      for (int c = 1; c < w - 1; ++c) {
        unsigned s = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) s += a[(r + dr) * w + c + dc];
        b[r * w + c] = static_cast<std::uint16_t>(s / 9 + (pass & 1));
      }
    }
    std::swap(a, b);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  volatile std::uint16_t sink = a[w * h / 2];
  (void)sink;
  return seconds;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Stats {
  double sum = 0.0, sum2 = 0.0, max = 0.0;
  int n = 0;
  void add(double v) { sum += v, sum2 += v * v, max = std::max(max, v), ++n; }
  Json mean_max() const {
    Json j;
    j["mean"] = n ? Json(sum / n) : Json(nullptr);
    j["max"] = n ? Json(max) : Json(nullptr);
    return j;
  }
};

double v2_dist(const Json& a, const Json& b) {
  return std::hypot(a[0].get<double>() - b[0].get<double>(),
                    a[1].get<double>() - b[1].get<double>());
}

// One condition's trials: accuracy from the trial JSON (what result.json holds), time from the
// timers.
Json measure_condition(const PaperCondition& cond, int trials) {
  Cell cell(cond.scenario);
  Stats placement, fit, centre;
  int placed = 0, detections = 0, truth_visible = 0;
  StageTimes t;
  for (int k = 0; k < trials; ++k) {
    const Json j = run_trial(cell, k, &t);
    if (!j["placement_error_rms_mm"].is_null())
      ++placed, placement.add(j["placement_error_rms_mm"].get<double>());
    for (const auto& c : j["cameras"]) {
      if (!c["fit_rms_px"].is_null()) fit.add(c["fit_rms_px"].get<double>());
    }
    for (const auto& s : j["steps"]) {
      for (const auto& c : s["cameras"]) {
        if (c["truth_visible"].get<bool>()) ++truth_visible;
        if (c["detected_px"].is_null()) continue;
        ++detections;
        if (!c["truth_px"].is_null()) centre.add(v2_dist(c["detected_px"], c["truth_px"]));
      }
    }
  }
  Json r;
  r["condition"] = cond.name;
  r["trials"] = trials;
  r["trials_placed"] = placed;
  r["placement_error_rms_mm"] = placement.mean_max();
  r["fit_rms_px"] = fit.mean_max();
  Json ce = centre.mean_max();
  ce["rms"] = centre.n ? Json(std::sqrt(centre.sum2 / centre.n)) : Json(nullptr);
  r["detector_centre_error_px"] = ce;
  r["detections"] = detections;
  r["truth_visible"] = truth_visible;

  const double per = 1.0 / trials;
  Json time;
  time["total"] = t.trial_s * per;
  time["physics"] = t.physics_s * per;
  time["rendering"] = t.render_s * per;
  time["sensor_model"] = t.sensor_s * per;
  time["detection"] = t.detect_s * per;
  time["estimation"] = t.estimation_s() * per;
  time["ground_truth"] = t.truth_s() * per;
  time["other"] = (t.trial_s - t.loop_s) * per;
  r["time_per_trial_s"] = time;
  r["frames_per_trial"] = t.frames * per;
  r["detector_calls_per_trial"] = t.detections * per;
  r["full_frame_detector_calls_per_trial"] = t.full_frame_detections * per;
  r["frames_per_second"] = t.frames / t.trial_s;
  r["render_frames_per_second"] = t.frames / t.render_s;
  return r;
}

Json load_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(path + ": cannot read the baseline");
  try {
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw UserError(path + ": not a JSON baseline (" + e.what() + ")");
  }
}

const Json* find_condition(const Json& doc, const std::string& name) {
  if (!doc.contains("conditions") || !doc["conditions"].is_array()) return nullptr;
  for (const auto& c : doc["conditions"]) {
    if (c.value("condition", "") == name) return &c;
  }
  return nullptr;
}

std::string num(const Json& v, int decimals) {
  if (!v.is_number()) return "-";
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", decimals, v.get<double>());
  return b;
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
                  metric.c_str(), num(old_v, decimals).c_str(), num(new_v, decimals).c_str(),
                  change.c_str(), verdict.c_str());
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

int compare(const Json& old_doc, const Json& new_doc, const std::string& baseline_path,
            Json& comparison) {
  for (const char* key : {"trials_per_condition", "seed", "scenario"}) {
    if (old_doc["suite"][key] != new_doc["suite"][key]) {
      throw UserError(baseline_path + ": the baseline's suite." + key + " is " +
                      old_doc["suite"][key].dump() + ", this run's " +
                      new_doc["suite"][key].dump() +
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
    g.error_metric(name, "placement error (9) mean, mm", (*o)["placement_error_rms_mm"]["mean"],
                   c["placement_error_rms_mm"]["mean"]);
    g.error_metric(name, "placement error (9) max, mm", (*o)["placement_error_rms_mm"]["max"],
                   c["placement_error_rms_mm"]["max"]);
    g.error_metric(name, "fit error (8) mean, px", (*o)["fit_rms_px"]["mean"],
                   c["fit_rms_px"]["mean"]);
    g.error_metric(name, "fit error (8) max, px", (*o)["fit_rms_px"]["max"],
                   c["fit_rms_px"]["max"]);
    g.error_metric(name, "detector centre error mean, px", (*o)["detector_centre_error_px"]["mean"],
                   c["detector_centre_error_px"]["mean"]);
    g.error_metric(name, "detector centre error max, px", (*o)["detector_centre_error_px"]["max"],
                   c["detector_centre_error_px"]["max"]);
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

}  // namespace

std::vector<std::string> bench_suite() {
  return {"no_obstacle", "A_type_3", "A_type_7", "A_type_11", "B_type_1", "B_type_2", "B_type_3"};
}

int run_bench(const BenchOptions& options) {
  std::vector<std::string> names = options.conditions.empty() ? bench_suite() : options.conditions;
  const std::vector<std::string> suite = bench_suite();
  for (const auto& n : names) {
    if (std::find(suite.begin(), suite.end(), n) == suite.end()) {
      throw UserError("--conditions: " + n +
                      " is not in the suite (expected some of the suite's conditions)");
    }
  }
  Json old_doc;
  if (!options.baseline.empty() && !options.update_baseline) old_doc = load_json(options.baseline);

  const std::string scenario_path = default_paper_scenario();
  const Scenario base = load_scenario(scenario_path);
  const std::vector<PaperCondition> all = paper_conditions(base);

  const auto start = std::chrono::steady_clock::now();
  std::vector<double> reference;
  for (int i = 0; i < kReferenceRepeats; ++i) reference.push_back(reference_workload_s());
  Json doc;
  doc["sm7sim"] = kVersion;
  Json s;
  s["scenario"] = "scenes/paper/no_obstacle.yaml";
  s["seed"] = base.seed;
  s["trials_per_condition"] = options.trials;
  s["conditions"] = names;
  doc["suite"] = s;
  doc["conditions"] = Json::array();
  for (const auto& n : names) {
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const PaperCondition& c) { return c.name == n; });
    std::cerr << "bench: " << n << " (" << options.trials << " trials)\n";
    doc["conditions"].push_back(measure_condition(*it, options.trials));
  }
  for (int i = 0; i < kReferenceRepeats; ++i) reference.push_back(reference_workload_s());
  const double ref = median(reference);
  doc["reference_workload_s"] = ref;
  doc["reference_workload_samples_s"] = reference;
  double total_trial_s = 0.0;
  for (auto& c : doc["conditions"]) {
    c["time_ratio"] = c["time_per_trial_s"]["total"].get<double>() / ref;
    total_trial_s += c["time_per_trial_s"]["total"].get<double>() * options.trials;
  }
  doc["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  doc["trial_time_s"] = total_trial_s;
  doc["tolerances"] = {{"accuracy_relative", kAccuracyRelTol},
                       {"accuracy_absolute", kAccuracyAbsTol},
                       {"time_ratio_factor", kTimeRatioFactor}};

  // The measurements, one line per condition.
  std::printf("%-12s %6s %9s %9s %8s %8s %7s | %7s %7s %7s %7s %7s %7s | %5s\n", "condition",
              "placed", "place_mm", "max_mm", "fit_px", "ctr_px", "fps", "total", "physics",
              "render", "sensor", "detect", "estim", "ratio");
  for (const auto& c : doc["conditions"]) {
    const Json& t = c["time_per_trial_s"];
    std::printf("%-12s %3d/%-2d %9s %9s %8s %8s %7s | %7s %7s %7s %7s %7s %7s | %5s\n",
                c["condition"].get<std::string>().c_str(), c["trials_placed"].get<int>(),
                c["trials"].get<int>(), num(c["placement_error_rms_mm"]["mean"], 4).c_str(),
                num(c["placement_error_rms_mm"]["max"], 4).c_str(),
                num(c["fit_rms_px"]["mean"], 4).c_str(),
                num(c["detector_centre_error_px"]["mean"], 4).c_str(),
                num(c["frames_per_second"], 1).c_str(), num(t["total"], 3).c_str(),
                num(t["physics"], 3).c_str(), num(t["rendering"], 3).c_str(),
                num(t["sensor_model"], 3).c_str(), num(t["detection"], 3).c_str(),
                num(t["estimation"], 3).c_str(), num(c["time_ratio"], 2).c_str());
  }
  std::printf(
      "times: seconds per trial; ratio: per trial / reference workload (%.4f s, median of %d)\n",
      ref, 2 * kReferenceRepeats);

  int failures = 0;
  if (!old_doc.is_null()) {
    std::cout << "\nagainst " << options.baseline << " (accuracy: fails above old + "
              << kAccuracyAbsTol << " + " << kAccuracyRelTol * 100
              << "% of old; time ratio: fails above x" << kTimeRatioFactor << ")\n";
    Json comparison;
    failures = compare(old_doc, doc, options.baseline, comparison);
    doc["comparison"] = comparison;
  }

  StagedOutput out(options.out_dir);
  out.write_text("bench.json", doc.dump(2) + "\n");
  out.commit();
  if (options.update_baseline) {
    Json baseline = doc;
    baseline.erase("comparison");
    write_file_atomically(options.baseline, baseline.dump(2) + "\n");
    std::cout << "baseline written: " << options.baseline << "\n";
  }
  std::cout << "bench.json in " << options.out_dir << " (" << num(doc["wall_time_s"], 1) << " s)";
  if (!old_doc.is_null()) {
    std::cout << (failures ? "; FAILED: " + std::to_string(failures) + " check(s) regressed"
                           : "; gate passed");
  }
  std::cout << "\n";
  return failures ? 1 : 0;
}

}  // namespace sm7::app
