#include "app/bench/suite.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/bench/gate.hpp"
#include "app/bench/measure.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "app/infra/stats.hpp"
#include "app/infra/version.hpp"
#include "app/scenario/paper_conditions.hpp"

namespace sm7::bench {
int run_bench(const BenchOptions& options) {
  app::claim_output_dir(options.out_dir, "bench", options.force, {options.baseline});
  const std::vector<std::string> suite = bench_suite();
  for (const auto& n : options.conditions) {
    if (std::find(suite.begin(), suite.end(), n) == suite.end()) {
      throw app::UserError("--conditions: " + n +
                           " is not in the suite (expected some of the suite's conditions)");
    }
  }
  // The conditions run, in the suite's order (so that --conditions b,a is the suite of a,b).
  std::vector<std::string> names;
  for (const auto& n : suite) {
    if (options.conditions.empty() ||
        std::find(options.conditions.begin(), options.conditions.end(), n) !=
            options.conditions.end())
      names.push_back(n);
  }
  Json old_doc;
  if (!options.baseline.empty() && !options.update_baseline)
    old_doc = load_baseline(options.baseline);

  app::Scenario base = app::load_scenario(app::default_paper_scenario());
  if (!options.method.empty()) {
    base.method = app::parse_method_option("--method", options.method, base);
  }
  const std::vector<app::PaperCondition> all = app::paper_conditions(base);
  app::add_provenance_seed("scenario", base.seed);

  Json doc;
  doc["sm7sim"] = app::kVersion;
  Json s;
  s["scenario"] = "scenes/paper/no_obstacle.yaml";
  s["seed"] = app::seed_json(base.seed);
  s["trials_per_condition"] = options.trials;
  s["conditions"] = names;
  if (base.method.text() != "paper") s["method"] = base.method.text();  // paper: as it always was
  doc["suite"] = s;
  // A baseline of another suite is refused before anything is measured.
  if (!old_doc.is_null()) check_same_suite(old_doc, doc, options.baseline);
  doc["conditions"] = Json::array();
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> reference;
  for (int i = 0; i < kReferenceRepeats; ++i) reference.push_back(reference_workload_s());
  std::unique_ptr<app::Cell> cell;
  for (const auto& n : names) {
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const app::PaperCondition& c) { return c.name == n; });
    std::cerr << "bench: " << n << " (" << app::counted(options.trials, "trial") << ")\n";
    doc["conditions"].push_back(
        measure_condition(*it, options.trials, cell, app::RunOptions{options.full_frames}));
  }
  for (int i = 0; i < kReferenceRepeats; ++i) reference.push_back(reference_workload_s());
  const double ref = app::median(reference);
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
                c["trials"].get<int>(), app::fixed(c["placement_error_rms_mm"]["mean"], 4).c_str(),
                app::fixed(c["placement_error_rms_mm"]["max"], 4).c_str(),
                app::fixed(c["fit_rms_px"]["mean"], 4).c_str(),
                app::fixed(c["detector_centre_error_px"]["mean"], 4).c_str(),
                app::fixed(c["frames_per_second"], 1).c_str(), app::fixed(t["total"], 3).c_str(),
                app::fixed(t["physics"], 3).c_str(), app::fixed(t["rendering"], 3).c_str(),
                app::fixed(t["sensor_model"], 3).c_str(), app::fixed(t["detection"], 3).c_str(),
                app::fixed(t["estimation"], 3).c_str(), app::fixed(c["time_ratio"], 2).c_str());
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

  app::StagedOutput out(options.out_dir, "bench");
  out.write_text("bench.json", doc.dump(2) + "\n");
  app::stage_provenance(out);
  out.commit();
  if (options.update_baseline) {
    Json baseline = doc;
    baseline.erase("comparison");
    app::write_file_atomically(options.baseline, baseline.dump(2) + "\n");
    std::cout << "baseline written: " << options.baseline << "\n";
  }
  std::cout << "bench.json in " << options.out_dir << " (" << app::fixed(doc["wall_time_s"], 1)
            << " s)";
  if (!old_doc.is_null()) {
    std::cout << (failures ? "; FAILED: " + std::to_string(failures) + " check(s) regressed"
                           : "; gate passed");
  }
  std::cout << "\n";
  return failures ? 1 : 0;
}

}  // namespace sm7::bench
