// A test plug-in built for another interface version: its entry points, by hand, say version 999.
#include <vector>

#include "controller/method_plugin.hpp"

extern "C" __attribute__((visibility("default"))) int sm7_method_api_version() {
  return 999;
}
extern "C" __attribute__((visibility("default"))) void sm7_method_plugin_methods(
    std::vector<sm7::controller::MethodSpec>*) {}
