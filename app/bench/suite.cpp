#include "app/bench/suite.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/bench/gate.hpp"
#include "app/bench/measure.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/process_pool.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "app/infra/stats.hpp"
#include "app/infra/version.hpp"
#include "app/rig/trial.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "controller/method_registry.hpp"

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
  // The conditions one after the other on one cell: in this process with a built-in method, else
  // in one worker process (app/infra/process_pool.hpp), so that a method that crashes ends only the
  // condition it ran (crashed_condition) and a replacement goes on with the next.
  std::vector<const app::PaperCondition*> chosen;
  for (const auto& n : names) {
    chosen.push_back(&*std::find_if(all.begin(), all.end(),
                                    [&](const app::PaperCondition& c) { return c.name == n; }));
  }
  const controller::MethodSpec* spec = controller::find_method(base.method.name);
  app::PoolOptions pool;
  pool.isolate = !spec || spec->source != controller::kBuiltInSource;
  std::vector<Json> measured(chosen.size());
  pool.on_death = [&](const app::PoolDeath& death) {
    measured.at(death.task) =
        crashed_condition(*chosen.at(death.task), options.trials,
                          app::method_crashed(base.method, app::death_text(death)));
    return app::AfterDeath::kSkip;
  };
  std::unique_ptr<app::Cell> cell;
  app::run_process_pool(
      static_cast<int>(chosen.size()), 1,
      [&](int i, const app::PoolNote&) {
        std::cerr << "bench: " << chosen[i]->name << " (" << app::counted(options.trials, "trial")
                  << ")\n";
        Json c = measure_condition(*chosen[i], options.trials, cell,
                                   app::RunOptions{options.full_frames});
        if (pool.isolate) return c.dump();  // exact: doubles are written to read back the same
        measured[i] = std::move(c);
        return std::string();
      },
      [&](int i, const std::string& line) {
        if (pool.isolate) measured.at(i) = Json::parse(line);
      },
      pool);
  for (Json& c : measured) doc["conditions"].push_back(std::move(c));
  for (int i = 0; i < kReferenceRepeats; ++i) reference.push_back(reference_workload_s());
  const double ref = app::median(reference);
  doc["reference_workload_s"] = ref;
  doc["reference_workload_samples_s"] = reference;
  double total_trial_s = 0.0;
  int method_failures = 0;
  for (auto& c : doc["conditions"]) {
    const Json total = c["time_per_trial_s"]["total"];
    c["time_ratio"] = total.is_number() ? Json(total.get<double>() / ref) : Json(nullptr);
    if (total.is_number()) total_trial_s += total.get<double>() * options.trials;
    if (c.contains("method_failures")) {
      for (const auto& m : c["method_failures"]) {
        std::cerr << "sm7sim: " << c["condition"].get<std::string>()
                  << ": trial failed: " << m.get<std::string>() << "\n";
        ++method_failures;
      }
    }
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

  // A trial the method failed fails the run whatever the baseline says, and is never a baseline.
  int failures = method_failures;
  if (!old_doc.is_null()) {
    std::cout << "\nagainst " << options.baseline << " (accuracy: fails above old + "
              << kAccuracyAbsTol << " + " << kAccuracyRelTol * 100
              << "% of old; time ratio: fails above x" << kTimeRatioFactor << ")\n";
    Json comparison;
    failures += compare(old_doc, doc, options.baseline, comparison);
    doc["comparison"] = comparison;
  }

  app::StagedOutput out(options.out_dir, "bench");
  out.write_text("bench.json", doc.dump(2) + "\n");
  app::stage_provenance(out);
  out.commit();
  if (options.update_baseline && method_failures > 0) {
    std::cout << "baseline not written: the method failed in "
              << app::counted(method_failures, "trial") << "\n";
  } else if (options.update_baseline) {
    Json baseline = doc;
    baseline.erase("comparison");
    app::write_file_atomically(options.baseline, baseline.dump(2) + "\n");
    std::cout << "baseline written: " << options.baseline << "\n";
  }
  std::cout << "bench.json in " << options.out_dir << " (" << app::fixed(doc["wall_time_s"], 1)
            << " s)";
  const int regressed = failures - method_failures;
  if (!old_doc.is_null() && (regressed > 0 || method_failures == 0)) {
    std::cout << (regressed ? "; FAILED: " + std::to_string(regressed) + " check(s) regressed"
                            : "; gate passed");
  }
  if (method_failures > 0) {
    std::cout << "; FAILED: the method failed in " << app::counted(method_failures, "trial");
  }
  std::cout << "\n";
  return failures ? 1 : 0;
}

}  // namespace sm7::bench
