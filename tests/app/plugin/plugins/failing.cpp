// A test plug-in whose methods fail on purpose: failing_throws throws from estimate, and
// failing_segfaults raises SIGSEGV there (no core file written).
#include <signal.h>
#include <sys/resource.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller/method_plugin.hpp"

namespace {

using namespace sm7::controller;

class Failing : public EstimationMethod {
 public:
  explicit Failing(bool crash) : crash_(crash) {}
  MethodEstimate estimate(const MethodInput&, const EstimationContext&) override {
    if (!crash_) throw std::runtime_error("the samples disagree");
    const rlimit none{0, 0};
    ::setrlimit(RLIMIT_CORE, &none);
    ::signal(SIGSEGV, SIG_DFL);  // not a sanitizer's handler: the signal itself
    ::raise(SIGSEGV);
    std::abort();
  }

 private:
  bool crash_;
};

void methods(std::vector<MethodSpec>& out) {
  for (const bool crash : {false, true}) {
    MethodSpec spec;
    spec.name = crash ? "failing_segfaults" : "failing_throws";
    spec.summary = "fails on purpose";
    spec.make = [crash](const MethodValues&, const std::vector<CameraKnowledge>&) {
      return std::unique_ptr<EstimationMethod>(std::make_unique<Failing>(crash));
    };
    out.push_back(std::move(spec));
  }
}

}  // namespace

SM7_METHOD_PLUGIN(methods)
