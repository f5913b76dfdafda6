// A test plug-in with a bad spec: a parameter whose default lies outside its range.
#include <memory>
#include <optional>
#include <vector>

#include "controller/method_plugin.hpp"
#include "controller/orthographic_method.hpp"

namespace {

using namespace sm7::controller;

void methods(std::vector<MethodSpec>& out) {
  MethodSpec spec;
  spec.name = "bad_default";
  spec.summary = "a parameter whose default is outside its range";
  spec.parameters = {{"k", 1.0, 10.0, true, 20.0, "a count"}};
  spec.make = [](const MethodValues&, const std::vector<CameraKnowledge>& cameras) {
    return std::make_unique<OrthographicMethod>(OrthographicMethodOptions{}, cameras);
  };
  out.push_back(std::move(spec));
}

}  // namespace

SM7_METHOD_PLUGIN(methods)
