// `status`.
#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/cli/cmd_status.hpp"

namespace sm7::app {

void add_status_commands(CLI::App& cli, Action& action) {
  struct StatusArgs {
    std::vector<std::string> dirs;
    bool json = false;
  };
  auto a = std::make_shared<StatusArgs>();
  auto* status = cli.add_subcommand(
      "status",
      "How far a sharded dataset or sweep is: per folder and in all, what is done, missing, failed "
      "or stale, and the commands that finish it; reads only (exit 0: done and merged, 3: work "
      "remains; docs/datasets.md)");
  status->add_option("dirs", a->dirs, "Dataset or sweep folders (shards, merged, unfinished)")
      ->required();
  status->add_flag("--json", a->json, "Print JSON for scripts (fields: docs/datasets.md)");
  status->callback([a, &action] { action = [a] { return run_status(a->dirs, a->json); }; });
}

}  // namespace sm7::app
