// `bench`.
#include <memory>
#include <string>
#include <vector>

#include "app/bench/measure.hpp"
#include "app/bench/suite.hpp"
#include "app/cli/cli.hpp"
#include "app/plugin/plugin_loader.hpp"

namespace sm7::app {

void add_bench_commands(CLI::App& cli, Action& action) {
  auto o = std::make_shared<bench::BenchOptions>();
  std::string suite;
  for (const auto& name : bench::bench_suite()) suite += (suite.empty() ? "" : ", ") + name;
  auto* bench = cli.add_subcommand(
      "bench", "Scenario benchmark: accuracy and time of a fixed suite (" + suite +
                   "; default scene and seed, 3 trials each), gated against a baseline");
  bench->add_option("-o,--out", o->out_dir, "Output folder (bench.json)")->required();
  bench->add_option("--baseline", o->baseline,
                    "Baseline to compare with (e.g. bench/baseline.json)");
  add_force_option(bench, o->force);
  bench->add_flag("--update-baseline", o->update_baseline,
                  "Write this run as the baseline instead of comparing");
  bench
      ->add_option("--trials", o->trials,
                   "Trials per condition (changes the suite; the baseline must match)")
      ->default_val(3)
      ->check(CLI::Range(1, 1000));
  bench->add_option("--conditions", o->conditions, "Only these conditions of the suite")
      ->delimiter(',');
  bench->add_option("--method", o->method,
                    "Estimation method NAME[:key=value,...] (default paper; its baseline is "
                    "bench/baseline.json, another method's bench/baseline_NAME.json)");
  add_full_frames_option(bench, o->full_frames);
  auto plugins = std::make_shared<std::vector<std::string>>();
  add_plugin_option(bench, *plugins);
  bench->callback([o, plugins, bench, &action] {
    if (o->update_baseline && o->baseline.empty()) {
      throw CLI::ValidationError("--update-baseline", "needs --baseline FILE to write");
    }
    action = [o, plugins] {
      load_plugins(*plugins);
      return bench::run_bench(*o);
    };
  });
}

}  // namespace sm7::app
