// A test plug-in missing its methods entry point: only the version is exported.
#include "controller/method_plugin.hpp"

extern "C" __attribute__((visibility("default"))) int sm7_method_api_version() {
  return SM7_METHOD_API_VERSION;
}
