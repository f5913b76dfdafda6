// `methods`, and --plugin of the commands that run methods.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/infra/json_util.hpp"
#include "app/plugin/plugin_loader.hpp"
#include "controller/method_registry.hpp"

namespace sm7::app {
namespace {

inline constexpr const char* kMethodsFormat = "sm7sim-methods-1";

Json parameter_json(const controller::MethodParameter& p) {
  return {{"key", p.key},
          {"min", p.min},
          {"max", p.max},
          {"whole", p.whole},
          {"default", p.default_value ? Json(*p.default_value) : Json(nullptr)},
          {"meaning", p.meaning}};
}

// The registry as a document: every method in its order, and the plug-ins loaded.
Json methods_json() {
  Json methods = Json::array();
  for (const controller::MethodSpec& spec : controller::method_registry()) {
    Json parameters = Json::array();
    for (const auto& p : spec.parameters) parameters.push_back(parameter_json(p));
    methods.push_back({{"name", spec.name},
                       {"source", spec.source},
                       {"summary", spec.summary},
                       {"parameters", parameters}});
  }
  Json plugins = Json::array();
  for (const LoadedPlugin& p : loaded_plugins()) {
    plugins.push_back({{"path", p.path},
                       {"size_bytes", p.size_bytes},
                       {"content_hash", p.content_hash},
                       {"methods", p.methods}});
  }
  return {{"format", kMethodsFormat}, {"methods", methods}, {"plugins", plugins}};
}

// One line per method: "NAME (SOURCE): SUMMARY; parameters: ..." (known_parameters' words).
void print_methods(std::ostream& out) {
  for (const controller::MethodSpec& spec : controller::method_registry()) {
    out << spec.name << " (" << spec.source << "): " << spec.summary
        << "; parameters: " << controller::known_parameters(spec) << "\n";
  }
}

}  // namespace

CLI::Option* add_plugin_option(CLI::App* command, std::vector<std::string>& paths) {
  return command
      ->add_option("--plugin", paths,
                   "Load a method plug-in (a shared library built against sm7::method_sdk; "
                   "repeatable): its methods are then named like the built-in ones "
                   "(docs/methods.md)")
      ->type_name("PATH")
      ->allow_extra_args(false);
}

void add_methods_commands(CLI::App& cli, Action& action) {
  struct Args {
    std::vector<std::string> plugins;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* methods = cli.add_subcommand(
      "methods",
      "Every estimation method this sm7sim can run (built-in and loaded), one per line: name, "
      "source, summary, parameters with ranges and defaults (docs/methods.md)");
  add_plugin_option(methods, a->plugins);
  methods->add_flag("--json", a->json, "The same as one JSON document (format sm7sim-methods-1)");
  methods->callback([a, &action] {
    action = [a] {
      load_plugins(a->plugins);
      if (a->json) {
        std::cout << methods_json().dump(2) << "\n";
      } else {
        print_methods(std::cout);
      }
      return 0;
    };
  });
}

}  // namespace sm7::app
