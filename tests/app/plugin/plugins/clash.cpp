// A test plug-in whose method takes a built-in method's name (paper) beside a free one: refused as
// a whole (add_methods: all or none).
#include <memory>
#include <optional>
#include <vector>

#include "controller/method_plugin.hpp"
#include "controller/orthographic_method.hpp"

namespace {

using namespace sm7::controller;

void methods(std::vector<MethodSpec>& out) {
  for (const char* name : {"clash_free", "paper"}) {
    MethodSpec spec;
    spec.name = name;
    spec.summary = "the paper's method under a taken name";
    spec.make = [](const MethodValues&, const std::vector<CameraKnowledge>& cameras) {
      return std::make_unique<OrthographicMethod>(OrthographicMethodOptions{}, cameras);
    };
    out.push_back(std::move(spec));
  }
}

}  // namespace

SM7_METHOD_PLUGIN(methods)
